# The paper's protocol scaled down for a 2-core CPU (training fp32, acting int8).
# What it scales down and why, with the measured figures: results/cpu/profile.md
observation:
  size: 48  # the learning curve's main lever: 3v3 IL-Long +21.7 points over 32 x 32
collect:
  settings: all
  episodes: 40  # with subset and epochs below: the paper's 800 / 20% / 150 do not fit 2 cores
  perturb_prob: 0.05  # perturbations and rollout labels: plain imitation won almost no game
  perturb_steps: 5
  label: rollout
  aggregate_rounds: 1  # one round of dataset aggregation: 3v3 IL-Long 2% -> 53% at 32 x 32
  aggregate_episodes: 30
  driver_subset: 0.06
  driver_epochs: 6
  driver_size: 32  # the cheaper driver of 300 games; the curve's 48 and 64 points used its data
guide:
  episodes: 30
  operator: planner  # the headless expert stand-in for the paper's skilled person
train:
  epochs: 5
  finetune_epochs: 10
  batch: 128
  subset: 0.04
  lr_schedule: cosine
  bn_recalibrate: 20
  head_encoders: trained  # on the paper's frozen encoder PE-T won 0-5% of 2v1 here
  guidance_minutes: 40  # the paper's amount: no other from 10 to 160 minutes plays better here
  targets: relative  # offsets from the seeker, which a pooled CNN learns far more easily
  human_target: waypoint  # the operator's click: the paper's label lost guided play at 32 x 32
  device: cpu
eval:
  seeds: 3
  episodes: 50  # 3 x 50 for time; the reported rows ran again at the paper's 3 x 150
  precision: int8  # a 3v3 row in 0.36 of fp32's time, success not resolved apart
methods:  # PE-T's own keys: the best of issue 54's levers on tuning seeds (results/pe-t-levers)
  pe-t:
    train:
      team_frame: own
      human_share: 0.1
