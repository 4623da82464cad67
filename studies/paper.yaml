# The paper's protocol (configs/profiles/paper.yaml: 156 x 156 maps, 800 episodes a setting, 150
# epochs, CUDA) over its six settings and three training seeds, every row of the paper's
# simulation table (data/paper_results.csv) on 3 seeds x 150 episodes, each row beside the paper's
# figure. For a GPU with a CUDA LibTorch (scripts/build -DTorch_DIR=...); days on this 2-core CPU.
title: The paper's protocol, every row of its simulation table (a GPU study)
profile: configs/profiles/paper.yaml
data:
  heuristic: work/paper/d_heuristic.h5
  human: work/paper/d_human_*.h5
  make: bash scripts/pipeline paper work/paper
runs_dir: work/paper/runs
train_seeds: [42, 43, 44]
minutes: {data: 600, train: 600, train_from: 60, game: 0.02}
runs:
  il: {method: il, human: false}
  il-long: {method: il-long, human: false}
  il-ft: {method: il-ft, from: [il]}
  il-long-ft: {method: il-long-ft, from: [il-long]}
  pe-t: {method: pe-t}
  pe-n: {method: pe-n}
  pe-h: {method: pe-h, from: [il-long, pe-n]}
rows:
  - {setting: 2v1, label: heuristic, play: "heuristic", paper: "31.6 ± 3.6"}
  - {setting: 2v2, label: heuristic, play: "heuristic", paper: "23.3 ± 3.6"}
  - {setting: 3v2, label: heuristic, play: "heuristic", paper: "44.0 ± 1.1"}
  - {setting: 3v3, label: heuristic, play: "heuristic", paper: "36.4 ± 4.1"}
  - {setting: 4v3, label: heuristic, play: "heuristic", paper: "58.0 ± 3.3"}
  - {setting: 4v4, label: heuristic, play: "heuristic", paper: "48.7 ± 1.4"}
  - {setting: 2v1, label: il, play: "il", paper: "17.1 ± 3.1"}
  - {setting: 2v2, label: il, play: "il", paper: "7.1 ± 1.4"}
  - {setting: 3v2, label: il, play: "il", paper: "16.4 ± 1.3"}
  - {setting: 3v3, label: il, play: "il", paper: "12.0 ± 2.4"}
  - {setting: 4v3, label: il, play: "il", paper: "23.8 ± 3.5"}
  - {setting: 4v4, label: il, play: "il", paper: "19.1 ± 3.0"}
  - {setting: 2v1, label: il-long, play: "il-long", paper: "71.8 ± 3.1"}
  - {setting: 2v2, label: il-long, play: "il-long", paper: "55.3 ± 2.0"}
  - {setting: 3v2, label: il-long, play: "il-long", paper: "77.6 ± 1.7"}
  - {setting: 3v3, label: il-long, play: "il-long", paper: "66.4 ± 0.8"}
  - {setting: 4v3, label: il-long, play: "il-long", paper: "85.1 ± 1.7"}
  - {setting: 4v4, label: il-long, play: "il-long", paper: "81.3 ± 3.8"}
  - {setting: 2v1, label: il-ft, play: "il-ft", paper: "18.9 ± 2.3"}
  - {setting: 2v2, label: il-ft, play: "il-ft", paper: "7.0 ± 2.1"}
  - {setting: 3v2, label: il-ft, play: "il-ft", paper: "28.9 ± 1.7"}
  - {setting: 3v3, label: il-ft, play: "il-ft", paper: "19.3 ± 0.9"}
  - {setting: 4v3, label: il-ft, play: "il-ft", paper: "38.7 ± 2.8"}
  - {setting: 4v4, label: il-ft, play: "il-ft", paper: "14.4 ± 1.7"}
  - {setting: 2v1, label: il-long-ft, play: "il-long-ft", paper: "64.7 ± 0.5"}
  - {setting: 2v2, label: il-long-ft, play: "il-long-ft", paper: "46.2 ± 3.5"}
  - {setting: 3v2, label: il-long-ft, play: "il-long-ft", paper: "74.7 ± 0.5"}
  - {setting: 3v3, label: il-long-ft, play: "il-long-ft", paper: "66.0 ± 5.0"}
  - {setting: 4v3, label: il-long-ft, play: "il-long-ft", paper: "88.0 ± 2.0"}
  - {setting: 4v4, label: il-long-ft, play: "il-long-ft", paper: "80.7 ± 1.4"}
  - {setting: 2v1, label: pe-n, play: "pe-n", paper: "59.6 ± 3.6"}
  - {setting: 2v2, label: pe-n, play: "pe-n", paper: "46.4 ± 1.6"}
  - {setting: 3v2, label: pe-n, play: "pe-n", paper: "75.6 ± 0.8"}
  - {setting: 3v3, label: pe-n, play: "pe-n", paper: "51.3 ± 2.4"}
  - {setting: 4v3, label: pe-n, play: "pe-n", paper: "88.4 ± 0.6"}
  - {setting: 4v4, label: pe-n, play: "pe-n", paper: "73.6 ± 2.1"}
  - {setting: 2v1, label: pe-h, play: "pe-h", paper: "71.8 ± 3.2"}
  - {setting: 2v2, label: pe-h, play: "pe-h", paper: "51.6 ± 4.0"}
  - {setting: 3v2, label: pe-h, play: "pe-h", paper: "70.2 ± 0.6"}
  - {setting: 3v3, label: pe-h, play: "pe-h", paper: "58.2 ± 2.1"}
  - {setting: 4v3, label: pe-h, play: "pe-h", paper: "84.9 ± 3.3"}
  - {setting: 4v4, label: pe-h, play: "pe-h", paper: "81.6 ± 3.6"}
  - {setting: 2v1, label: pe-t, play: "pe-t", paper: "78.7 ± 1.9"}
  - {setting: 2v2, label: pe-t, play: "pe-t", paper: "67.3 ± 2.9"}
  - {setting: 3v2, label: pe-t, play: "pe-t", paper: "90.9 ± 1.4"}
  - {setting: 3v3, label: pe-t, play: "pe-t", paper: "86.0 ± 4.3"}
  - {setting: 4v3, label: pe-t, play: "pe-t", paper: "94.7 ± 2.7"}
  - {setting: 4v4, label: pe-t, play: "pe-t", paper: "94.2 ± 1.4"}
  - {setting: 2v1, label: il-long+il-long-ft 1+1, play: "il-long,il-long-ft", team: 1+1, paper: "71.8 ± 0.8"}
  - {setting: 2v2, label: il-long+il-long-ft 1+1, play: "il-long,il-long-ft", team: 1+1, paper: "53.1 ± 5.1"}
  - {setting: 3v2, label: il-long+il-long-ft 2+1, play: "il-long,il-long-ft", team: 2+1, paper: "83.1 ± 2.3"}
  - {setting: 3v2, label: il-long+il-long-ft 1+2, play: "il-long,il-long-ft", team: 1+2, paper: "86.0 ± 1.4"}
  - {setting: 3v3, label: il-long+il-long-ft 2+1, play: "il-long,il-long-ft", team: 2+1, paper: "74.9 ± 0.8"}
  - {setting: 3v3, label: il-long+il-long-ft 1+2, play: "il-long,il-long-ft", team: 1+2, paper: "74.7 ± 2.0"}
  - {setting: 4v3, label: il-long+il-long-ft 3+1, play: "il-long,il-long-ft", team: 3+1, paper: "92.4 ± 1.3"}
  - {setting: 4v3, label: il-long+il-long-ft 2+2, play: "il-long,il-long-ft", team: 2+2, paper: "88.7 ± 0.0"}
  - {setting: 4v3, label: il-long+il-long-ft 1+3, play: "il-long,il-long-ft", team: 1+3, paper: "92.4 ± 1.1"}
  - {setting: 4v4, label: il-long+il-long-ft 3+1, play: "il-long,il-long-ft", team: 3+1, paper: "87.1 ± 1.4"}
  - {setting: 4v4, label: il-long+il-long-ft 2+2, play: "il-long,il-long-ft", team: 2+2, paper: "89.6 ± 3.0"}
  - {setting: 4v4, label: il-long+il-long-ft 1+3, play: "il-long,il-long-ft", team: 1+3, paper: "87.1 ± 2.3"}
  - {setting: 2v1, label: il-long+pe-n 1+1, play: "il-long,pe-n", team: 1+1, paper: "74.4 ± 1.3"}
  - {setting: 2v2, label: il-long+pe-n 1+1, play: "il-long,pe-n", team: 1+1, paper: "50.0 ± 4.3"}
  - {setting: 3v2, label: il-long+pe-n 2+1, play: "il-long,pe-n", team: 2+1, paper: "83.3 ± 2.0"}
  - {setting: 3v2, label: il-long+pe-n 1+2, play: "il-long,pe-n", team: 1+2, paper: "86.2 ± 0.6"}
  - {setting: 3v3, label: il-long+pe-n 2+1, play: "il-long,pe-n", team: 2+1, paper: "76.2 ± 2.5"}
  - {setting: 3v3, label: il-long+pe-n 1+2, play: "il-long,pe-n", team: 1+2, paper: "77.3 ± 2.4"}
  - {setting: 4v3, label: il-long+pe-n 3+1, play: "il-long,pe-n", team: 3+1, paper: "89.8 ± 1.4"}
  - {setting: 4v3, label: il-long+pe-n 2+2, play: "il-long,pe-n", team: 2+2, paper: "92.9 ± 2.1"}
  - {setting: 4v3, label: il-long+pe-n 1+3, play: "il-long,pe-n", team: 1+3, paper: "90.9 ± 0.8"}
  - {setting: 4v4, label: il-long+pe-n 3+1, play: "il-long,pe-n", team: 3+1, paper: "89.8 ± 3.0"}
  - {setting: 4v4, label: il-long+pe-n 2+2, play: "il-long,pe-n", team: 2+2, paper: "90.4 ± 0.3"}
  - {setting: 4v4, label: il-long+pe-n 1+3, play: "il-long,pe-n", team: 1+3, paper: "88.0 ± 0.9"}
  - {setting: 2v1, label: il-long+pe-h 1+1, play: "il-long,pe-h", team: 1+1, paper: "84.2 ± 0.8"}
  - {setting: 2v2, label: il-long+pe-h 1+1, play: "il-long,pe-h", team: 1+1, paper: "71.3 ± 0.5"}
  - {setting: 3v2, label: il-long+pe-h 2+1, play: "il-long,pe-h", team: 2+1, paper: "87.8 ± 2.5"}
  - {setting: 3v2, label: il-long+pe-h 1+2, play: "il-long,pe-h", team: 1+2, paper: "85.6 ± 4.2"}
  - {setting: 3v3, label: il-long+pe-h 2+1, play: "il-long,pe-h", team: 2+1, paper: "77.3 ± 5.0"}
  - {setting: 3v3, label: il-long+pe-h 1+2, play: "il-long,pe-h", team: 1+2, paper: "76.0 ± 1.9"}
  - {setting: 4v3, label: il-long+pe-h 3+1, play: "il-long,pe-h", team: 3+1, paper: "94.2 ± 2.5"}
  - {setting: 4v3, label: il-long+pe-h 2+2, play: "il-long,pe-h", team: 2+2, paper: "93.3 ± 0.5"}
  - {setting: 4v3, label: il-long+pe-h 1+3, play: "il-long,pe-h", team: 1+3, paper: "93.1 ± 0.8"}
  - {setting: 4v4, label: il-long+pe-h 3+1, play: "il-long,pe-h", team: 3+1, paper: "90.0 ± 2.5"}
  - {setting: 4v4, label: il-long+pe-h 2+2, play: "il-long,pe-h", team: 2+2, paper: "92.4 ± 1.7"}
  - {setting: 4v4, label: il-long+pe-h 1+3, play: "il-long,pe-h", team: 1+3, paper: "89.8 ± 3.3"}
  - {setting: 2v1, label: il-long+pe-t 1+1, play: "il-long,pe-t", team: 1+1, paper: "89.3 ± 2.0"}
  - {setting: 2v2, label: il-long+pe-t 1+1, play: "il-long,pe-t", team: 1+1, paper: "72.2 ± 3.3"}
  - {setting: 3v2, label: il-long+pe-t 2+1, play: "il-long,pe-t", team: 2+1, paper: "91.3 ± 2.4"}
  - {setting: 3v2, label: il-long+pe-t 1+2, play: "il-long,pe-t", team: 1+2, paper: "94.9 ± 1.4"}
  - {setting: 3v3, label: il-long+pe-t 2+1, play: "il-long,pe-t", team: 2+1, paper: "83.1 ± 1.7"}
  - {setting: 3v3, label: il-long+pe-t 1+2, play: "il-long,pe-t", team: 1+2, paper: "86.2 ± 0.6"}
  - {setting: 4v3, label: il-long+pe-t 3+1, play: "il-long,pe-t", team: 3+1, paper: "90.9 ± 1.1"}
  - {setting: 4v3, label: il-long+pe-t 2+2, play: "il-long,pe-t", team: 2+2, paper: "96.4 ± 1.7"}
  - {setting: 4v3, label: il-long+pe-t 1+3, play: "il-long,pe-t", team: 1+3, paper: "96.2 ± 0.6"}
  - {setting: 4v4, label: il-long+pe-t 3+1, play: "il-long,pe-t", team: 3+1, paper: "92.0 ± 2.0"}
  - {setting: 4v4, label: il-long+pe-t 2+2, play: "il-long,pe-t", team: 2+2, paper: "93.6 ± 1.4"}
  - {setting: 4v4, label: il-long+pe-t 1+3, play: "il-long,pe-t", team: 1+3, paper: "93.3 ± 0.9"}
