#!/usr/bin/env bash
# A SLURM job for data-parallel `hns train`: one task per rank, any number of nodes.
#   sbatch scripts/cluster/slurm_train.sbatch --config configs/profiles/paper.yaml \
#          --method pe-t --data data/d_heuristic.h5 --human data/d_human.h5 --out runs/pe-t
# The run folder and datasets must be on a filesystem every node sees (rank 0 writes
# the run; a resumed run's ranks read it). Resubmitting with --resume continues it.
#SBATCH --job-name=hns-train
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=4
#SBATCH --cpus-per-task=8
#SBATCH --time=24:00:00
set -euo pipefail
# Rank 0 runs on the first node of the allocation; its store listens on MASTER_PORT.
export MASTER_ADDR=$(scontrol show hostnames "$SLURM_JOB_NODELIST" | head -n 1)
export MASTER_PORT=${MASTER_PORT:-29500}
srun --kill-on-bad-exit=1 bash scripts/cluster/train_rank "$@"
