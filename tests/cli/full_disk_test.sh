#!/usr/bin/env bash
# Every writing command on a full disk (a small tmpfs mounted in a private mount
# namespace): it exits with a status, not a signal, prints one error line that names
# the cause ("No space left on device") and no trace, and leaves no temporary, empty
# or partial output. A training run stopped by the full disk resumes once there is
# room and ends with the policy an uninterrupted run gives, byte for byte.
#   bash tests/cli/full_disk_test.sh HNS_BINARY SOURCE_DIR
set -uo pipefail
hns=$(realpath "$1")
src=$(realpath "$2")

# A tmpfs needs a mount namespace: a user namespace where unprivileged, or root's own.
if [ -z "${HNS_FULL_DISK_NS:-}" ]; then
  for how in "-rm" "-m"; do
    if unshare $how true 2>/dev/null; then exec env HNS_FULL_DISK_NS=1 unshare $how bash "$0" "$@"; fi
  done
  echo "full_disk: no mount namespace here (unshare -rm and -m refused); skipped"
  exit 77
fi

work=$(mktemp -d)
small=$work/small
mkdir -p "$small"
trap 'umount "$small" 2>/dev/null; rm -rf "$work"' EXIT
failures=0
fail() { echo "full_disk: FAIL: $*"; failures=$((failures + 1)); }
quiet() { "$hns" "$@" > /dev/null 2>&1 || { echo "full_disk: setup failed: hns $*"; exit 1; }; }

# A tmpfs of `size`, then filled so that `room` bytes are left (0: full).
mount_small() {
  local size=$1 room=${2:-0}
  umount "$small" 2>/dev/null
  mount -t tmpfs -o "size=$size" tmpfs "$small" || { echo "full_disk: cannot mount a tmpfs"; exit 1; }
  dd if=/dev/zero of="$small/.fill" bs=4096 > /dev/null 2>&1
  local free_bytes
  free_bytes=$(($(stat -f -c '%a * %S' "$small")))
  [ "$room" -gt 0 ] && truncate -s "-$room" "$small/.fill"
  [ "$free_bytes" -eq 0 ] || { echo "full_disk: the filler left $free_bytes bytes"; exit 1; }
}

# No temporary or partial file and no lock anywhere on the small disk.
check_leftovers() {
  local name=$1 left
  left=$(find "$small" \( -name '*.tmp' -o -name '*.partial*' -o -name '*.lock' -o -name '.hns-write-test-*' \) -print)
  [ -z "$left" ] || fail "$name: left behind: $left"
}

# The command fails cleanly on the full disk: a status below 128, one last
# "hns: error:" line naming the cause, no trace; `outputs` do not exist after it.
expect_full() {
  local name=$1; shift
  local outputs=()
  while [ "$1" != -- ]; do outputs+=("$1"); shift; done
  shift
  local err rc
  err=$("$hns" "$@" 2>&1 > /dev/null)
  rc=$?
  [ $rc -ne 0 ] && [ $rc -lt 128 ] || fail "$name: exit status $rc"
  local errors
  errors=$(printf '%s\n' "$err" | grep -c '^hns: error:')
  [ "$errors" -eq 1 ] || fail "$name: $errors error lines: $err"
  printf '%s\n' "$err" | tail -n 1 | grep -q '^hns: error: .*No space left on device' ||
    fail "$name: the last line does not name the cause: $(printf '%s\n' "$err" | tail -n 1)"
  if printf '%s\n' "$err" | grep -qE 'terminate called|frame #|Aborted|Segmentation'; then fail "$name: a trace: $err"; fi
  for out in "${outputs[@]}"; do [ ! -e "$out" ] || fail "$name: $out exists after the failure"; done
  check_leftovers "$name"
  echo "full_disk: $name: $(printf '%s\n' "$err" | tail -n 1)"
}

# Inputs on the real disk: a dataset and a trained policy.
cd "$work"
profile=(--config "$src/configs/profiles/smoke.yaml")
quiet collect "${profile[@]}" --setting 3v3 --episodes 2 --out d.h5 collect.label=none
quiet collect "${profile[@]}" --setting 3v3 --episodes 2 --shard 0/2 --out e0.h5 collect.label=none
quiet collect "${profile[@]}" --setting 3v3 --episodes 2 --shard 1/2 --out e1.h5 collect.label=none
quiet train "${profile[@]}" --method il --data d.h5 --out run train.subset=0.2
quiet eval "${profile[@]}" --setting 2v1 --seeds 1 --episodes 1 --out part0.json