tables:
  table:
    first_seed: 1000
    seeds: 3
    episodes: 150
    rows:
      - "2v1 heuristic"
      - "2v2 heuristic"
      - "3v2 heuristic"
      - "3v3 heuristic"
      - "4v3 heuristic"
      - "4v4 heuristic"
      - "2v1 il"
      - "2v2 il"
      - "3v2 il"
      - "3v3 il"
      - "4v3 il"
      - "4v4 il"
      - "2v1 il-long"
      - "2v2 il-long"
      - "3v2 il-long"
      - "3v3 il-long"
      - "4v3 il-long"
      - "4v4 il-long"
      - "2v1 il-ft"
      - "2v2 il-ft"
      - "3v2 il-ft"
      - "3v3 il-ft"
      - "4v3 il-ft"
      - "4v4 il-ft"
      - "2v1 il-long-ft"
      - "2v2 il-long-ft"
      - "3v2 il-long-ft"
      - "3v3 il-long-ft"
      - "4v3 il-long-ft"
      - "4v4 il-long-ft"
      - "2v1 pe-n"
      - "2v2 pe-n"
      - "3v2 pe-n"
      - "3v3 pe-n"
      - "4v3 pe-n"
      - "4v4 pe-n"
      - "2v1 pe-h"
      - "2v2 pe-h"
      - "3v2 pe-h"
      - "3v3 pe-h"
      - "4v3 pe-h"
      - "4v4 pe-h"
      - "2v1 pe-t"
      - "2v2 pe-t"
      - "3v2 pe-t"
      - "3v3 pe-t"
      - "4v3 pe-t"
      - "4v4 pe-t"
      - "2v1 il-long+il-long-ft 1+1"
      - "2v2 il-long+il-long-ft 1+1"
      - "3v2 il-long+il-long-ft 2+1"
      - "3v2 il-long+il-long-ft 1+2"
      - "3v3 il-long+il-long-ft 2+1"
      - "3v3 il-long+il-long-ft 1+2"
      - "4v3 il-long+il-long-ft 3+1"
      - "4v3 il-long+il-long-ft 2+2"
      - "4v3 il-long+il-long-ft 1+3"
      - "4v4 il-long+il-long-ft 3+1"
      - "4v4 il-long+il-long-ft 2+2"
      - "4v4 il-long+il-long-ft 1+3"
      - "2v1 il-long+pe-n 1+1"
      - "2v2 il-long+pe-n 1+1"
      - "3v2 il-long+pe-n 2+1"
      - "3v2 il-long+pe-n 1+2"
      - "3v3 il-long+pe-n 2+1"
      - "3v3 il-long+pe-n 1+2"
      - "4v3 il-long+pe-n 3+1"
      - "4v3 il-long+pe-n 2+2"
      - "4v3 il-long+pe-n 1+3"
      - "4v4 il-long+pe-n 3+1"
      - "4v4 il-long+pe-n 2+2"
      - "4v4 il-long+pe-n 1+3"
      - "2v1 il-long+pe-h 1+1"
      - "2v2 il-long+pe-h 1+1"
      - "3v2 il-long+pe-h 2+1"
      - "3v2 il-long+pe-h 1+2"
      - "3v3 il-long+pe-h 2+1"
      - "3v3 il-long+pe-h 1+2"
      - "4v3 il-long+pe-h 3+1"
      - "4v3 il-long+pe-h 2+2"
      - "4v3 il-long+pe-h 1+3"
      - "4v4 il-long+pe-h 3+1"
      - "4v4 il-long+pe-h 2+2"
      - "4v4 il-long+pe-h 1+3"
      - "2v1 il-long+pe-t 1+1"
      - "2v2 il-long+pe-t 1+1"
      - "3v2 il-long+pe-t 2+1"
      - "3v2 il-long+pe-t 1+2"
      - "3v3 il-long+pe-t 2+1"
      - "3v3 il-long+pe-t 1+2"
      - "4v3 il-long+pe-t 3+1"
      - "4v3 il-long+pe-t 2+2"
      - "4v3 il-long+pe-t 1+3"
      - "4v4 il-long+pe-t 3+1"
      - "4v4 il-long+pe-t 2+2"
      - "4v4 il-long+pe-t 1+3"
