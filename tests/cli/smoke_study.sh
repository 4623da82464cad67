#!/usr/bin/env bash
# The whole path on the smoke profile through the study driver, in a scratch checkout (links to
# this one's configs, scripts and studies, and to the binary under test): `scripts/study run
# studies/smoke.yaml` makes the datasets (scripts/pipeline), trains every method and plays every
# row; the table then holds every row, and a rerun finds nothing missing.
#   tests/cli/smoke_study.sh HNS SOURCE_DIR SCRATCH_DIR
set -euo pipefail
hns=$1 src=$2 root=$3
rm -rf "$root"
mkdir -p "$root/build/src/cli"
ln -s "$src/configs" "$src/scripts" "$src/studies" "$root/"
ln -s "$hns" "$root/build/src/cli/hns"
study() { /usr/bin/python3 "$src/scripts/study" "$@" --root "$root" studies/smoke.yaml; }
cd "$root"
study run
study tables
rows=$(($(wc -l < results/smoke/table.csv) - 1))
[ "$rows" = 9 ] || { echo "smoke_study: $rows rows in the table, not 9"; cat results/smoke/table.csv; exit 1; }
for m in il il-long il-ft il-long-ft pe-t pe-n pe-h; do
  [ -s "work/smoke/runs/$m/policy.pt" ] || { echo "smoke_study: $m not trained"; exit 1; }
done
study run | grep -q "nothing missing" || { echo "smoke_study: a rerun found something missing"; exit 1; }
echo "smoke_study: passed"