# Each writer on a full disk.
mount_small 1M
expect_full collect "$small/c.h5" "$small/c.h5.config.yaml" -- collect "${profile[@]}" --setting 2v1 --episodes 1 --out "$small/c.h5"
expect_full guide "$small/g.h5" -- guide "${profile[@]}" --operator planner --setting 2v1 --episodes 1 --out "$small/g.h5"
expect_full "eval json" "$small/e.json" -- eval "${profile[@]}" --setting 2v1 --seeds 1 --episodes 1 --out "$small/e.json"
expect_full "eval rollouts" "$small/r.h5" -- eval "${profile[@]}" --setting 2v1 --seeds 1 --episodes 1 --save-rollouts "$small/r.h5"
expect_full "export" "$small/x.h5" -- export d.h5 --out "$small/x.h5" --size 32
expect_full "export robomimic" "$small/rm.h5" -- export d.h5 --format robomimic --out "$small/rm.h5" "${profile[@]}"
expect_full "merge datasets" "$small/m.h5" -- merge e0.h5 e1.h5 --out "$small/m.h5"
expect_full "merge json" "$small/m.json" -- merge part0.json --out "$small/m.json"
expect_full "replay video" "$small/v.mp4" -- replay d.h5 --episode 0 --video "$small/v.mp4"
expect_full "replay frames" "$small/frames" -- replay d.h5 --episode 0 --frames "$small/frames"
expect_full "analyze gradcam" "$small/cam" -- analyze gradcam --policy run --data d.h5 --out "$small/cam"
expect_full "train" -- train "${profile[@]}" --method il --data d.h5 --out "$small/run" train.subset=0.2
rm -rf "$small/run"

# Room for part of the output: a dataset keeps its finished episodes, a video and
# a checkpoint are whole or absent.
mount_small 4M 1300000
expect_full "collect, part-way" -- collect "${profile[@]}" --setting 3v3 --episodes 40 --out "$small/c.h5"
kept=$("$hns" info "$small/c.h5" 2>&1) || fail "collect, part-way: the kept dataset does not read: $kept"
rm -f "$small/.fill"
"$hns" collect "${profile[@]}" --setting 3v3 --episodes 40 --out "$small/c.h5" --resume > /dev/null 2>&1 ||
  fail "collect --resume after the full disk"
rm -f "$small"/c.h5*
mount_small 4M 60000
expect_full "replay video, part-way" "$small/v.mp4" -- replay d.h5 --episode 0 --video "$small/v.mp4" --size 512

# A training run stopped by a full disk in its second epoch resumes to the same policy.
args=("${profile[@]}" --method il --data d.h5 train.subset=0.2 train.epochs=3)
quiet train "${args[@]}" --out whole
whole_bytes=$(du -sb --exclude=policy.pt whole | cut -f1)
checkpoint=$(stat -c %s whole/stages/il/best.pt)
# Room for the first epoch's files, not for the second epoch's temporaries; the disk
# holds the whole run (and its last epoch's temporaries) once the filler is gone.
mount_small $((whole_bytes + 3 * checkpoint + 4 * 1048576)) $((whole_bytes + checkpoint / 2))
expect_full "train, part-way" "$small/run/policy.pt" -- train "${args[@]}" --out "$small/run"
ls "$small/run/stages/il/last.pt" > /dev/null 2>&1 || fail "train, part-way: no epoch was kept to resume from"
rm -f "$small/.fill"
"$hns" train "${args[@]}" --out "$small/run" --resume > "$work/resume.log" 2>&1 || fail "train --resume: $(tail -n 1 "$work/resume.log")"
grep -q "resumed after epoch" "$small/run/log.txt" || fail "train --resume did not resume from a checkpoint"
cmp -s whole/policy.pt "$small/run/policy.pt" || fail "the resumed run's policy differs from an uninterrupted run's"
check_leftovers "train --resume"

[ $failures -eq 0 ] || { echo "full_disk: $failures failures"; exit 1; }
echo "full_disk: every writer fails cleanly on a full disk; a stopped run resumes to the same policy"
