# A scaled protocol for a 2-core CPU (what it scales down, and why, is in README):
# 40 x 40 maps (ResNet-18 trains about 10x faster than at 156 x 156), 40 episodes
# per setting, a 3% subset, 5 epochs on D_heuristic and 10 of fine-tuning,
# fine-tuning on 30% of D_human, evaluation on 3 seeds x 10 episodes (2v1 and 3v3). Arena, agents, timing and network are the paper's.
observation:
  size: 40
collect:
  settings: all
  episodes: 40
guide:
  episodes: 10
  operator: scripted
train:
  epochs: 5
  finetune_epochs: 10
  batch: 128
  subset: 0.03
  guidance_fraction: 0.3  # fine-tune on 3 of the 10 guided episodes per setting
  device: cpu
eval:
  seeds: 3
  episodes: 10