comparisons:
  - [PE-T over IL-Long, 2v1, pe-t, il-long]
  - [IL-Long over heuristic, 2v1, il-long, heuristic]
  - [IL-Long + PE-T 1+1 over IL-Long, 2v1, il-long+pe-t 1+1, il-long]
  - [PE-T over IL-Long, 2v2, pe-t, il-long]
  - [IL-Long over heuristic, 2v2, il-long, heuristic]
  - [IL-Long + PE-T 1+1 over IL-Long, 2v2, il-long+pe-t 1+1, il-long]
  - [PE-T over IL-Long, 3v2, pe-t, il-long]
  - [IL-Long over heuristic, 3v2, il-long, heuristic]
  - [IL-Long + PE-T 2+1 over IL-Long, 3v2, il-long+pe-t 2+1, il-long]
  - [PE-T over IL-Long, 3v3, pe-t, il-long]
  - [IL-Long over heuristic, 3v3, il-long, heuristic]
  - [IL-Long + PE-T 2+1 over IL-Long, 3v3, il-long+pe-t 2+1, il-long]
  - [PE-T over IL-Long, 4v3, pe-t, il-long]
  - [IL-Long over heuristic, 4v3, il-long, heuristic]
  - [IL-Long + PE-T 3+1 over IL-Long, 4v3, il-long+pe-t 3+1, il-long]
  - [PE-T over IL-Long, 4v4, pe-t, il-long]
  - [IL-Long over heuristic, 4v4, il-long, heuristic]
  - [IL-Long + PE-T 3+1 over IL-Long, 4v4, il-long+pe-t 3+1, il-long]
