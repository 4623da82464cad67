# domain: configs/domains/real.yaml
# The robot domain's study (scripts/study run studies/real.yaml) in about an hour on a
# 2-core CPU, on top of configs/domains/real.yaml (which scripts/pipeline composes
# first, from the line above; the study lists both). The paper's data amounts: 50 heuristic episodes and
# 20 guided episodes (scripted operator) per setting of 2v1, 2v2, 3v2, 3v3.
#
# Scaled for the CPU as the cpu profile is: 32 x 32 maps (0.16 m per pixel, a robot
# is a 2.5-pixel disc), 8 epochs (cosine schedule) on D_heuristic on a 20% subset,
# 10 epochs of fine-tuning, bf16 acting; and, as the cpu profile found plain
# imitation wins almost nothing at this scale, random heading perturbations during
# collection with every state labelled by the heuristic team's rollout, and PE-T's
# head trained with its encoders. No dataset aggregation (it would not fit the hour).
observation:
  size: 32
collect:
  settings: "2v1,2v2,3v2,3v3"
  episodes: 50
  perturb_prob: 0.05
  perturb_steps: 5
  label: rollout
guide:
  episodes: 20
  operator: scripted
train:
  epochs: 8
  finetune_epochs: 10
  batch: 128
  subset: 0.2
  lr_schedule: cosine
  bn_recalibrate: 20
  head_encoders: trained
  device: cpu
eval:
  seeds: 1
  episodes: 20
  precision: bf16
