# learning.md "Training" (the public code's values): the defaults of `hns train`.
observation:
  size: 156
  frames: 5
  frame_spacing: 5
train:
  epochs: 150
  finetune_epochs: 50
  batch: 128
  lr: 0.001
  seed: 42
  subset: 0.2
  val_fraction: 0.1
  horizon_il: 1
  horizon_long: 5
