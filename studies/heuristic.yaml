# The paper's heuristic row with its full protocol (3 seeds x 150 episodes per setting, the
# defaults: 156 x 156 maps play no part in a heuristic team), beside the paper's figures.
title: The heuristic teams on the paper's six settings
profile: configs/default.yaml
data: {heuristic: none, human: none, make: "true"}
runs_dir: work/heuristic
train_seeds: [42]
minutes: {game: 0.002}
runs: {}
rows:
  - {setting: 2v1, label: heuristic, play: heuristic, paper: "31.6 ± 3.6"}
  - {setting: 2v2, label: heuristic, play: heuristic, paper: "23.3 ± 3.6"}
  - {setting: 3v2, label: heuristic, play: heuristic, paper: "44.0 ± 1.1"}
  - {setting: 3v3, label: heuristic, play: heuristic, paper: "36.4 ± 4.1"}
  - {setting: 4v3, label: heuristic, play: heuristic, paper: "58.0 ± 3.3"}
  - {setting: 4v4, label: heuristic, play: heuristic, paper: "48.7 ± 1.4"}
tables:
  table: {first_seed: 1000, seeds: 3, episodes: 150, rows: ["2v1 heuristic", "2v2 heuristic", "3v2 heuristic", "3v3 heuristic", "4v3 heuristic", "4v4 heuristic"]}
