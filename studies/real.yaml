# The paper's robot experiments on the simulated robot domain (configs/domains/real.yaml under
# configs/profiles/real.yaml; docs/robots.md): 50 heuristic and 20 guided episodes (scripted
# operator) per setting of 2v1, 2v2, 3v2, 3v3; IL-Long and PE-T; heuristic, IL-Long and the paper's
# IL-Long + PE-T combinations on 20 episodes of seed 2000 (the paper's 20 trials) and on 3 x 50;
# and a pose-noise sweep on 3v3 at 0, 1, 2 and 4 times the domain's motion-capture noise (the
# heuristic team noisy all, seekers only, hiders only; IL-Long + PE-T 2+1). About an hour here.
title: The robot domain, simulated (the paper's real-robot table and a pose-noise sweep)
profile: [configs/domains/real.yaml, configs/profiles/real.yaml]
data:
  heuristic: work/real/d_heuristic.h5
  human: work/real/d_human_*.h5
  make: bash scripts/pipeline real work/real
runs_dir: work/real/runs
train_seeds: [42]
minutes: {data: 15, train: 12, game: 0.0033}
runs:
  il-long: {method: il-long, human: false}
  pe-t: {method: pe-t}
rows:
  - {setting: 2v1, label: heuristic, play: heuristic, paper: 11/20}
  - {setting: 2v1, label: il-long, play: il-long, paper: 10/20}
  - {setting: 2v1, label: il-long+pe-t 1+1, play: "il-long,pe-t", team: 1+1, paper: 12/20}
  - {setting: 2v2, label: heuristic, play: heuristic, paper: 10/20}
  - {setting: 2v2, label: il-long, play: il-long, paper: 7/20}
  - {setting: 2v2, label: il-long+pe-t 1+1, play: "il-long,pe-t", team: 1+1, paper: 11/20}
  - {setting: 3v2, label: heuristic, play: heuristic, paper: 13/20}
  - {setting: 3v2, label: il-long, play: il-long, paper: 15/20}
  - {setting: 3v2, label: il-long+pe-t 2+1, play: "il-long,pe-t", team: 2+1, paper: 16/20}
  - {setting: 3v2, label: il-long+pe-t 1+2, play: "il-long,pe-t", team: 1+2, paper: 17/20}
  - {setting: 3v3, label: heuristic, play: heuristic, set: [sim.noise.pose_position_std=0.01, sim.noise.pose_yaw_std=1, sim.noise.pose_dropout=0.02, sim.noise.pose_agents=all], paper: 11/20}
  - {setting: 3v3, label: il-long, play: il-long, paper: 9/20}
  - {setting: 3v3, label: il-long+pe-t 2+1, play: "il-long,pe-t", team: 2+1, set: [sim.noise.pose_position_std=0.01, sim.noise.pose_yaw_std=1, sim.noise.pose_dropout=0.02, sim.noise.pose_agents=all], paper: 16/20}
  - {setting: 3v3, label: il-long+pe-t 1+2, play: "il-long,pe-t", team: 1+2, paper: 16/20}
  - {setting: 3v3, label: heuristic noise x0, play: heuristic, set: [sim.noise.pose_position_std=0, sim.noise.pose_yaw_std=0, sim.noise.pose_dropout=0, sim.noise.pose_agents=all]}
  - {setting: 3v3, label: il-long+pe-t 2+1 noise x0, play: "il-long,pe-t", team: 2+1, set: [sim.noise.pose_position_std=0, sim.noise.pose_yaw_std=0, sim.noise.pose_dropout=0, sim.noise.pose_agents=all]}
  - {setting: 3v3, label: heuristic noise x0 seekers only, play: heuristic, set: [sim.noise.pose_position_std=0, sim.noise.pose_yaw_std=0, sim.noise.pose_dropout=0, sim.noise.pose_agents=seekers]}
  - {setting: 3v3, label: heuristic noise x0 hiders only, play: heuristic, set: [sim.noise.pose_position_std=0, sim.noise.pose_yaw_std=0, sim.noise.pose_dropout=0, sim.noise.pose_agents=hiders]}
  - {setting: 3v3, label: heuristic noise x1 seekers only, play: heuristic, set: [sim.noise.pose_position_std=0.01, sim.noise.pose_yaw_std=1, sim.noise.pose_dropout=0.02, sim.noise.pose_agents=seekers]}
  - {setting: 3v3, label: heuristic noise x1 hiders only, play: heuristic, set: [sim.noise.pose_position_std=0.01, sim.noise.pose_yaw_std=1, sim.noise.pose_dropout=0.02, sim.noise.pose_agents=hiders]}
  - {setting: 3v3, label: heuristic noise x2, play: heuristic, set: [sim.noise.pose_position_std=0.02, sim.noise.pose_yaw_std=2, sim.noise.pose_dropout=0.04, sim.noise.pose_agents=all]}
  - {setting: 3v3, label: il-long+pe-t 2+1 noise x2, play: "il-long,pe-t", team: 2+1, set: [sim.noise.pose_position_std=0.02, sim.noise.pose_yaw_std=2, sim.noise.pose_dropout=0.04, sim.noise.pose_agents=all]}
  - {setting: 3v3, label: heuristic noise x2 seekers only, play: heuristic, set: [sim.noise.pose_position_std=0.02, sim.noise.pose_yaw_std=2, sim.noise.pose_dropout=0.04, sim.noise.pose_agents=seekers]}
  - {setting: 3v3, label: heuristic noise x2 hiders only, play: heuristic, set: [sim.noise.pose_position_std=0.02, sim.noise.pose_yaw_std=2, sim.noise.pose_dropout=0.04, sim.noise.pose_agents=hiders]}
  - {setting: 3v3, label: heuristic noise x4, play: heuristic, set: [sim.noise.pose_position_std=0.04, sim.noise.pose_yaw_std=4, sim.noise.pose_dropout=0.08, sim.noise.pose_agents=all]}
  - {setting: 3v3, label: il-long+pe-t 2+1 noise x4, play: "il-long,pe-t", team: 2+1, set: [sim.noise.pose_position_std=0.04, sim.noise.pose_yaw_std=4, sim.noise.pose_dropout=0.08, sim.noise.pose_agents=all]}
  - {setting: 3v3, label: heuristic noise x4 seekers only, play: heuristic, set: [sim.noise.pose_position_std=0.04, sim.noise.pose_yaw_std=4, sim.noise.pose_dropout=0.08, sim.noise.pose_agents=seekers]}
  - {setting: 3v3, label: heuristic noise x4 hiders only, play: heuristic, set: [sim.noise.pose_position_std=0.04, sim.noise.pose_yaw_std=4, sim.noise.pose_dropout=0.08, sim.noise.pose_agents=hiders]}
tables:
  trials20: {first_seed: 2000, seeds: 1, episodes: 20, rows: ["2v1 heuristic", "2v1 il-long", "2v1 il-long+pe-t 1+1", "2v2 heuristic", "2v2 il-long", "2v2 il-long+pe-t 1+1", "3v2 heuristic", "3v2 il-long", "3v2 il-long+pe-t 2+1", "3v2 il-long+pe-t 1+2", "3v3 heuristic", "3v3 il-long", "3v3 il-long+pe-t 2+1", "3v3 il-long+pe-t 1+2"]}
  table: {first_seed: 1000, seeds: 3, episodes: 50, rows: ["2v1 heuristic", "2v1 il-long", "2v1 il-long+pe-t 1+1", "2v2 heuristic", "2v2 il-long", "2v2 il-long+pe-t 1+1", "3v2 heuristic", "3v2 il-long", "3v2 il-long+pe-t 2+1", "3v2 il-long+pe-t 1+2", "3v3 heuristic", "3v3 il-long", "3v3 il-long+pe-t 2+1", "3v3 il-long+pe-t 1+2"]}
  noise: {first_seed: 1000, seeds: 3, episodes: 50, rows: ["3v3 heuristic noise x0", "3v3 heuristic noise x0 seekers only", "3v3 heuristic noise x0 hiders only", "3v3 il-long+pe-t 2+1 noise x0", "3v3 heuristic", "3v3 heuristic noise x1 seekers only", "3v3 heuristic noise x1 hiders only", "3v3 il-long+pe-t 2+1", "3v3 heuristic noise x2", "3v3 heuristic noise x2 seekers only", "3v3 heuristic noise x2 hiders only", "3v3 il-long+pe-t 2+1 noise x2", "3v3 heuristic noise x4", "3v3 heuristic noise x4 seekers only", "3v3 heuristic noise x4 hiders only", "3v3 il-long+pe-t 2+1 noise x4"]}
comparisons:
  - [IL-Long over heuristic, 2v1, il-long, heuristic]
  - [IL-Long + PE-T 1+1 over IL-Long, 2v1, il-long+pe-t 1+1, il-long]
  - [IL-Long over heuristic, 2v2, il-long, heuristic]
  - [IL-Long + PE-T 1+1 over IL-Long, 2v2, il-long+pe-t 1+1, il-long]
  - [IL-Long over heuristic, 3v2, il-long, heuristic]
  - [IL-Long + PE-T 2+1 over IL-Long, 3v2, il-long+pe-t 2+1, il-long]
  - [IL-Long + PE-T 1+2 over IL-Long, 3v2, il-long+pe-t 1+2, il-long]
  - [IL-Long over heuristic, 3v3, il-long, heuristic]
  - [IL-Long + PE-T 2+1 over IL-Long, 3v3, il-long+pe-t 2+1, il-long]
  - [IL-Long + PE-T 1+2 over IL-Long, 3v3, il-long+pe-t 1+2, il-long]
  - [noise x0 over x1, 3v3, heuristic noise x0, heuristic]
  - [noise x2 over x1, 3v3, heuristic noise x2, heuristic]
  - [noise x4 over x1, 3v3, heuristic noise x4, heuristic]
  - [seekers noisy x4 over x0, 3v3, heuristic noise x4 seekers only, heuristic noise x0 seekers only]
  - [hiders noisy x4 over x0, 3v3, heuristic noise x4 hiders only, heuristic noise x0 hiders only]
  - [noise x4 over x0, 3v3, heuristic noise x4, heuristic noise x0]
  - [IL-Long + PE-T 2+1 noise x4 over x0, 3v3, il-long+pe-t 2+1 noise x4, il-long+pe-t 2+1 noise x0]
