# Issue 54's PE-T levers: every lever a fine-tuning (or team-stage) option on bf16 runs, 3v3 on the
# tuning seeds (500-501, 2 x 150 per training seed), paired against the profile's fine-tuning and
# against PE-T before it; the share 0.1 lever and IL-Long once more on the evaluation seeds. One
# 2-core AMD EPYC with avx512_bf16 (the builds per row: results/pe-t-levers/README.md). The guided
# datasets of the hg, hgr and teamview runs are `hns guide` recordings (their commands in the README).
title: PE-T levers on tuning seeds (issue 54), bf16 runs, AVX-512 machine
profile: [configs/profiles/cpu.yaml, configs/profiles/cpu-paper-pe-t.yaml]  # the paper's PE-T
# Built with work/bin/hns-s9 (not in a fresh clone; `scripts/study --hns BINARY` runs another): 8411547: methods: blocks (the profile list); training as 70e67ea's (train.finetune_team)
data:
  heuristic: work/cpu/d_heuristic.h5,work/cpu/d_aggregate_1.h5
  human: work/cpu/d_human_*.h5
  make: bash scripts/pipeline cpu work/cpu
runs_dir: work/cpu/runs
train_seeds: [42, 43, 44]
runs:
  il-long-bf16: {method: il-long, human: false, set: [train.precision=bf16]}
  pe-t-bf16: {method: pe-t, set: [train.precision=bf16]}
  pe-t-bf16-share02: {method: pe-t, from: [pe-t-bf16], set: [train.precision=bf16, train.human_share=0.2]}
  pe-t-bf16-share01: {method: pe-t, from: [pe-t-bf16], set: [train.precision=bf16, train.human_share=0.1]}
  pe-t-bf16-share0: {method: pe-t, from: [pe-t-bf16], set: [train.precision=bf16, train.human_share=0]}
  pe-t-bf16-future: {method: pe-t, from: [pe-t-bf16], set: [train.precision=bf16, train.human_target=future]}
  pe-t-bf16-hg: {method: pe-t, from: [pe-t-bf16], human: "work/cpu/hg/d_human_pet{at}_*.h5", set: [train.precision=bf16]}
  pe-t-bf16-hg-share01: {method: pe-t, from: [pe-t-bf16], human: "work/cpu/hg/d_human_pet{at}_*.h5",
                         set: [train.precision=bf16, train.human_share=0.1]}
  pe-t-bf16-hgr1: {method: pe-t, from: [pe-t-bf16], human: "work/cpu/hgr/d_human_r1{at}_*.h5",
                   set: [train.precision=bf16, train.human_share=0.1]}
  pe-t-bf16-hgr2: {method: pe-t, from: [pe-t-bf16], human: "work/cpu/hgr/d_human_r1{at}_*.h5,work/cpu/hgr/d_human_r2{at}_*.h5",
                   set: [train.precision=bf16, train.human_share=0.1]}
  pe-t-bf16-teamview: {method: pe-t, from: [pe-t-bf16], human: "work/cpu/teamview/d_human_*.h5", set: [train.precision=bf16]}
  pe-t-bf16-teamview-share01: {method: pe-t, from: [pe-t-bf16], human: "work/cpu/teamview/d_human_*.h5",
                               set: [train.precision=bf16, train.human_share=0.1]}
  pe-t-bf16-teamhead: {method: pe-t, from: [pe-t-bf16], set: [train.precision=bf16, train.pet_head=team]}
  pe-t-bf16-teamhead-share01: {method: pe-t, from: [pe-t-bf16-teamhead],
                               set: [train.precision=bf16, train.pet_head=team, train.human_share=0.1]}
  pe-t-bf16-teamhead-ftteam: {method: pe-t, from: [pe-t-bf16-teamhead],
                              set: [train.precision=bf16, train.pet_head=team, train.finetune_team=true]}
  pe-t-bf16-teamhead-ftteam-share01: {method: pe-t, from: [pe-t-bf16-teamhead],
                                      set: [train.precision=bf16, train.pet_head=team, train.finetune_team=true,
                                            train.human_share=0.1]}
  pe-t-bf16-ownframe: {method: pe-t, set: [train.precision=bf16, train.team_frame=own]}
  pe-t-bf16-ownframe-share01: {method: pe-t, from: [pe-t-bf16-ownframe],
                               set: [train.precision=bf16, train.team_frame=own, train.human_share=0.1]}
  pe-t-bf16-ownframe-frozen: {method: pe-t, from: [pe-t-bf16-ownframe],
                              set: [train.precision=bf16, train.team_frame=own, train.head_encoders=frozen]}
  pe-t-bf16-ownframe-teamhead: {method: pe-t, from: [pe-t-bf16-ownframe],
                                set: [train.precision=bf16, train.team_frame=own, train.pet_head=team]}
  pe-t-bf16-ownframe-teamhead-share01: {method: pe-t, from: [pe-t-bf16-ownframe-teamhead],
                                        set: [train.precision=bf16, train.team_frame=own, train.pet_head=team, train.human_share=0.1]}
