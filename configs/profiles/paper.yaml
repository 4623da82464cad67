# The paper's protocol, for a GPU: 156 x 156 maps, 800 episodes per setting,
# 150 epochs on a 20% subset, 50 epochs of fine-tuning, 3 seeds x 150 episodes.
observation:
  size: 156
  frames: 5
  frame_spacing: 5
collect:
  settings: all
  episodes: 800
guide:
  episodes: 10
  operator: scripted
train:
  epochs: 150
  finetune_epochs: 50
  batch: 128
  lr: 0.001
  subset: 0.2
  device: cuda
eval:
  seeds: 3
  episodes: 150
