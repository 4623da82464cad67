#!/usr/bin/env bash
# A real window: `hns guide` under Xvfb, driven with xdotool (select a seeker,
# left-click a point, right-click). Checks the dataset shows human control on those
# steps and that the seeker moved toward the click. Skips (77) without Xvfb/xdotool.
set -euo pipefail
hns=$1
if ! command -v Xvfb >/dev/null || ! command -v xdotool >/dev/null; then
  echo "SKIP: Xvfb or xdotool not installed (scripts/setup installs them)"
  exit 77
fi
tmp=$(mktemp -d)
display=:$((90 + RANDOM % 9))
Xvfb "$display" -screen 0 1024x768x24 >/dev/null 2>&1 &
xvfb=$!
trap 'kill $xvfb 2>/dev/null || true; kill ${guide:-0} 2>/dev/null || true; rm -rf "$tmp"' EXIT
export DISPLAY=$display
sleep 1
# 2v1, one 10 s episode, seeker maps 156 px shown at 4x: the window is 624 px wide.
"$hns" guide --setting 2v1 --episodes 1 --seed 3 --out "$tmp/g.h5" sim.time.episode_seconds=10 \
  >"$tmp/out.txt" 2>&1 &
guide=$!
win=$(xdotool search --sync --name "hns guide" | head -1)
sleep 1.5
xdotool key --window "$win" 1                          # select seeker 1 (index 0)
xdotool mousemove --window "$win" 312 312 click 1      # the arena centre (0, 0)
sleep 2.5
xdotool mousemove --window "$win" 312 312 click 3      # hand it back
wait $guide
cat "$tmp/out.txt"
/usr/bin/python3 - "$tmp/g.h5" <<'PY'
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1])
ep = f["episodes"][list(f["episodes"])[0]]
c = ep["controller"][:]
human = np.where(c[:, 0] == 1)[0]
assert len(human) >= 3, f"expected human control on seeker 0, got {len(human)} steps"
assert (c[:, 1] != 1).all(), "seeker 1 was never selected"
w = ep["waypoint"][human[0], 0]
assert abs(w[0]) < 1.0 and abs(w[1]) < 1.0, f"click target {w} is not the arena centre"
p = ep["seekers_pose"][:, 0, :2]
d0, d1 = np.linalg.norm(p[human[0]] - w), np.linalg.norm(p[human[-1] + 1] - w)
assert d1 < d0 - 1.0, f"seeker did not move toward the click: {d0:.1f} -> {d1:.1f} m"
assert ep.attrs["interventions"] >= 1
assert len(ep["operator_inputs"]) >= 3, "the window did not record its inputs"
print(f"window test: {len(human)} human steps, distance to click {d0:.1f} -> {d1:.1f} m")
PY
# The recorded keys and clicks replayed (no window) write the same episode, byte for byte.
"$hns" guide --replay "$tmp/g.h5" --setting 2v1 --out "$tmp/r.h5" sim.time.episode_seconds=10 >/dev/null
/usr/bin/python3 - "$tmp/g.h5" "$tmp/r.h5" <<'PY'
import sys, h5py, numpy as np
a, b = (h5py.File(p)["episodes"] for p in sys.argv[1:])
assert sorted(a) == sorted(b)
for ep in a:
    assert dict(a[ep].attrs) == dict(b[ep].attrs), "replayed attributes differ"
    for key in a[ep]:
        assert np.array_equal(a[ep][key][:], b[ep][key][:], equal_nan=True), f"replayed {key} differs"
print("window test: the replayed inputs wrote the same episode")
PY
