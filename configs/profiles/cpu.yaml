# A scaled protocol for a 2-core CPU (what it scales down, and why, is in README):
# 48 x 48 maps (a pixel is 51/48 = 1.06 m; the paper 156 x 156), 40 episodes per setting, a 4% subset,
# 5 epochs (cosine schedule) on D_heuristic and 10 of fine-tuning, evaluation on
# 3 seeds x 50 episodes (2v1 and 3v3). Targets are offsets from the seeker's own
# position. Learned policies act in int8 (eval.precision: int8, beyond the paper; the
# encoders quantised when a policy loads, calibrated on its run's D_heuristic): `hns bench
# infer` 3.91x fp32's rate at 32 px, a 3v3 IL-Long row at 3 x 150 in 0.36 of fp32's time,
# and over three training seeds 41.7% fp32 against 39.9% int8 on the same 1,350 games
# (-1.9 +- 3.6, not resolved; docs/speed.md). Every study in results/cpu acted in fp32:
# eval.precision=fp32 replays them bit for bit. (bf16 is faster than fp32 only on a CPU
# with avx512_bf16, 23x slower where it is emulated.)
#
# Beyond the paper, chosen from the learning curve in README (plain imitation at
# this scale wins almost no game): random heading perturbations during collection,
# every state labelled with the heuristic team's rollout, and one round of dataset
# aggregation (an IL-Long trained on a 6% subset for 6 epochs drives 30 episodes per
# setting, the heuristic team's rollout labels every state it visits, every method
# trains on the union), and PE-T's own-target head trains the team encoder with it
# (head_encoders: trained; the paper freezes it, which won 0-5% at this scale).
# From the guidance analysis (results/cpu/guidance_analysis.md), guided steps learn the
# operator's click (human_target: waypoint; the paper: where the seeker went): PE-T after
# fine-tuning against before, +11.5 +- 4.8 points on 2v2 (heuristic + PE-T) and +17.7 +- 5.4
# on 3v3 (IL-Long + PE-T 2+1) over two training seeds, where the paper's label gave -11.8
# and -2.5. The study in results/cpu/table.md ran before it: train.human_target=future.
# Not taken, though it is the learning curve's best lever (results/cpu/scale.md): symmetry
# augmentation (train.augment=dihedral) lifts IL-Long alone by +9.9 +- 3.8 points on 3v3
# (evaluation seeds, three training seeds), but with it the guided 3v3 team (IL-Long + PE-T
# 2+1 after fine-tuning on the clicks) wins 10.7 +- 5.3 points less (two training seeds):
# studies of imitation alone should set it.
# The map size is the learning curve's main lever (results/cpu/scale.md): the same data drawn
# at 48 x 48 lifts 3v3 IL-Long by +21.7 +- 4.4 points over 32 x 32 on tuning seeds over three
# training seeds (every seed resolved), 64 x 64 by +33.8 +- 5.0 on two; 48 costs 2.1x the
# training time, 64 about 3x. 48 is the profile's: the whole study's training fits an
# afternoon and 64 was measured on two seeds only. The aggregation driver stays at 32 x 32
# (collect.driver_size: the curve's 48 and 64 points trained on those datasets, and it is
# the cheaper network to drive 300 games). Its run (results/cpu/seeds48.md, three training
# seeds, 3 x 150): 3v3 IL-Long 66.2%, IL-Long + PE-T 2+1 70.3%, 2v1 IL-Long 92.8%; PE-T 47.1%,
# below IL-Long on every seed: the clicks' fine-tuning (below) costs a team of PE-T 25.9 +- 3.7
# points of 3v3 against the same PE-T before it (three seeds, 3 x 150 on evaluation seeds, so
# not a reason to tune), the paper's label 5.8 +- 3.6; before it PE-T plays level with IL-Long
# (-1.9 +- 3.7). On tuning seeds (the same draws, 2 x 150) the paper's label is the better one for a
# team of PE-T (+16.2 +- 4.5 over the clicks), no matter for one PE-T beside two IL-Long (+0.4 +- 4.5),
# and the worse one for one PE-T beside the heuristic (-3.9 +- 3.7 on 2v2, -3.3 +- 2.1 on 2v1): the clicks stay, chosen
# for the guided team; train.human_target=future gives the paper's PE-T alone. The studies in
# results/cpu before it ran at 32: --config configs/profiles/cpu-32px.yaml after this file
# replays them.
# D_human comes from the planner operator (the expert stand-in for the paper's skilled
# person), 30 episodes per setting, of which fine-tuning takes whole episodes up to the
# paper's 40 minutes of guidance (its sessions end sooner than a heuristic team's games).
# The amount stays the paper's: at 32 x 32 (results/cpu/guidance_curve.md, three training
# seeds) 10 minutes rose on every seed (3v3 +10.9 +- 3.7, 2v2 +9.9 +- 3.3) and 40 on two of
# three, neither better than the other; at 48 x 48 (results/cpu/seeds48.md) no amount from
# 10 to 160 minutes moves play by a claim (80 minutes +4.0 +- 4.3 on 2v2 and +4.9 +- 6.1 on
# 3v3 over three seeds, 10 minutes -4.7 +- 6.1 on 3v3), so none is better by the rule;
# train.guidance_minutes=10 runs the shorter one.
# Training stays in fp32: train.precision=auto (bf16 here, 1.6x an epoch) plays level for IL-Long
# but PE-T leans worse (-6.9 +- 4.4 over three seeds, signs disagree; results/cpu/precision.md).
# Arena, agents, timing, network, optimiser and fine-tuning's schedule are the paper's.
observation:
  size: 48
collect:
  settings: all
  episodes: 40
  perturb_prob: 0.05
  perturb_steps: 5
  label: rollout
  aggregate_rounds: 1
  aggregate_episodes: 30
  driver_subset: 0.06
  driver_epochs: 6
  driver_size: 32
guide:
  episodes: 30
  operator: planner
train:
  epochs: 5
  finetune_epochs: 10
  batch: 128
  subset: 0.04
  lr_schedule: cosine
  bn_recalibrate: 20
  head_encoders: trained
  guidance_minutes: 40
  targets: relative
  human_target: waypoint
  device: cpu
eval:
  seeds: 3
  episodes: 50
  precision: int8
