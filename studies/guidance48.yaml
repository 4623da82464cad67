# The guidance curve at 48 x 48 (the AVX2 EPYC, the seeds48 study's runs): PE-T fine-tuned on 10, 20,
# 40 (the profile's own PE-T), 80 and 160 minutes of the planner's clicks, 0 minutes its pe-t-head stage;
# heuristic + PE-T 1+1 on 2v1 and 2v2, IL-Long + PE-T 2+1 on 3v3, on the evaluation seeds (3 x 50),
# each amount paired against 0 minutes. Then, on tuning seeds (2 x 150), PE-T before fine-tuning,
# fine-tuned on the clicks and on the paper's label. The `hns analyze guidance` reports beside the
# games: results/guidance48/reports/.
title: The guidance curve at 48 x 48, training seeds 42-44 (AVX2 machine)
profile: [configs/profiles/cpu.yaml, configs/profiles/cpu-paper-pe-t.yaml]  # the paper's PE-T
data:
  heuristic: work/cpu/d_heuristic.h5,work/cpu/d_aggregate_1.h5
  human: work/cpu/d_human_*.h5
  make: bash scripts/pipeline cpu work/cpu
runs_dir: work/cpu/runs
train_seeds: [42, 43, 44]
runs:
  il-long: {method: il-long, human: false}
  pe-t: {method: pe-t}  # the profile's fine-tuning: 40 minutes of the clicks
  pe-t-future: {method: pe-t, from: [pe-t], set: [train.human_target=future], folder: "pe-t_future_40min{at}"}
  pe-t-10min: {method: pe-t, from: [pe-t], set: [train.guidance_minutes=10], folder: "pe-t_planner_waypoint{at}_10min"}
  pe-t-20min: {method: pe-t, from: [pe-t], set: [train.guidance_minutes=20], folder: "pe-t_planner_waypoint{at}_20min"}
  pe-t-40min: {method: pe-t, from: [pe-t], set: [train.guidance_minutes=40], folder: "pe-t_planner_waypoint{at}_40min"}  # 2v1's 40 minutes
  pe-t-80min: {method: pe-t, from: [pe-t], set: [train.guidance_minutes=80], folder: "pe-t_planner_waypoint{at}_80min"}
  pe-t-160min: {method: pe-t, from: [pe-t], set: [train.guidance_minutes=160], folder: "pe-t_planner_waypoint{at}_160min"}
rows:
  - {setting: 2v1, label: 0 min, play: "heuristic,pe-t:pe-t-head", team: 1+1}
  - {setting: 2v1, label: 10 min, play: "heuristic,pe-t-10min", team: 1+1}
  - {setting: 2v1, label: 20 min, play: "heuristic,pe-t-20min", team: 1+1}
  - {setting: 2v1, label: 40 min, play: "heuristic,pe-t-40min", team: 1+1}
  - {setting: 2v1, label: 80 min, play: "heuristic,pe-t-80min", team: 1+1}
  - {setting: 2v1, label: 160 min, play: "heuristic,pe-t-160min", team: 1+1}
  - {setting: 2v2, label: 0 min, play: "heuristic,pe-t:pe-t-head", team: 1+1}
  - {setting: 2v2, label: 10 min, play: "heuristic,pe-t-10min", team: 1+1}
  - {setting: 2v2, label: 20 min, play: "heuristic,pe-t-20min", team: 1+1}
  - {setting: 2v2, label: 40 min, play: "heuristic,pe-t", team: 1+1}
  - {setting: 2v2, label: 80 min, play: "heuristic,pe-t-80min", team: 1+1}
  - {setting: 2v2, label: 160 min, play: "heuristic,pe-t-160min", team: 1+1}
  - {setting: 3v3, label: 0 min, play: "il-long,pe-t:pe-t-head", team: 2+1}
  - {setting: 3v3, label: 10 min, play: "il-long,pe-t-10min", team: 2+1}
  - {setting: 3v3, label: 20 min, play: "il-long,pe-t-20min", team: 2+1}
  - {setting: 3v3, label: 40 min, play: "il-long,pe-t", team: 2+1}
  - {setting: 3v3, label: 80 min, play: "il-long,pe-t-80min", team: 2+1}
  - {setting: 3v3, label: 160 min, play: "il-long,pe-t-160min", team: 2+1}
  - {setting: 2v2, label: before fine-tuning, play: "heuristic,pe-t:pe-t-head", team: 1+1}
  - {setting: 2v2, label: the clicks, play: "heuristic,pe-t", team: 1+1}
  - {setting: 2v2, label: the paper's label, play: "heuristic,pe-t-future", team: 1+1}
  - {setting: 3v3, label: before fine-tuning, play: "il-long,pe-t:pe-t-head", team: 2+1}
  - {setting: 3v3, label: the clicks, play: "il-long,pe-t", team: 2+1}
  - {setting: 3v3, label: the paper's label, play: "il-long,pe-t-future", team: 2+1}
tables:
  table: {first_seed: 1000, seeds: 3, episodes: 50, rows: ["2v1 0 min", "2v1 10 min", "2v1 20 min", "2v1 40 min", "2v1 80 min", "2v1 160 min", "2v2 0 min", "2v2 10 min", "2v2 20 min", "2v2 40 min", "2v2 80 min", "2v2 160 min", "3v3 0 min", "3v3 10 min", "3v3 20 min", "3v3 40 min", "3v3 80 min", "3v3 160 min"]}
  play: {first_seed: 500, seeds: 2, episodes: 150, rows: ["2v2 before fine-tuning", "2v2 the clicks", "2v2 the paper's label", "3v3 before fine-tuning", "3v3 the clicks", "3v3 the paper's label"]}
comparisons:
  - [10 min over 0, 2v1, 10 min, 0 min]
  - [20 min over 0, 2v1, 20 min, 0 min]
  - [40 min over 0, 2v1, 40 min, 0 min]
  - [80 min over 0, 2v1, 80 min, 0 min]
  - [160 min over 0, 2v1, 160 min, 0 min]
  - [10 min over 0, 2v2, 10 min, 0 min]
  - [20 min over 0, 2v2, 20 min, 0 min]
  - [40 min over 0, 2v2, 40 min, 0 min]
  - [80 min over 0, 2v2, 80 min, 0 min]
  - [160 min over 0, 2v2, 160 min, 0 min]
  - [10 min over 0, 3v3, 10 min, 0 min]
  - [20 min over 0, 3v3, 20 min, 0 min]
  - [40 min over 0, 3v3, 40 min, 0 min]
  - [80 min over 0, 3v3, 80 min, 0 min]
  - [160 min over 0, 3v3, 160 min, 0 min]
  - [the clicks over before, 2v2, the clicks, before fine-tuning]
  - ["the paper's label over before", 2v2, "the paper's label", before fine-tuning]
  - ["the clicks over the paper's label", 2v2, the clicks, "the paper's label"]
  - [the clicks over before, 3v3, the clicks, before fine-tuning]
  - ["the paper's label over before", 3v3, "the paper's label", before fine-tuning]
  - ["the clicks over the paper's label", 3v3, the clicks, "the paper's label"]
