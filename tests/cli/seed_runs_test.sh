#!/usr/bin/env bash
# scripts/seed_runs against a stand-in hns that records its calls: each row becomes the
# `hns eval` it names (policies, team, seeds, the JSON's name), a seed other than 42 trains
# its stages once, PE-T on the paper's label is fine-tuned from the seed's PE-T, the other
# methods train from the seed's finished stages, a rerun
# plays nothing it has played, and a bad row or --tuning stops with a status.
#   bash tests/cli/seed_runs_test.sh HNS_BINARY SOURCE_DIR
set -uo pipefail
real_hns=$(realpath "$1")
src=$(realpath "$2")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "seed_runs_test: FAIL: $*"; failures=$((failures + 1)); }

# The stand-in: `config` is the real one (scripts/cfgval reads it); train and eval log their
# arguments and write what the real ones would leave (a policy, a JSON).
cat > "$work/hns" <<EOF
#!/usr/bin/env bash
[ "\$1" = config ] && exec "$real_hns" "\$@"
echo "\$*" >> "$work/calls"
out=; prev=
for a in "\$@"; do [ "\$prev" = --out ] && out=\$a; prev=\$a; done
case \$1 in
  train) mkdir -p "\$out" && touch "\$out/policy.pt" "\$out/config.yaml" ;;
  eval) echo '{"episodes": []}' > "\$out"; echo "row done" ;;
esac
EOF
chmod +x "$work/hns"

# A study folder as scripts/pipeline leaves it (the files need only exist).
study=$work/study
mkdir -p "$study/runs/il-long" "$study/runs/pe-t/stages/pe-t-head"
touch "$study/d_heuristic.h5" "$study/d_aggregate_1.h5" "$study/d_human_2v1.h5" "$study/d_human_3v3.h5"
touch "$study/runs/il-long/policy.pt" "$study/runs/pe-t/policy.pt"
cd "$src" || exit 1
runs() { HNS="$work/hns" bash scripts/seed_runs --profile cpu --out "$study" "$@" > "$work/log" 2>&1; }
calls() { grep -c -- "$1" "$work/calls" 2>/dev/null || true; }

# 1. Two training seeds, 3 x 50: the guided teams before fine-tuning and on the paper's label.
runs --seeds "42 43" --episodes 50 \
  --rows "3v3_heuristic 3v3_il-long+pe-t_2+1_before 2v1_il-long+pe-t_1+1_before 2v1_il-long+pe-t-future_1+1" ||
  fail "seed_runs exited $? ($(tail -1 "$work/log"))"
r=$study/runs
[ "$(calls "^train .*--out $r/il-long@43 --method il-long train.seed=43")" = 1 ] || fail "il-long@43 not trained once"
[ "$(calls "^train .*--out $r/pe-t@43 --method pe-t --human $study/d_human_2v1.h5,$study/d_human_3v3.h5 train.seed=43")" = 1 ] ||
  fail "pe-t@43 not trained once on every D_human"
[ "$(calls "^train .*--out $r/pe-t-future .*--from $r/pe-t train.human_target=future train.seed=42")" = 1 ] ||
  fail "pe-t-future (seed 42) not fine-tuned from runs/pe-t on the paper's label"
[ "$(calls "^train .*--out $r/pe-t-future@43 .*--from $r/pe-t@43 train.human_target=future train.seed=43")" = 1 ] || fail "pe-t-future@43 not trained"
rows=$study/results/seeds
[ "$(calls "^eval .*--setting 3v3 --policy heuristic ")" = 1 ] || fail "the heuristic row is played once, not per seed"
[ "$(calls "^eval .*--setting 2v1 --policy il-long=$r/il-long@43,pe-t=$r/pe-t@43/stages/pe-t-head/best.pt --team 1+1 --episodes 50 --out $rows/2v1_il-long+pe-t_1+1_before@43_3x50.json")" = 1 ] ||
  fail "2v1 before fine-tuning on seed 43: not the pe-t-head stage beside IL-Long, 1+1"