rows:
  - {setting: 3v3, label: il-long, play: il-long-bf16}
  - {setting: 3v3, label: pe-t (profile), play: pe-t-bf16}
  - {setting: 3v3, label: pe-t before fine-tuning, play: "pe-t-bf16:pe-t-head"}
  - {setting: 3v3, label: human_share 0.2, play: pe-t-bf16-share02}
  - {setting: 3v3, label: human_share 0.1, play: pe-t-bf16-share01}
  - {setting: 3v3, label: human_share 0, play: pe-t-bf16-share0}
  - {setting: 3v3, label: paper's label (future), play: pe-t-bf16-future}
  - {setting: 3v3, label: guided among PE-T, play: pe-t-bf16-hg}
  - {setting: 3v3, label: guided among PE-T share 0.1, play: pe-t-bf16-hg-share01}
  - {setting: 3v3, label: HG-DAgger round 1 share 0.1, play: pe-t-bf16-hgr1}
  - {setting: 3v3, label: HG-DAgger round 2 share 0.1, play: pe-t-bf16-hgr2}
  - {setting: 3v3, label: team-view clicks, play: pe-t-bf16-teamview}
  - {setting: 3v3, label: team-view clicks share 0.1, play: pe-t-bf16-teamview-share01}
  - {setting: 3v3, label: pet_head team, play: pe-t-bf16-teamhead}
  - {setting: 3v3, label: pet_head team before fine-tuning, play: "pe-t-bf16-teamhead:pe-t-head"}
  - {setting: 3v3, label: pet_head team share 0.1, play: pe-t-bf16-teamhead-share01}
  - {setting: 3v3, label: team head fine-tuned too, play: pe-t-bf16-teamhead-ftteam}
  - {setting: 3v3, label: team head fine-tuned too share 0.1, play: pe-t-bf16-teamhead-ftteam-share01}
  - {setting: 3v3, label: team_frame own, play: pe-t-bf16-ownframe}
  - {setting: 3v3, label: team_frame own before fine-tuning, play: "pe-t-bf16-ownframe:pe-t-head"}
  - {setting: 3v3, label: team_frame own share 0.1, play: pe-t-bf16-ownframe-share01}
  - {setting: 3v3, label: team_frame own frozen encoder before fine-tuning, play: "pe-t-bf16-ownframe-frozen:pe-t-head"}
  - {setting: 3v3, label: team_frame own pet_head team before fine-tuning, play: "pe-t-bf16-ownframe-teamhead:pe-t-head"}
  - {setting: 3v3, label: team_frame own pet_head team share 0.1, play: pe-t-bf16-ownframe-teamhead-share01}
  - {setting: 3v3, label: IL-Long + PE-T (profile), play: "il-long-bf16,pe-t-bf16", team: 2+1}
  - {setting: 3v3, label: IL-Long + PE-T before fine-tuning, play: "il-long-bf16,pe-t-bf16:pe-t-head", team: 2+1}
  - {setting: 3v3, label: IL-Long + PE-T share 0.2, play: "il-long-bf16,pe-t-bf16-share02", team: 2+1}
  - {setting: 3v3, label: IL-Long + PE-T share 0.1, play: "il-long-bf16,pe-t-bf16-share01", team: 2+1}
  - {setting: 3v3, label: IL-Long + PE-T team-view clicks, play: "il-long-bf16,pe-t-bf16-teamview", team: 2+1}
  - {setting: 3v3, label: heuristic + planner (full view), play: heuristic, operator: planner, set: [guide.planner_view=full]}
  - {setting: 3v3, label: heuristic + planner (team view), play: heuristic, operator: planner, set: [guide.planner_view=team]}
tables:
  ownframe_teamhead:  # the two team levers together (the own frame and pet_head team), tuning seeds
    first_seed: 500
    seeds: 2
    episodes: 150
    rows: ["3v3 il-long", "3v3 team_frame own before fine-tuning", "3v3 team_frame own share 0.1",
           "3v3 team_frame own pet_head team before fine-tuning", "3v3 team_frame own pet_head team share 0.1"]
  table:  # the tuning seeds: where a lever is chosen
    first_seed: 500
    seeds: 2
    episodes: 150
    rows: ["3v3 il-long", "3v3 pe-t (profile)", "3v3 pe-t before fine-tuning", "3v3 human_share 0.2",
           "3v3 human_share 0.1", "3v3 human_share 0", "3v3 paper's label (future)", "3v3 guided among PE-T",
           "3v3 guided among PE-T share 0.1", "3v3 HG-DAgger round 1 share 0.1", "3v3 HG-DAgger round 2 share 0.1",
           "3v3 team-view clicks", "3v3 team-view clicks share 0.1", "3v3 pet_head team", "3v3 pet_head team before fine-tuning",
           "3v3 pet_head team share 0.1", "3v3 team head fine-tuned too", "3v3 team head fine-tuned too share 0.1",
           "3v3 team_frame own",
           "3v3 team_frame own before fine-tuning", "3v3 team_frame own share 0.1", "3v3 team_frame own frozen encoder before fine-tuning",
           "3v3 IL-Long + PE-T (profile)", "3v3 IL-Long + PE-T before fine-tuning", "3v3 IL-Long + PE-T share 0.2",
           "3v3 IL-Long + PE-T share 0.1", "3v3 IL-Long + PE-T team-view clicks"]
  evaluation:  # the evaluation seeds: the chosen lever against IL-Long, results only
    first_seed: 1000
    seeds: 3
    episodes: 150
    rows: ["3v3 il-long", "3v3 human_share 0.1", "3v3 team_frame own before fine-tuning", "3v3 team_frame own share 0.1"]
  planner:  # the team-view operator beside the heuristic team
    first_seed: 1000
    seeds: 3
    episodes: 50
    rows: ["3v3 heuristic + planner (full view)", "3v3 heuristic + planner (team view)"]
comparisons:  # [name, setting, row A, row B]: A over B, paired on the same games
  - [before fine-tuning over the profile's fine-tuning, 3v3, pe-t before fine-tuning, pe-t (profile)]
  - [IL-Long over PE-T before fine-tuning, 3v3, il-long, pe-t before fine-tuning]
  - [human_share 0.2 over the profile, 3v3, human_share 0.2, pe-t (profile)]
  - [human_share 0.2 over before, 3v3, human_share 0.2, pe-t before fine-tuning]
  - [human_share 0.1 over the profile, 3v3, human_share 0.1, pe-t (profile)]
  - [human_share 0.1 over before, 3v3, human_share 0.1, pe-t before fine-tuning]
  - [human_share 0.1 over IL-Long, 3v3, human_share 0.1, il-long]
  - [human_share 0.1 over 0, 3v3, human_share 0.1, human_share 0]
  - [human_share 0.1 over 0.2, 3v3, human_share 0.1, human_share 0.2]
  - [human_share 0 over the profile, 3v3, human_share 0, pe-t (profile)]
  - [human_share 0 over before, 3v3, human_share 0, pe-t before fine-tuning]
  - [the paper's label over the profile, 3v3, paper's label (future), pe-t (profile)]
  - [the paper's label over before, 3v3, paper's label (future), pe-t before fine-tuning]
  - [guided among PE-T over the profile, 3v3, guided among PE-T, pe-t (profile)]
  - [guided among PE-T over before, 3v3, guided among PE-T, pe-t before fine-tuning]
  - [guided among PE-T share 0.1 over share 0.1, 3v3, guided among PE-T share 0.1, human_share 0.1]
  - [guided among PE-T share 0.1 over before, 3v3, guided among PE-T share 0.1, pe-t before fine-tuning]
  - [HG-DAgger round 1 over the profile, 3v3, HG-DAgger round 1 share 0.1, pe-t (profile)]
  - [HG-DAgger round 1 over share 0.1, 3v3, HG-DAgger round 1 share 0.1, human_share 0.1]
  - [HG-DAgger round 1 over before, 3v3, HG-DAgger round 1 share 0.1, pe-t before fine-tuning]
  - [HG-DAgger round 2 over the profile, 3v3, HG-DAgger round 2 share 0.1, pe-t (profile)]
  - [HG-DAgger round 2 over round 1, 3v3, HG-DAgger round 2 share 0.1, HG-DAgger round 1 share 0.1]
  - [HG-DAgger round 2 over one round of 30 episodes, 3v3, HG-DAgger round 2 share 0.1, guided among PE-T share 0.1]
  - [HG-DAgger round 2 over share 0.1, 3v3, HG-DAgger round 2 share 0.1, human_share 0.1]
  - [HG-DAgger round 2 over before, 3v3, HG-DAgger round 2 share 0.1, pe-t before fine-tuning]
  - [team-view clicks over the profile, 3v3, team-view clicks, pe-t (profile)]
  - [team-view clicks over before, 3v3, team-view clicks, pe-t before fine-tuning]
  - [team-view clicks share 0.1 over share 0.1, 3v3, team-view clicks share 0.1, human_share 0.1]
  - [pet_head team over the profile, 3v3, pet_head team, pe-t (profile)]
  - [pet_head team over before, 3v3, pet_head team, pe-t before fine-tuning]
  - [team head fine-tuned too over pet_head team, 3v3, team head fine-tuned too, pet_head team]
  - [team head fine-tuned too over before, 3v3, team head fine-tuned too, pet_head team before fine-tuning]
  - [team head fine-tuned too share 0.1 over pet_head team share 0.1, 3v3, team head fine-tuned too share 0.1, pet_head team share 0.1]
  - [team head fine-tuned too share 0.1 over before, 3v3, team head fine-tuned too share 0.1, pet_head team before fine-tuning]
  - [pet_head team before over the profile's before, 3v3, pet_head team before fine-tuning, pe-t before fine-tuning]
  - [team_frame own before over the profile's before, 3v3, team_frame own before fine-tuning, pe-t before fine-tuning]
  - [team_frame own over the profile, 3v3, team_frame own, pe-t (profile)]
  - [team_frame own before over IL-Long, 3v3, team_frame own before fine-tuning, il-long]
  - [team_frame own share 0.1 over IL-Long, 3v3, team_frame own share 0.1, il-long]
  - [team_frame own share 0.1 over before, 3v3, team_frame own share 0.1, team_frame own before fine-tuning]
  - [team_frame own share 0.1 over share 0.1, 3v3, team_frame own share 0.1, human_share 0.1]
  - [team_frame own share 0.1 over the profile, 3v3, team_frame own share 0.1, pe-t (profile)]
  - [own frame pet_head team over own frame (before fine-tuning), 3v3, team_frame own pet_head team before fine-tuning, team_frame own before fine-tuning]
  - [own frame pet_head team before over IL-Long, 3v3, team_frame own pet_head team before fine-tuning, il-long]
  - [own frame pet_head team share 0.1 over own frame share 0.1, 3v3, team_frame own pet_head team share 0.1, team_frame own share 0.1]
  - [own frame pet_head team share 0.1 over IL-Long, 3v3, team_frame own pet_head team share 0.1, il-long]
  - [own frame pet_head team share 0.1 over before, 3v3, team_frame own pet_head team share 0.1, team_frame own pet_head team before fine-tuning]
  - ["frozen encoder over trained (team_frame own, before)", 3v3, team_frame own frozen encoder before fine-tuning, team_frame own before fine-tuning]
  - [2+1 profile over before, 3v3, IL-Long + PE-T (profile), IL-Long + PE-T before fine-tuning]
  - [2+1 profile over IL-Long, 3v3, IL-Long + PE-T (profile), il-long]
  - [2+1 share 0.2 over the profile's 2+1, 3v3, IL-Long + PE-T share 0.2, IL-Long + PE-T (profile)]
  - [2+1 share 0.1 over the profile's 2+1, 3v3, IL-Long + PE-T share 0.1, IL-Long + PE-T (profile)]
  - [2+1 team-view over the profile's 2+1, 3v3, IL-Long + PE-T team-view clicks, IL-Long + PE-T (profile)]
