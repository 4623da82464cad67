#!/usr/bin/env bash
# scripts/cluster/train_rank as srun starts it (SLURM_NTASKS, SLURM_PROCID), two
# tasks on this machine: the run completes and rank 0 records two ranks.
set -euo pipefail
hns=$1 src=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$hns" collect --config "$src/configs/profiles/smoke.yaml" --settings 2v1 --episodes 2 --out "$dir/d.h5" collect.label=none > /dev/null
args=(--config "$src/configs/profiles/smoke.yaml" --method il --data "$dir/d.h5" --out "$dir/run" train.subset=0.2)
export HNS=$hns HNS_THREADS=1 SLURM_NTASKS=2 MASTER_ADDR=127.0.0.1 MASTER_PORT=$((20000 + $$ % 20000))
SLURM_PROCID=1 bash "$src/scripts/cluster/train_rank" "${args[@]}" > "$dir/rank1.log" 2>&1 &
SLURM_PROCID=0 timeout 300 bash "$src/scripts/cluster/train_rank" "${args[@]}" > "$dir/rank0.log" 2>&1 || { cat "$dir"/rank*.log; exit 1; }
wait
test -f "$dir/run/policy.pt"
grep -q "^il,0,2," "$dir/run/distributed.csv" || { cat "$dir/run/distributed.csv"; exit 1; }
grep -q "distributed: 2 ranks" "$dir/run/log.txt"
echo "cluster_train_rank: ok"
