# What scales imitation at 32 x 32 (the learning curve that chose the 48 x 48 profile; its first
# draw, on the AVX2 EPYC: `git show bf103fa:results/cpu/scale.md`, whose games were not kept; this draw: results/scale): IL-Long on 3v3, one
# lever at a time from configs/profiles/cpu-32px.yaml, each played on tuning seeds (2 x 150) and
# paired against the profile as it is. The aggregation-rounds point of that curve (round r's
# driver is round r-1's IL-Long) is collect.aggregate_rounds in the profile, not a run here.
title: The learning curve of IL-Long at 32 x 32 (one lever at a time)
profile: [configs/profiles/cpu.yaml, configs/profiles/cpu-32px.yaml]
data:
  heuristic: work/scale/d_heuristic.h5,work/scale/d_aggregate_1.h5
  human: work/scale/d_human_*.h5
  make: >-
    bash scripts/pipeline cpu,cpu-32px work/scale &&
    f=work/scale/d_heuristic_80.h5 && build/src/cli/hns collect --config configs/profiles/cpu.yaml
    --config configs/profiles/cpu-32px.yaml --episodes 80 --out $f $([ -e $f ] && echo --resume)
runs_dir: work/scale/runs
train_seeds: [42, 43]  # the rerun on the AVX-512 EPYC (the first draw: 42-44 for augment and 48 px, 42-43 for 64 px, 42 for the rest)
minutes: {data: 40, train: 8}
runs:
  base: {method: il-long, human: false}
  epochs-10: {method: il-long, human: false, set: [train.epochs=10]}
  augment-dihedral: {method: il-long, human: false, set: [train.augment=dihedral]}
  subset-0.08: {method: il-long, human: false, set: [train.subset=0.08]}
  episodes-80: {method: il-long, human: false, data: "work/scale/d_heuristic_80.h5,work/scale/d_aggregate_1.h5"}
  size-48: {method: il-long, human: false, set: [observation.size=48]}
  size-64: {method: il-long, human: false, set: [observation.size=64]}
rows:
  - {setting: 3v3, label: base, play: base}
  - {setting: 3v3, label: epochs 10, play: epochs-10}
  - {setting: 3v3, label: augment dihedral, play: augment-dihedral}
  - {setting: 3v3, label: subset 0.08, play: subset-0.08}
  - {setting: 3v3, label: episodes 80, play: episodes-80}
  - {setting: 3v3, label: size 48, play: size-48, set: [observation.size=48]}
  - {setting: 3v3, label: size 64, play: size-64, set: [observation.size=64]}
tables:
  table: {first_seed: 500, seeds: 2, episodes: 150, rows: ["3v3 base", "3v3 epochs 10", "3v3 augment dihedral",
          "3v3 subset 0.08", "3v3 episodes 80", "3v3 size 48", "3v3 size 64"]}
comparisons:
  - [epochs 10 over base, 3v3, epochs 10, base]
  - [augment dihedral over base, 3v3, augment dihedral, base]
  - [subset 0.08 over base, 3v3, subset 0.08, base]
  - [episodes 80 over base, 3v3, episodes 80, base]
  - [size 48 over base, 3v3, size 48, base]
  - [size 64 over base, 3v3, size 64, base]
