# The cpu profile at 48 x 48 over three training seeds, second machine: a 2-core AMD EPYC with
# AVX-512, trained from an empty folder with the build of commit 9d52c2c (results/second-machine/README.md);
# today's kind of machine: README's headline table is this study's. Its games: results/second-machine/games/.
title: The 48 x 48 cpu profile, training seeds 42-44 (AVX-512 machine, README's headline)
profile: [configs/profiles/cpu.yaml, configs/profiles/cpu-paper-pe-t.yaml]  # the paper's PE-T
# Built with work/bin/hns-s9 (not in a fresh clone; `scripts/study --hns BINARY` runs another): 8411547 (methods: blocks); the own-frame PE-T runs and their games: 45be41d and 8411547 (training code alike); every other row ran on 9d52c2c's build
data:  # the pipeline's datasets; make: what writes them where heuristic is missing
  heuristic: work/cpu/d_heuristic.h5,work/cpu/d_aggregate_1.h5
  human: work/cpu/d_human_*.h5
  make: bash scripts/pipeline cpu work/cpu
runs_dir: work/cpu/runs
train_seeds: [42, 43, 44]
runs:  # NAME: method, from (runs whose finished stages it reuses), set (overrides), human (false: no D_human)
  il-long: {method: il-long, human: false}
  pe-t: {method: pe-t}  # the paper's PE-T (cpu-paper-pe-t.yaml in the profile list)
  il: {method: il, human: false}
  il-ft: {method: il-ft, from: [il]}
  il-ft-future: {method: il-ft, from: [il-ft, il], set: [train.human_target=future]}
  il-long-ft: {method: il-long-ft, from: [il-long]}
  il-long-ft-future: {method: il-long-ft, from: [il-long-ft, il-long], set: [train.human_target=future]}
  pe-n: {method: pe-n}
  pe-n-future: {method: pe-n, from: [pe-n], set: [train.human_target=future]}
  pe-h: {method: pe-h, from: [il-long, pe-n]}
  pe-h-future: {method: pe-h, from: [pe-h, il-long, pe-n], set: [train.human_target=future]}
  pe-t-future: {method: pe-t, from: [pe-t], set: [train.human_target=future]}
  pe-t-own01: {method: pe-t, set: [train.team_frame=own, train.human_share=0.1]}  # the profile's PE-T (methods.pe-t)
  pe-t-own01-10min: {method: pe-t, from: [pe-t-own01], set: [train.team_frame=own, train.human_share=0.1, train.guidance_minutes=10]}
  pe-t-own01-20min: {method: pe-t, from: [pe-t-own01], set: [train.team_frame=own, train.human_share=0.1, train.guidance_minutes=20]}
readme:  # README.md's headline table: [setting, row label, as README shows it, the paper's figure]
  table: table
  rows:
    - [3v3, heuristic, heuristic, 36.4 ± 4.1]
    - [3v3, il-long, IL-Long, 66.4 ± 0.8]
    - [3v3, "pe-t (own frame, share 0.1)", PE-T, 86.0 ± 4.3]
    - [3v3, "pe-t (paper's)", "PE-T, the paper's team frame and batches", 86.0 ± 4.3]
    - [3v3, "il-long+pe-t (own frame, share 0.1)", IL-Long + PE-T (2+1), 83.1 ± 1.7]
    - [3v3, "il-long+pe-t (paper's)", "IL-Long + PE-T (2+1), the paper's PE-T", 83.1 ± 1.7]
    - [2v1, heuristic, heuristic, 31.6 ± 3.6]
    - [2v1, il-long, IL-Long, 71.8 ± 3.1]
    - [2v1, "pe-t (own frame, share 0.1)", PE-T, 78.7 ± 1.9]
rows:  # SETTING and LABEL name a row; play: the policies (RUN or RUN:STAGE, heuristic), team: K+M
  - {setting: 3v3, label: "pe-t (own frame, share 0.1)", play: pe-t-own01}
  - {setting: 3v3, label: "pe-t (own frame, before fine-tuning)", play: "pe-t-own01:pe-t-head"}
  - {setting: 2v1, label: "pe-t (own frame, share 0.1)", play: pe-t-own01}
  - {setting: 3v3, label: "il-long+pe-t (own frame, share 0.1)", play: "il-long,pe-t-own01", team: "2+1"}
  - {setting: 2v1, label: "il-long+pe-t (own frame, share 0.1)", play: "il-long,pe-t-own01", team: "1+1"}
  - {setting: 3v3, label: "pe-t (own frame, 10 min)", play: pe-t-own01-10min}
  - {setting: 3v3, label: "pe-t (own frame, 20 min)", play: pe-t-own01-20min}
  - {setting: 3v3, label: "il-long+pe-t (own frame, before fine-tuning)", play: "il-long,pe-t-own01:pe-t-head", team: "2+1"}
  - {setting: 3v3, label: "il-long+pe-t (own frame, 10 min)", play: "il-long,pe-t-own01-10min", team: "2+1"}
  - {setting: 3v3, label: "il-long+pe-t (own frame, 20 min)", play: "il-long,pe-t-own01-20min", team: "2+1"}
  - {setting: 2v1, label: "heuristic+pe-t (own frame, before fine-tuning)", play: "heuristic,pe-t-own01:pe-t-head", team: "1+1"}
  - {setting: 2v1, label: "heuristic+pe-t (own frame, 10 min)", play: "heuristic,pe-t-own01-10min", team: "1+1"}
  - {setting: 2v1, label: "heuristic+pe-t (own frame, 20 min)", play: "heuristic,pe-t-own01-20min", team: "1+1"}
  - {setting: 2v1, label: "heuristic+pe-t (own frame, share 0.1)", play: "heuristic,pe-t-own01", team: "1+1"}
  - {setting: 2v2, label: "heuristic+pe-t (own frame, before fine-tuning)", play: "heuristic,pe-t-own01:pe-t-head", team: "1+1"}
  - {setting: 2v2, label: "heuristic+pe-t (own frame, 10 min)", play: "heuristic,pe-t-own01-10min", team: "1+1"}
  - {setting: 2v2, label: "heuristic+pe-t (own frame, 20 min)", play: "heuristic,pe-t-own01-20min", team: "1+1"}
  - {setting: 2v2, label: "heuristic+pe-t (own frame, share 0.1)", play: "heuristic,pe-t-own01", team: "1+1"}
  - {setting: 3v3, label: heuristic, play: heuristic}
  - {setting: 3v3, label: il-long, play: il-long}
  - {setting: 3v3, label: "pe-t (paper's)", play: pe-t}
  - {setting: 3v3, label: "il-long+pe-t (paper's, 1+2)", play: "il-long,pe-t", team: "1+2"}
  - {setting: 2v1, label: heuristic, play: heuristic}
  - {setting: 2v1, label: il-long, play: il-long}
  - {setting: 2v1, label: "pe-t (paper's)", play: pe-t}
  - {setting: 3v3, label: "il-long+pe-t (paper's, before fine-tuning)", play: "il-long,pe-t:pe-t-head", team: "2+1"}
  - {setting: 3v3, label: "il-long+pe-t (paper's)", play: "il-long,pe-t", team: "2+1"}
  - {setting: 3v3, label: "il-long+pe-t (paper's, future)", play: "il-long,pe-t-future", team: "2+1"}
  - {setting: 2v1, label: "il-long+pe-t (paper's, before fine-tuning)", play: "il-long,pe-t:pe-t-head", team: "1+1"}
  - {setting: 2v1, label: "il-long+pe-t (paper's)", play: "il-long,pe-t", team: "1+1"}
  - {setting: 2v1, label: "il-long+pe-t (paper's, future)", play: "il-long,pe-t-future", team: "1+1"}
  - {setting: 2v1, label: "heuristic+pe-t (paper's, before fine-tuning)", play: "heuristic,pe-t:pe-t-head", team: "1+1"}
  - {setting: 2v1, label: "heuristic+pe-t (paper's)", play: "heuristic,pe-t", team: "1+1"}
  - {setting: 2v1, label: "heuristic+pe-t (paper's, future)", play: "heuristic,pe-t-future", team: "1+1"}
  - {setting: 2v2, label: "heuristic+pe-t (paper's, before fine-tuning)", play: "heuristic,pe-t:pe-t-head", team: "1+1"}
  - {setting: 2v2, label: "heuristic+pe-t (paper's)", play: "heuristic,pe-t", team: "1+1"}
  - {setting: 2v2, label: "heuristic+pe-t (paper's, future)", play: "heuristic,pe-t-future", team: "1+1"}
  - {setting: 3v3, label: il, play: il}
  - {setting: 3v3, label: il-ft, play: il-ft}
  - {setting: 3v3, label: il-long-ft, play: il-long-ft}
  - {setting: 3v3, label: pe-n, play: pe-n}
  - {setting: 3v3, label: pe-h, play: pe-h}
  - {setting: 2v1, label: il, play: il}
  - {setting: 2v1, label: il-ft, play: il-ft}
  - {setting: 2v1, label: il-long-ft, play: il-long-ft}
  - {setting: 2v1, label: pe-n, play: pe-n}
  - {setting: 2v1, label: pe-h, play: pe-h}
  - {setting: 3v3, label: "il-ft (future)", play: il-ft-future}
  - {setting: 3v3, label: "il-long-ft (future)", play: il-long-ft-future}
  - {setting: 3v3, label: "pe-n (future)", play: pe-n-future}
  - {setting: 3v3, label: "pe-h (future)", play: pe-h-future}
  - {setting: 2v1, label: "il-ft (future)", play: il-ft-future}
  - {setting: 2v1, label: "il-long-ft (future)", play: il-long-ft-future}
  - {setting: 2v1, label: "pe-n (future)", play: pe-n-future}
  - {setting: 2v1, label: "pe-h (future)", play: pe-h-future}
  - {setting: 3v3, label: "pe-t (paper's, before fine-tuning)", play: "pe-t:pe-t-head"}
  - {setting: 3v3, label: "pe-t (paper's, future)", play: pe-t-future}
  - {setting: 2v1, label: "pe-t (paper's, before fine-tuning)", play: "pe-t:pe-t-head"}
  - {setting: 2v1, label: "pe-t (paper's, future)", play: pe-t-future}
  - {setting: 3v3, label: "il-long+il-long-ft", play: "il-long,il-long-ft", team: "2+1"}
  - {setting: 3v3, label: "il-long+il-long-ft (1+2)", play: "il-long,il-long-ft", team: "1+2"}
  - {setting: 2v1, label: "il-long+il-long-ft", play: "il-long,il-long-ft", team: "1+1"}
  - {setting: 3v3, label: "il-long+pe-n", play: "il-long,pe-n", team: "2+1"}
  - {setting: 3v3, label: "il-long+pe-n (1+2)", play: "il-long,pe-n", team: "1+2"}
  - {setting: 2v1, label: "il-long+pe-n", play: "il-long,pe-n", team: "1+1"}
  - {setting: 3v3, label: "il-long+pe-h", play: "il-long,pe-h", team: "2+1"}
  - {setting: 3v3, label: "il-long+pe-h (1+2)", play: "il-long,pe-h", team: "1+2"}
  - {setting: 2v1, label: "il-long+pe-h", play: "il-long,pe-h", team: "1+1"}
  - {setting: 3v3, label: "il-long+il-long-ft (future)", play: "il-long,il-long-ft-future", team: "2+1"}
tables:
  table:
    first_seed: 1000
    seeds: 3
    episodes: 150
    rows:
      - "3v3 heuristic"
      - "3v3 il-long"
      - "3v3 pe-t (paper's)"
      - "2v1 heuristic"
      - "2v1 il-long"
      - "2v1 pe-t (paper's)"
      - "3v3 pe-t (own frame, share 0.1)"
      - "3v3 pe-t (own frame, before fine-tuning)"
      - "3v3 il-long+pe-t (own frame, share 0.1)"
      - "2v1 pe-t (own frame, share 0.1)"
      - "2v1 il-long+pe-t (own frame, share 0.1)"
      - "3v3 il-long+pe-t (paper's, before fine-tuning)"
      - "3v3 il-long+pe-t (paper's)"
      - "3v3 il-long+pe-t (paper's, future)"
      - "2v1 il-long+pe-t (paper's, before fine-tuning)"
      - "2v1 il-long+pe-t (paper's)"
      - "2v1 il-long+pe-t (paper's, future)"
      - "2v2 heuristic+pe-t (paper's, before fine-tuning)"
      - "2v2 heuristic+pe-t (paper's)"
      - "2v2 heuristic+pe-t (paper's, future)"
      - "3v3 il"
      - "3v3 il-ft"
      - "3v3 il-long-ft"
      - "3v3 pe-n"
      - "3v3 pe-h"
      - "2v1 il"
      - "2v1 il-ft"
      - "2v1 il-long-ft"
      - "2v1 pe-n"
      - "2v1 pe-h"
      - "3v3 il-ft (future)"
      - "3v3 il-long-ft (future)"
      - "3v3 pe-n (future)"
      - "3v3 pe-h (future)"
      - "2v1 il-ft (future)"
      - "2v1 il-long-ft (future)"
      - "2v1 pe-n (future)"
      - "2v1 pe-h (future)"
      - "3v3 pe-t (paper's, before fine-tuning)"
      - "3v3 pe-t (paper's, future)"
      - "2v1 pe-t (paper's, before fine-tuning)"
      - "2v1 pe-t (paper's, future)"
      - "3v3 il-long+il-long-ft"
      - "3v3 il-long+il-long-ft (1+2)"
      - "2v1 il-long+il-long-ft"
      - "3v3 il-long+pe-n"
      - "2v1 il-long+pe-n"
      - "3v3 il-long+pe-h"
      - "2v1 il-long+pe-h"
      - "3v3 il-long+il-long-ft (future)"
  guidance:  # the profile's PE-T fine-tuned on 0, 10, 20 and 40 minutes of the planner's clicks
    first_seed: 1000
    seeds: 3
    episodes: 150
    rows:
      - "3v3 pe-t (own frame, before fine-tuning)"
      - "3v3 pe-t (own frame, 10 min)"
      - "3v3 pe-t (own frame, 20 min)"
      - "3v3 pe-t (own frame, share 0.1)"
      - "3v3 il-long+pe-t (own frame, before fine-tuning)"
      - "3v3 il-long+pe-t (own frame, 10 min)"
      - "3v3 il-long+pe-t (own frame, 20 min)"
      - "3v3 il-long+pe-t (own frame, share 0.1)"
      - "2v1 heuristic+pe-t (own frame, before fine-tuning)"
      - "2v1 heuristic+pe-t (own frame, 10 min)"
      - "2v1 heuristic+pe-t (own frame, 20 min)"
      - "2v1 heuristic+pe-t (own frame, share 0.1)"
      - "2v2 heuristic+pe-t (own frame, before fine-tuning)"
      - "2v2 heuristic+pe-t (own frame, 10 min)"
      - "2v2 heuristic+pe-t (own frame, 20 min)"
      - "2v2 heuristic+pe-t (own frame, share 0.1)"
  table_3x50:
    first_seed: 1000
    seeds: 3
    episodes: 50
    rows:
      - "3v3 heuristic"
      - "3v3 il-long"
      - "3v3 pe-t (paper's)"
      - "2v1 heuristic"
      - "2v1 il-long"
      - "2v1 pe-t (paper's)"
      - "3v3 pe-t (paper's, before fine-tuning)"
      - "3v3 pe-t (paper's, future)"
      - "2v1 pe-t (paper's, before fine-tuning)"
      - "2v1 pe-t (paper's, future)"
  table_tune500:
    first_seed: 500
    seeds: 2
    episodes: 150
    rows:
      - "3v3 il-long"
      - "3v3 pe-t (paper's)"
      - "2v1 heuristic"
      - "2v1 il-long"
      - "2v1 pe-t (paper's)"
      - "3v3 il-long+pe-t (paper's, before fine-tuning)"
      - "3v3 il-long+pe-t (paper's)"
      - "3v3 il-long+pe-t (paper's, future)"
      - "2v1 il-long+pe-t (paper's, before fine-tuning)"
      - "2v1 il-long+pe-t (paper's)"
      - "2v1 il-long+pe-t (paper's, future)"
      - "2v1 heuristic+pe-t (paper's, before fine-tuning)"
      - "2v1 heuristic+pe-t (paper's)"
      - "2v1 heuristic+pe-t (paper's, future)"
      - "2v2 heuristic+pe-t (paper's, before fine-tuning)"
      - "2v2 heuristic+pe-t (paper's)"
      - "2v2 heuristic+pe-t (paper's, future)"
      - "3v3 pe-t (paper's, before fine-tuning)"
      - "3v3 pe-t (paper's, future)"
      - "2v1 pe-t (paper's, before fine-tuning)"
      - "2v1 pe-t (paper's, future)"
comparisons:  # [name, setting, row A, row B]: A over B, paired on the same games
  - ["IL-Long over the heuristic", 3v3, il-long, heuristic]
  - ["PE-T (paper's) over IL-Long", 3v3, "pe-t (paper's)", il-long]
  - ["IL-Long + PE-T (paper's) 1+2 over IL-Long", 3v3, "il-long+pe-t (paper's, 1+2)", il-long]
  - ["IL-Long over the heuristic", 2v1, il-long, heuristic]
  - ["PE-T (paper's) over IL-Long", 2v1, "pe-t (paper's)", il-long]
  - ["IL-Long + PE-T (paper's) 2+1 over IL-Long", 3v3, "il-long+pe-t (paper's)", il-long]
  - ["IL-Long + PE-T (paper's) 2+1 before fine-tuning over IL-Long", 3v3, "il-long+pe-t (paper's, before fine-tuning)", il-long]
  - ["IL-Long + PE-T (paper's) 2+1 on the paper's label over IL-Long", 3v3, "il-long+pe-t (paper's, future)", il-long]
  - ["IL-Long + PE-T (paper's) 2+1 after fine-tuning over before", 3v3, "il-long+pe-t (paper's)", "il-long+pe-t (paper's, before fine-tuning)"]
  - ["IL-Long + PE-T (paper's) 2+1 on the paper's label over before fine-tuning", 3v3, "il-long+pe-t (paper's, future)", "il-long+pe-t (paper's, before fine-tuning)"]
  - ["IL-Long + PE-T (paper's) 2+1 on the paper's label over on the clicks", 3v3, "il-long+pe-t (paper's, future)", "il-long+pe-t (paper's)"]
  - ["IL-Long + PE-T (paper's) 1+1 over IL-Long", 2v1, "il-long+pe-t (paper's)", il-long]
  - ["IL-Long + PE-T (paper's) 1+1 before fine-tuning over IL-Long", 2v1, "il-long+pe-t (paper's, before fine-tuning)", il-long]
  - ["IL-Long + PE-T (paper's) 1+1 on the paper's label over IL-Long", 2v1, "il-long+pe-t (paper's, future)", il-long]
  - ["IL-Long + PE-T (paper's) 1+1 after fine-tuning over before", 2v1, "il-long+pe-t (paper's)", "il-long+pe-t (paper's, before fine-tuning)"]
  - ["IL-Long + PE-T (paper's) 1+1 on the paper's label over before fine-tuning", 2v1, "il-long+pe-t (paper's, future)", "il-long+pe-t (paper's, before fine-tuning)"]
  - ["IL-Long + PE-T (paper's) 1+1 on the paper's label over on the clicks", 2v1, "il-long+pe-t (paper's, future)", "il-long+pe-t (paper's)"]
  - ["heuristic + PE-T (paper's) 1+1 after fine-tuning over before", 2v1, "heuristic+pe-t (paper's)", "heuristic+pe-t (paper's, before fine-tuning)"]
  - ["heuristic + PE-T (paper's) 1+1 on the paper's label over before fine-tuning", 2v1, "heuristic+pe-t (paper's, future)", "heuristic+pe-t (paper's, before fine-tuning)"]
  - ["heuristic + PE-T (paper's) 1+1 on the paper's label over on the clicks", 2v1, "heuristic+pe-t (paper's, future)", "heuristic+pe-t (paper's)"]
  - ["heuristic + PE-T (paper's) 1+1 after fine-tuning over before", 2v2, "heuristic+pe-t (paper's)", "heuristic+pe-t (paper's, before fine-tuning)"]
  - ["heuristic + PE-T (paper's) 1+1 on the paper's label over before fine-tuning", 2v2, "heuristic+pe-t (paper's, future)", "heuristic+pe-t (paper's, before fine-tuning)"]
  - ["heuristic + PE-T (paper's) 1+1 on the paper's label over on the clicks", 2v2, "heuristic+pe-t (paper's, future)", "heuristic+pe-t (paper's)"]
  - ["IL over the heuristic", 3v3, il, heuristic]
  - ["IL-Long over IL", 3v3, il-long, il]
  - ["IL-FT over IL", 3v3, il-ft, il]
  - ["IL-FT on the paper's label over IL", 3v3, "il-ft (future)", il]
  - ["IL-FT on the paper's label over IL-FT on the clicks", 3v3, "il-ft (future)", il-ft]
  - ["IL-Long over IL-FT on the paper's label", 3v3, il-long, "il-ft (future)"]
  - ["IL-Long-FT over IL-Long", 3v3, il-long-ft, il-long]
  - ["IL-Long-FT on the paper's label over IL-Long", 3v3, "il-long-ft (future)", il-long]
  - ["IL-Long-FT on the paper's label over IL-Long-FT on the clicks", 3v3, "il-long-ft (future)", il-long-ft]
  - ["PE-T (paper's) before fine-tuning over IL-Long", 3v3, "pe-t (paper's, before fine-tuning)", il-long]
  - ["PE-T (paper's) on the paper's label over IL-Long", 3v3, "pe-t (paper's, future)", il-long]
  - ["PE-T (paper's) on the paper's label over PE-T on the clicks", 3v3, "pe-t (paper's, future)", "pe-t (paper's)"]
  - ["PE-T (paper's) on the paper's label over before fine-tuning", 3v3, "pe-t (paper's, future)", "pe-t (paper's, before fine-tuning)"]
  - ["PE-T (paper's) on the clicks over before fine-tuning", 3v3, "pe-t (paper's)", "pe-t (paper's, before fine-tuning)"]
  - ["PE-N over IL-Long", 3v3, pe-n, il-long]
  - ["PE-H over IL-Long", 3v3, pe-h, il-long]
  - ["PE-T (paper's) over PE-N", 3v3, "pe-t (paper's)", pe-n]
  - ["PE-T (paper's) over PE-H", 3v3, "pe-t (paper's)", pe-h]
  - ["PE-N on the paper's label over IL-Long", 3v3, "pe-n (future)", il-long]
  - ["PE-N on the paper's label over PE-N on the clicks", 3v3, "pe-n (future)", pe-n]
  - ["PE-T (paper's) over PE-N, each on the paper's label", 3v3, "pe-t (paper's, future)", "pe-n (future)"]
  - ["PE-H on the paper's label over IL-Long", 3v3, "pe-h (future)", il-long]
  - ["PE-H on the paper's label over PE-H on the clicks", 3v3, "pe-h (future)", pe-h]
  - ["PE-T (paper's) over PE-H, each on the paper's label", 3v3, "pe-t (paper's, future)", "pe-h (future)"]
  - ["IL over the heuristic", 2v1, il, heuristic]
  - ["IL-Long over IL", 2v1, il-long, il]
  - ["IL-FT over IL", 2v1, il-ft, il]
  - ["IL-FT on the paper's label over IL", 2v1, "il-ft (future)", il]
  - ["IL-FT on the paper's label over IL-FT on the clicks", 2v1, "il-ft (future)", il-ft]
  - ["IL-Long over IL-FT on the paper's label", 2v1, il-long, "il-ft (future)"]
  - ["IL-Long-FT over IL-Long", 2v1, il-long-ft, il-long]
  - ["IL-Long-FT on the paper's label over IL-Long", 2v1, "il-long-ft (future)", il-long]
  - ["IL-Long-FT on the paper's label over IL-Long-FT on the clicks", 2v1, "il-long-ft (future)", il-long-ft]
  - ["PE-T (paper's) before fine-tuning over IL-Long", 2v1, "pe-t (paper's, before fine-tuning)", il-long]
  - ["PE-T (paper's) on the paper's label over IL-Long", 2v1, "pe-t (paper's, future)", il-long]
  - ["PE-T (paper's) on the paper's label over PE-T on the clicks", 2v1, "pe-t (paper's, future)", "pe-t (paper's)"]
  - ["PE-T (paper's) on the paper's label over before fine-tuning", 2v1, "pe-t (paper's, future)", "pe-t (paper's, before fine-tuning)"]
  - ["PE-T (paper's) on the clicks over before fine-tuning", 2v1, "pe-t (paper's)", "pe-t (paper's, before fine-tuning)"]
  - ["PE-N over IL-Long", 2v1, pe-n, il-long]
  - ["PE-H over IL-Long", 2v1, pe-h, il-long]
  - ["PE-T (paper's) over PE-N", 2v1, "pe-t (paper's)", pe-n]
  - ["PE-T (paper's) over PE-H", 2v1, "pe-t (paper's)", pe-h]
  - ["PE-N on the paper's label over IL-Long", 2v1, "pe-n (future)", il-long]
  - ["PE-N on the paper's label over PE-N on the clicks", 2v1, "pe-n (future)", pe-n]
  - ["PE-T (paper's) over PE-N, each on the paper's label", 2v1, "pe-t (paper's, future)", "pe-n (future)"]
  - ["PE-H on the paper's label over IL-Long", 2v1, "pe-h (future)", il-long]
  - ["PE-H on the paper's label over PE-H on the clicks", 2v1, "pe-h (future)", pe-h]
  - ["PE-T (paper's) over PE-H, each on the paper's label", 2v1, "pe-t (paper's, future)", "pe-h (future)"]
  - ["IL-Long + IL-Long-FT 2+1 over IL-Long", 3v3, "il-long+il-long-ft", il-long]
  - ["IL-Long + IL-Long-FT 1+2 over IL-Long", 3v3, "il-long+il-long-ft (1+2)", il-long]
  - ["IL-Long + IL-Long-FT 1+1 over IL-Long", 2v1, "il-long+il-long-ft", il-long]
  - ["IL-Long + PE-N 2+1 over IL-Long", 3v3, "il-long+pe-n", il-long]
  - ["IL-Long + PE-N 1+2 over IL-Long", 3v3, "il-long+pe-n (1+2)", il-long]
  - ["IL-Long + PE-N 1+1 over IL-Long", 2v1, "il-long+pe-n", il-long]
  - ["IL-Long + PE-H 2+1 over IL-Long", 3v3, "il-long+pe-h", il-long]
  - ["IL-Long + PE-H 1+2 over IL-Long", 3v3, "il-long+pe-h (1+2)", il-long]
  - ["IL-Long + PE-H 1+1 over IL-Long", 2v1, "il-long+pe-h", il-long]
  - ["IL-Long + IL-Long-FT 2+1, IL-Long-FT on the paper's label, over IL-Long", 3v3, "il-long+il-long-ft (future)", il-long]
  - ["IL-Long + IL-Long-FT 2+1, IL-Long-FT on the clicks over on the paper's label", 3v3, "il-long+il-long-ft", "il-long+il-long-ft (future)"]
  - ["IL-Long + PE-T (paper's) 2+1 over IL-Long + PE-N 2+1", 3v3, "il-long+pe-t (paper's)", "il-long+pe-n"]
  - ["IL-Long + PE-T (paper's) 2+1, PE-T on the paper's label over IL-Long + PE-N 2+1", 3v3, "il-long+pe-t (paper's, future)", "il-long+pe-n"]
  - ["IL-Long + PE-T (paper's) 1+1 over IL-Long + PE-N 1+1", 2v1, "il-long+pe-t (paper's)", "il-long+pe-n"]
  - ["IL-Long + PE-T (paper's) 1+1, PE-T on the paper's label over IL-Long + PE-N 1+1", 2v1, "il-long+pe-t (paper's, future)", "il-long+pe-n"]
  - ["IL-Long + PE-T (paper's) 2+1 over IL-Long + PE-H 2+1", 3v3, "il-long+pe-t (paper's)", "il-long+pe-h"]
  - ["IL-Long + PE-T (paper's) 2+1, PE-T on the paper's label over IL-Long + PE-H 2+1", 3v3, "il-long+pe-t (paper's, future)", "il-long+pe-h"]
  - ["IL-Long + PE-T (paper's) 1+1 over IL-Long + PE-H 1+1", 2v1, "il-long+pe-t (paper's)", "il-long+pe-h"]
  - ["IL-Long + PE-T (paper's) 1+1, PE-T on the paper's label over IL-Long + PE-H 1+1", 2v1, "il-long+pe-t (paper's, future)", "il-long+pe-h"]
  - ["IL-Long + PE-T (paper's) 2+1 over IL-Long + IL-Long-FT 2+1", 3v3, "il-long+pe-t (paper's)", "il-long+il-long-ft"]
  - ["IL-Long + PE-T (paper's) 2+1, PE-T on the paper's label over IL-Long + IL-Long-FT 2+1", 3v3, "il-long+pe-t (paper's, future)", "il-long+il-long-ft"]
  - ["IL-Long + PE-T (paper's) 1+1 over IL-Long + IL-Long-FT 1+1", 2v1, "il-long+pe-t (paper's)", "il-long+il-long-ft"]
  - ["IL-Long + PE-T (paper's) 1+1, PE-T on the paper's label over IL-Long + IL-Long-FT 1+1", 2v1, "il-long+pe-t (paper's, future)", "il-long+il-long-ft"]
  - ["PE-T own frame, share 0.1 over IL-Long", 3v3, "pe-t (own frame, share 0.1)", il-long]
  - ["PE-T own frame, share 0.1 over the paper's PE-T", 3v3, "pe-t (own frame, share 0.1)", "pe-t (paper's)"]
  - ["PE-T own frame, share 0.1 over before fine-tuning", 3v3, "pe-t (own frame, share 0.1)", "pe-t (own frame, before fine-tuning)"]
  - ["PE-T own frame before fine-tuning over IL-Long", 3v3, "pe-t (own frame, before fine-tuning)", il-long]
  - ["PE-T own frame, share 0.1 over IL-Long", 2v1, "pe-t (own frame, share 0.1)", il-long]
  - ["IL-Long + PE-T 2+1, own frame and share 0.1, over IL-Long", 3v3, "il-long+pe-t (own frame, share 0.1)", il-long]
  - ["IL-Long + PE-T 2+1, own frame and share 0.1, over the paper's PE-T 2+1", 3v3, "il-long+pe-t (own frame, share 0.1)", "il-long+pe-t (paper's)"]
  - ["PE-T own frame before fine-tuning over the paper's PE-T before", 3v3, "pe-t (own frame, before fine-tuning)", "pe-t (paper's, before fine-tuning)"]
  - ["PE-T own frame, share 0.1 over the paper's PE-T", 2v1, "pe-t (own frame, share 0.1)", "pe-t (paper's)"]
  - ["IL-Long + PE-T 1+1, own frame and share 0.1, over IL-Long", 2v1, "il-long+pe-t (own frame, share 0.1)", il-long]
  - ["IL-Long + PE-T 1+1, own frame and share 0.1, over the paper's PE-T 1+1", 2v1, "il-long+pe-t (own frame, share 0.1)", "il-long+pe-t (paper's)"]
  - ["PE-T own frame, 10 min over before fine-tuning", 3v3, "pe-t (own frame, 10 min)", "pe-t (own frame, before fine-tuning)"]
  - ["PE-T own frame, 20 min over before fine-tuning", 3v3, "pe-t (own frame, 20 min)", "pe-t (own frame, before fine-tuning)"]
  - ["IL-Long + PE-T 2+1 own frame, 10 min over before fine-tuning", 3v3, "il-long+pe-t (own frame, 10 min)", "il-long+pe-t (own frame, before fine-tuning)"]
  - ["IL-Long + PE-T 2+1 own frame, 20 min over before fine-tuning", 3v3, "il-long+pe-t (own frame, 20 min)", "il-long+pe-t (own frame, before fine-tuning)"]
  - ["IL-Long + PE-T 2+1 own frame, 40 min over before fine-tuning", 3v3, "il-long+pe-t (own frame, share 0.1)", "il-long+pe-t (own frame, before fine-tuning)"]
  - ["heuristic + PE-T 1+1 own frame, 10 min over before fine-tuning", 2v1, "heuristic+pe-t (own frame, 10 min)", "heuristic+pe-t (own frame, before fine-tuning)"]
  - ["heuristic + PE-T 1+1 own frame, 20 min over before fine-tuning", 2v1, "heuristic+pe-t (own frame, 20 min)", "heuristic+pe-t (own frame, before fine-tuning)"]
  - ["heuristic + PE-T 1+1 own frame, 40 min over before fine-tuning", 2v1, "heuristic+pe-t (own frame, share 0.1)", "heuristic+pe-t (own frame, before fine-tuning)"]
  - ["heuristic + PE-T 1+1 own frame, 10 min over before fine-tuning", 2v2, "heuristic+pe-t (own frame, 10 min)", "heuristic+pe-t (own frame, before fine-tuning)"]
  - ["heuristic + PE-T 1+1 own frame, 20 min over before fine-tuning", 2v2, "heuristic+pe-t (own frame, 20 min)", "heuristic+pe-t (own frame, before fine-tuning)"]
  - ["heuristic + PE-T 1+1 own frame, 40 min over before fine-tuning", 2v2, "heuristic+pe-t (own frame, share 0.1)", "heuristic+pe-t (own frame, before fine-tuning)"]
