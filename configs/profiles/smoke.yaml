# The CI smoke test of the whole path (studies/smoke.yaml: collect, guide, train every method,
# evaluate each and a mixed team) in a few minutes: tiny maps, 20 s episodes, 1 epoch,
# perturbed and rollout-labelled collection and one round of aggregation.
sim:
  time:
    episode_seconds: 20
observation:
  size: 32
collect:
  settings: 2v1,3v3
  episodes: 3
  perturb_prob: 0.05
  label: rollout
  aggregate_rounds: 1
  aggregate_episodes: 2
  driver_size: 40  # the driver on other maps than the methods (the cpu profile: 32 under 48)
guide:
  setting: 3v3
  episodes: 2
  operator: scripted
train:
  epochs: 1
  finetune_epochs: 1
  batch: 32
  subset: 0.3
eval:
  setting: 3v3
  seeds: 1
  episodes: 2
