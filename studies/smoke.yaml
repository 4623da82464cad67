# The smoke profile end to end (ctest smoke_study runs it in a scratch folder): the datasets,
# every method trained, each played on 3v3 and the IL-Long + PE-T 2+1 team. Minutes, not results:
# its policies show the path (tiny maps, 20 s episodes, one epoch).
title: The smoke profile, every method (the test of the whole path)
profile: configs/profiles/smoke.yaml
data:
  heuristic: work/smoke/d_heuristic.h5,work/smoke/d_aggregate_1.h5
  human: work/smoke/d_human_*.h5
  make: bash scripts/pipeline smoke work/smoke
runs_dir: work/smoke/runs
train_seeds: [42]
minutes: {data: 1.5, train: 0.3, train_from: 0.2, game: 0.01}
runs:
  il: {method: il, human: false}
  il-long: {method: il-long, human: false}
  il-ft: {method: il-ft, from: [il]}
  il-long-ft: {method: il-long-ft, from: [il-long]}
  pe-t: {method: pe-t}
  pe-n: {method: pe-n}
  pe-h: {method: pe-h, from: [il-long, pe-n]}
rows:
  - {setting: 3v3, label: heuristic, play: heuristic}
  - {setting: 3v3, label: il, play: il}
  - {setting: 3v3, label: il-long, play: il-long}
  - {setting: 3v3, label: il-ft, play: il-ft}
  - {setting: 3v3, label: il-long-ft, play: il-long-ft}
  - {setting: 3v3, label: pe-t, play: pe-t}
  - {setting: 3v3, label: pe-n, play: pe-n}
  - {setting: 3v3, label: pe-h, play: pe-h}
  - {setting: 3v3, label: il-long + pe-t, play: "il-long,pe-t", team: 2+1}
tables:
  table: {first_seed: 1000, seeds: 1, episodes: 2, rows: ["3v3 heuristic", "3v3 il", "3v3 il-long", "3v3 il-ft",
          "3v3 il-long-ft", "3v3 pe-t", "3v3 pe-n", "3v3 pe-h", "3v3 il-long + pe-t"]}
comparisons:
  - [PE-T over IL-Long, 3v3, pe-t, il-long]