[ "$(calls "^eval .*--setting 3v3 --policy il-long=$r/il-long,pe-t=$r/pe-t/stages/pe-t-head/best.pt --team 2+1 ")" = 1 ] ||
  fail "3v3 before fine-tuning on seed 42: not 2+1"
[ "$(calls "^eval .*--policy il-long=$r/il-long@43,pe-t-future=$r/pe-t-future@43 --team 1+1 .*2v1_il-long+pe-t-future_1+1@43_3x50.json")" = 1 ] ||
  fail "the paper's-label team on seed 43"
[ "$(calls '^eval ')" = 7 ] || fail "$(calls '^eval ') evaluations, not 7 (one heuristic, three rows on two seeds)"

# 2. A rerun plays and trains nothing again.
before=$(wc -l < "$work/calls")
runs --seeds "42 43" --episodes 50 --rows "3v3_heuristic 2v1_il-long+pe-t_1+1_before 2v1_il-long+pe-t-future_1+1" ||
  fail "the rerun exited $?"
[ "$(wc -l < "$work/calls")" = "$before" ] || fail "a rerun called hns again"

# 3. Tuning seeds: their own names, --first-seed and --seeds passed on.
runs --seeds 42 --tuning 500:2 --rows "3v3_pe-t 2v2_heuristic+pe-t-future_1+1" || fail "--tuning exited $?"
[ "$(calls "^eval .*--policy $r/pe-t --first-seed 500 --seeds 2 --episodes 150 --out $rows/3v3_pe-t_tune500_2x150.json")" = 1 ] ||
  fail "--tuning 500:2: not played on seeds 500-501 under its own name"
[ "$(calls "^eval .*--setting 2v2 --policy heuristic,pe-t-future=$r/pe-t-future --team 1+1 --first-seed 500 ")" = 1 ] ||
  fail "one PE-T on the paper's label beside the heuristic"

# 4. The other methods on two seeds: each trained once per seed from that seed's stages (pe-n
# first, then pe-h from IL-Long and pe-n's mates network), then played.
runs --seeds "42 43" --rows "3v3_il-long+pe-h_2+1 3v3_pe-n 2v1_il-long-ft-future" || fail "other methods exited $?"
[ "$(calls "^train .*--out $r/pe-n --method pe-n --human .* train.seed=42")" = 1 ] || fail "pe-n (seed 42) not trained once"
[ "$(calls "^train .*--out $r/pe-h@43 --method pe-h --human .* --from $r/il-long@43,$r/pe-n@43 train.seed=43")" = 1 ] ||
  fail "pe-h@43 not trained from il-long@43 and pe-n@43"
[ "$(calls "^train .*--out $r/il-long-ft@43 --method il-long-ft --human .* --from $r/il-long@43 train.seed=43")" = 1 ] ||
  fail "il-long-ft@43 not trained before its -future"
[ "$(calls "^train .*--out $r/il-long-ft-future@43 --method il-long-ft --human .* --from $r/il-long-ft@43,$r/il-long@43 train.human_target=future train.seed=43")" = 1 ] ||
  fail "il-long-ft-future@43 not fine-tuned from il-long-ft@43 on the paper's label"
[ "$(calls "^eval .*--policy il-long=$r/il-long@43,pe-h=$r/pe-h@43 --team 2+1 --episodes 150 --out $rows/3v3_il-long+pe-h_2+1@43.json")" = 1 ] ||
  fail "the IL-Long + PE-H team on seed 43"
[ "$(calls "^train .*--out $r/il --")" = 0 ] || fail "IL trained though no row names it"
runs --seeds 43 --rows "3v3_pe-h-future" || fail "pe-h-future exited $?"
[ "$(calls "^train .*--out $r/pe-h-future@43 --method pe-h --human .* --from $r/pe-h@43,$r/il-long@43,$r/pe-n@43 train.human_target=future train.seed=43")" = 1 ] ||
  fail "pe-h-future@43 not fine-tuned from pe-h@43 on the paper's label"
