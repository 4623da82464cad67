# A scaled protocol for a 2-core CPU (what it scales down, and why, is in README):
# 32 x 32 maps (ResNet-18 runs ~1.8x faster than at 40 x 40, whose odd feature-map
# sizes waste work, and ~20x faster than at 156 x 156), 40 episodes per setting, a
# 3% subset, 4 epochs on D_heuristic and 10 of fine-tuning, evaluation on 3 seeds x
# 50 episodes (2v1 and 3v3). Targets are offsets from the seeker's own position and
# padded team pairs are left out of the loss (both options; the paper profile keeps
# world positions). Learned policies act in bf16 (oneDNN on AMX: ~1.4x faster
# evaluation; targets 4-8 cm from fp32's on average, at most 0.5 m, a map pixel
# being 0.91 m: hns bench infer). Arena, agents, timing and network are the paper's.
observation:
  size: 32
collect:
  settings: all
  episodes: 40
guide:
  episodes: 10
  operator: scripted
train:
  epochs: 4
  finetune_epochs: 10
  batch: 128
  subset: 0.03
  guidance_fraction: 1.0
  targets: relative
  mask_padding: true
  device: cpu
eval:
  seeds: 3
  episodes: 50
  precision: bf16
