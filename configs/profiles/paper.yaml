# The paper's protocol, for a GPU. Every default is already the paper's (156 x 156 maps, 800
# episodes per setting, 150 epochs on a 20% subset, 50 of fine-tuning, 3 seeds x 150 episodes:
# `hns config` prints them); this profile adds only what a headless GPU run needs.
guide:
  operator: scripted  # no person at a window: the scripted operator records D_human
train:
  device: cuda
