# Issue 53: bf16 training against fp32 in play. IL-Long and PE-T of the cpu profile trained again
# with train.precision=bf16 on the three training seeds, on the same datasets, played on 3v3 on the
# tuning seeds and paired game by game with the same seed's fp32 run. One 2-core AMD EPYC with
# avx512_bf16: the bf16 runs on commit 5614999's build; the fp32 games are the AVX-512 study's
# (results/second-machine), which IL-Long seed 42 trained here in fp32 replays exactly.
title: bf16 against fp32 training, in play (issue 53)
profile: [configs/profiles/cpu.yaml, configs/profiles/cpu-paper-pe-t.yaml]  # the paper's PE-T
data:
  heuristic: work/cpu/d_heuristic.h5,work/cpu/d_aggregate_1.h5
  human: work/cpu/d_human_*.h5
  make: bash scripts/pipeline cpu work/cpu
runs_dir: work/cpu/runs
train_seeds: [42, 43, 44]
runs:
  il-long: {method: il-long, human: false}
  pe-t: {method: pe-t}
  il-long-bf16: {method: il-long, human: false, set: [train.precision=bf16]}
  pe-t-bf16: {method: pe-t, set: [train.precision=bf16]}
rows:
  - {setting: 3v3, label: IL-Long fp32, play: il-long}
  - {setting: 3v3, label: IL-Long bf16, play: il-long-bf16}
  - {setting: 3v3, label: PE-T fp32, play: pe-t}
  - {setting: 3v3, label: PE-T bf16, play: pe-t-bf16}
tables:
  table:
    first_seed: 500
    seeds: 2
    episodes: 150
    rows: ["3v3 IL-Long fp32", "3v3 IL-Long bf16", "3v3 PE-T fp32", "3v3 PE-T bf16"]
comparisons:
  - [IL-Long bf16 over fp32, 3v3, IL-Long bf16, IL-Long fp32]
  - [PE-T bf16 over fp32, 3v3, PE-T bf16, PE-T fp32]
