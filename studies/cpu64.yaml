# The cpu profile at 64 x 64 (issue 65): configs/profiles/cpu64.yaml composed after the cpu profile
# (64 x 64 maps, dihedral augmentation, 10 epochs, bf16 where the CPU has it), on the cpu profile's
# datasets (work/cpu, shared with studies/second-machine.yaml's pipeline). PE-T is the profile's
# (methods.pe-t: each teammate's own move, the guided steps a tenth of each fine-tuning loss).
# Played int8 on the evaluation seeds at the paper's 3 x 150; every game in results/cpu64/games/.
title: The cpu profile at 64 x 64 (issue 65)
profile: [configs/profiles/cpu.yaml, configs/profiles/cpu64.yaml]
data:
  heuristic: work/cpu/d_heuristic.h5,work/cpu/d_aggregate_1.h5
  human: work/cpu/d_human_*.h5
  make: bash scripts/pipeline cpu work/cpu
runs_dir: work/cpu64/runs
train_seeds: [42, 43, 44]
minutes: {data: 20, train: 45, train_from: 3, game: 0.007}
runs:
  il-long: {method: il-long, human: false}
  pe-t: {method: pe-t}  # the profile's PE-T, 40 minutes of the planner's clicks
  pe-t-10min: {method: pe-t, from: [pe-t], set: [train.guidance_minutes=10]}
  pe-t-20min: {method: pe-t, from: [pe-t], set: [train.guidance_minutes=20]}
  il-long-ft: {method: il-long-ft, from: [il-long]}
  pe-n: {method: pe-n}
  pe-h: {method: pe-h, from: [il-long, pe-n]}
rows:
  - {setting: 3v3, label: heuristic, play: heuristic}
  - {setting: 3v3, label: guided heuristic (planner), play: heuristic, operator: planner}
  - {setting: 3v3, label: il-long, play: il-long}
  - {setting: 3v3, label: pe-t, play: pe-t}
  - {setting: 3v3, label: pe-t before fine-tuning, play: "pe-t:pe-t-head"}
  - {setting: 3v3, label: il-long+pe-t, play: "il-long,pe-t", team: "2+1"}
  - {setting: 3v3, label: il-long+pe-t (1+2), play: "il-long,pe-t", team: "1+2"}
  - {setting: 3v3, label: il-long+pe-t before fine-tuning, play: "il-long,pe-t:pe-t-head", team: "2+1"}
  - {setting: 3v3, label: il-long+pe-t (10 min), play: "il-long,pe-t-10min", team: "2+1"}
  - {setting: 3v3, label: il-long+pe-t (20 min), play: "il-long,pe-t-20min", team: "2+1"}
  - {setting: 3v3, label: il-long-ft, play: il-long-ft}
  - {setting: 3v3, label: pe-n, play: pe-n}
  - {setting: 3v3, label: pe-h, play: pe-h}
  - {setting: 2v1, label: heuristic, play: heuristic}
  - {setting: 2v1, label: il-long, play: il-long}
  - {setting: 2v1, label: pe-t, play: pe-t}
  - {setting: 2v2, label: heuristic, play: heuristic}
  - {setting: 2v2, label: heuristic+pe-t before fine-tuning, play: "heuristic,pe-t:pe-t-head", team: "1+1"}
  - {setting: 2v2, label: heuristic+pe-t (10 min), play: "heuristic,pe-t-10min", team: "1+1"}
  - {setting: 2v2, label: heuristic+pe-t (20 min), play: "heuristic,pe-t-20min", team: "1+1"}
  - {setting: 2v2, label: heuristic+pe-t, play: "heuristic,pe-t", team: "1+1"}
  - {setting: 2v1, label: heuristic+pe-t, play: "heuristic,pe-t", team: "1+1"}
  - {setting: 2v1, label: heuristic+il-long, play: "heuristic,il-long", team: "1+1"}
  - {setting: 2v2, label: heuristic+il-long, play: "heuristic,il-long", team: "1+1"}
  - {setting: 2v1, label: heuristic+pe-t no teammates, play: "heuristic,pe-t", team: "1+1", set: [observation.teammates=false]}
  - {setting: 2v1, label: heuristic+il-long no teammates, play: "heuristic,il-long", team: "1+1", set: [observation.teammates=false]}
  - {setting: 2v2, label: heuristic+pe-t no teammates, play: "heuristic,pe-t", team: "1+1", set: [observation.teammates=false]}
  - {setting: 2v2, label: heuristic+il-long no teammates, play: "heuristic,il-long", team: "1+1", set: [observation.teammates=false]}
tables:
  table:  # the headline: what README quotes
    first_seed: 1000
    seeds: 3
    episodes: 150
    rows: ["3v3 il-long", "3v3 pe-t", "3v3 il-long+pe-t", "3v3 heuristic", "2v2 heuristic+pe-t before fine-tuning",
           "2v2 heuristic+pe-t", "3v3 guided heuristic (planner)", "3v3 pe-t before fine-tuning", "2v2 heuristic",
           "3v3 il-long+pe-t (1+2)", "2v1 heuristic", "2v1 il-long", "2v1 pe-t"]
  guidance:  # 0, 10, 20 and 40 minutes of the planner's clicks
    first_seed: 1000
    seeds: 3
    episodes: 150
    rows: ["2v2 heuristic", "2v2 heuristic+pe-t before fine-tuning", "2v2 heuristic+pe-t (10 min)",
           "2v2 heuristic+pe-t (20 min)", "2v2 heuristic+pe-t",
           "3v3 il-long+pe-t before fine-tuning", "3v3 il-long+pe-t (10 min)", "3v3 il-long+pe-t (20 min)", "3v3 il-long+pe-t"]
  methods:  # the paper's other methods
    first_seed: 1000
    seeds: 3
    episodes: 150
    rows: ["3v3 il-long-ft", "3v3 pe-n", "3v3 pe-h"]
  ablation:  # the paper's teammate ablation: teammates removed from the maps at evaluation
    first_seed: 1000
    seeds: 3
    episodes: 150
    rows: ["2v1 heuristic+pe-t", "2v1 heuristic+pe-t no teammates", "2v1 heuristic+il-long", "2v1 heuristic+il-long no teammates",
           "2v2 heuristic+pe-t", "2v2 heuristic+pe-t no teammates", "2v2 heuristic+il-long", "2v2 heuristic+il-long no teammates"]
comparisons:
  - [pe-t over il-long, 3v3, pe-t, il-long]
  - [il-long+pe-t over il-long, 3v3, il-long+pe-t, il-long]
  - [il-long over heuristic, 3v3, il-long, heuristic]
  - [pe-t fine-tuning, 3v3, pe-t, pe-t before fine-tuning]
  - [pe-t before fine-tuning over il-long, 3v3, pe-t before fine-tuning, il-long]
  - [il-long+pe-t before fine-tuning over il-long, 3v3, il-long+pe-t before fine-tuning, il-long]
  - [pe-t over il-long, 2v1, pe-t, il-long]
  - [guidance 40 min, 2v2, heuristic+pe-t, heuristic+pe-t before fine-tuning]
  - [guidance 40 min on the 2+1 team, 3v3, il-long+pe-t, il-long+pe-t before fine-tuning]
  - [pe-t without teammates, 2v1, heuristic+pe-t no teammates, heuristic+pe-t]
  - [il-long without teammates, 2v1, heuristic+il-long no teammates, heuristic+il-long]
  - [pe-t without teammates, 2v2, heuristic+pe-t no teammates, heuristic+pe-t]
  - [il-long without teammates, 2v2, heuristic+il-long no teammates, heuristic+il-long]