# A row of PE-N on the paper's label alone still trains PE-N's head first, and fine-tunes that.
runs --seeds 44 --rows "3v3_pe-n-future" || fail "pe-n-future exited $?"
[ "$(calls "^train .*--out $r/pe-n@44 --method pe-n --human .* train.seed=44")" = 1 ] || fail "pe-n@44 not trained first"
[ "$(calls "^train .*--out $r/pe-n-future@44 --method pe-n --human .* --from $r/pe-n@44 train.human_target=future train.seed=44")" = 1 ] ||
  fail "pe-n-future@44 not fine-tuned from pe-n@44 on the paper's label"
[ "$(calls "^train .*--out $r/pe-h@44 ")" = 0 ] || fail "pe-h@44 trained though no row names it"
[ "$(calls "^eval .*--policy $r/pe-n-future@44 --episodes 150 --out $rows/3v3_pe-n-future@44.json")" = 1 ] ||
  fail "PE-N on the paper's label not played on seed 44"

# IL-FT on the paper's label on a new seed: IL, then IL-FT, then its fine-tuning again; IL-Long
# and PE-T, which no row plays or starts from, are not trained.
runs --seeds 45 --rows "2v1_il 3v3_il-ft-future" || fail "il-ft-future exited $?"
[ "$(calls "^train .*--out $r/il@45 --method il train.seed=45")" = 1 ] || fail "il@45 not trained once"
[ "$(calls "^train .*--out $r/il-ft@45 --method il-ft --human .* --from $r/il@45 train.seed=45")" = 1 ] ||
  fail "il-ft@45 not trained from il@45 before its -future"
[ "$(calls "^train .*--out $r/il-ft-future@45 --method il-ft --human .* --from $r/il-ft@45,$r/il@45 train.human_target=future train.seed=45")" = 1 ] ||
  fail "il-ft-future@45 not fine-tuned from il-ft@45 on the paper's label"
[ "$(calls "^train .*--out $r/\(il-long\|pe-t\)@45 ")" = 0 ] || fail "il-long@45 or pe-t@45 trained though no row needs them"
[ "$(calls "^eval .*--setting 3v3 --policy $r/il-ft-future@45 --episodes 150 --out $rows/3v3_il-ft-future@45.json")" = 1 ] ||
  fail "IL-FT on the paper's label not played on seed 45"
# Seed 42's IL rows need no pipeline run of IL-Long or PE-T.
rm "$study/runs/pe-t/policy.pt"
runs --seeds 42 --rows "3v3_il" || fail "an IL row on seed 42 asked for runs/pe-t ($(tail -1 "$work/log"))"
runs --seeds 42 --rows "3v3_pe-t-future" && fail "a PE-T row on seed 42 ran without runs/pe-t"
grep -q "runs/pe-t is not trained" "$work/log" || fail "a PE-T row without runs/pe-t: no message naming it"
touch "$study/runs/pe-t/policy.pt"

# 5. Bad input: one line, a status, nothing played.
before=$(wc -l < "$work/calls")
runs --seeds 42 --tuning 500 --rows "3v3_pe-t" && fail "--tuning 500 (no K) accepted"
grep -q "expected FIRST:K" "$work/log" || fail "--tuning 500: no message naming the form"
runs --seeds 42 --rows "3v3_pe-x" && fail "an unknown row accepted"
grep -q "unknown row 3v3_pe-x" "$work/log" || fail "an unknown row: no message naming it"
runs --seeds 43 --rows "3v3_il-long 3v3_il-long-future" && fail "an unknown -future row accepted"
grep -q "unknown row 3v3_il-long-future" "$work/log" || fail "an unknown -future row: no message naming it"
runs --seeds 42 --rows "3v3_il-long_before" && fail "_before without a PE-T accepted"
grep -q "unknown row 3v3_il-long_before" "$work/log" || fail "_before without a PE-T: no message naming it"
[ "$(wc -l < "$work/calls")" = "$before" ] || fail "bad input still called hns"

[ "$failures" = 0 ] && echo "seed_runs_test: all passed"
exit $((failures > 0))
