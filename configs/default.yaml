sim:  # simulation domain (environment.md)
  arena:  # arena square and boundary walls
    half_size: 25  # m, half-width of the usable square
    wall_thickness: 0.5  # m, boundary wall thickness
  obstacles:  # random obstacles (the simulation: five, one per quadrant and one near the centre)
    layout: quadrants  # quadrants: 4 quadrant obstacles + a centre one (simulation); scatter: the scatter_kinds anywhere (real arena)
    scatter_kinds: "cross,wall"  # scatter: comma list of obstacle kinds, each placed once (wall, cylinder, l, cross)
    scatter_extent: 1.2  # m, scatter: centres in [-e, e] in x and y
    scatter_separation: 1.4  # m, scatter: least distance between centres
    placement: grid  # grid: cell centres 8.5..11.5 (public code); uniform: any value in the range
    quadrant_min: 8.5  # m, min |x|,|y| of a quadrant obstacle centre
    quadrant_max: 11.5  # m, max |x|,|y| of a quadrant obstacle centre
    centre_extent: 1.5  # m, centre obstacle coordinates in [-e, e]
    centre_obstacle: true  # place a fifth obstacle near the centre
    wall_length: 8  # m, straight wall length
    wall_thickness: 0.3  # m, straight wall thickness
    cylinder_diameter: 6  # m
    l_bar_length: 6  # m, each bar of the L
    l_bar_thickness: 0.6  # m
    cross_bar_length: 6  # m, each bar of the +
    cross_bar_thickness: 0.26  # m
  spawn:  # spawn ring rules
    ring_inner: 14.5  # m, inner edge of the square spawn ring
    ring_outer: 18.5  # m, outer edge of the square spawn ring
    clear_half_size: 0.5  # m, half-size of the obstacle-free box
    min_separation: 10  # m, distance to every placed agent
    max_tries: 1000  # tries per agent before taking the last one
  agents:  # disc agents
    radius: 0.75  # m, disc radius of every agent
    seeker_speed: 5  # m/s, constant
    hider_speed: 8  # m/s, constant
    seeker_turn_rate: 720  # deg/s, 0 = instant
    hider_turn_rate: 0  # deg/s, 0 = instant
    capture_distance: 1.5  # m, centre distance of a capture
  time:  # physics and decision rates
    physics_hz: 50  # Hz, physics and heuristic rate
    decision_every: 10  # physics steps per decision step
    episode_seconds: 120  # s, time limit
  seeker:  # heuristic seeker
    detect_half_size: 16  # m, half-size of the detection box
    occlusion: false  # obstacles hide hiders from seekers (paper: false)
    fan_half_angle: 60  # deg, obstacle ray fan half-angle
    fan_step: 10  # deg, angle between fan rays
    ray_range: 5  # m, obstacle ray range
    ray_clearance: 0.3  # m, obstacles are grown by this for rays
    avoid_max: 50  # deg, largest heading offset tried
    avoid_step: 10  # deg, offset step
    side_ray: 10  # deg, rays either side of a tried heading
    blocked_turn: 60  # deg, turn when no heading is clear
    last_seen_arrive: 1  # m, forget last-seen within this
    wall_forget: 1.5  # m, forget a last-seen this close to a wall
    explore_inset: 4  # m, wall-following loop inset
    explore_lookahead: 5  # m, lookahead along the loop
  hider:  # heuristic hider
    sense_radius: 10  # m, seekers sensed within this radius
    occlusion: false  # obstacles hide seekers from hiders (paper: false)
    wall_sense: 3.25  # m, walls within this are gap-search blockers
    wall_margin: 1.5  # m, slide along walls closer than this
    gap_hold: 0.6  # s, hold a run-through-the-gap choice
    avoid_step: 10  # deg, obstacle avoidance rotation step
    side_ray: 10  # deg, rays either side of the heading
    ray_range: 5  # m, obstacle ray range
    ray_clearance: 0.3  # m, obstacles are grown by this for rays
  navigator:  # waypoint navigator (policies and the human)
    push_out: 1.5  # m, minimum target distance
    arrive: 0.76  # m, arrival radius
    ray_step: 9  # deg, candidate heading step over 360
    ray_range: 5  # m, obstacle ray range
    ray_clearance: 0.3  # m, obstacles are grown by this for rays
  noise:  # pose and actuation noise of the robot domain (off: the simulation)
    pose_position_std: 0  # m, motion-capture position jitter (Gaussian std)
    pose_yaw_std: 0  # deg, motion-capture yaw jitter (Gaussian std)
    pose_dropout: 0  # chance per agent and motion-capture frame (physics step) that the last pose is held
    pose_agents: all  # whose poses the motion capture measures (the others are read true): all, seekers or hiders
    actuation_speed_std: 0  # speed error per decision step, fraction (Gaussian std)
    actuation_heading_std: 0  # deg, heading error per decision step (Gaussian std)
    actuation_lag: 0  # s, first-order lag of the velocity on its command (0: none)
observation:  # seeker maps and policy input (learning.md)
  size: 156  # pixels, width = height of a seeker's map
  view_half: 14.5  # m, half-size of the refreshed square
  reveal: square  # square: all of the square (paper); line_of_sight: only what obstacles do not hide
  teammates: true  # draw the other seekers on each map (false: teammate ablation)
  frames: 5  # frames stacked into the policy input
  frame_spacing: 5  # decision steps between stacked frames
  hider_view_size: 64  # pixels, the hider's circular view
  hider_view_radius: 10  # m, radius of the hider's view
collect:  # hns collect
  settings: "all"  # 'all' (the 10 settings) or a comma list such as 2v1,3v3
  episodes: 800  # episodes per setting
  seed: 0  # run seed; episode seeds derive from it
  perturb_prob: 0  # chance per seeker and decision step of a random heading (0: off)
  perturb_steps: 5  # decision steps a perturbation lasts
  perturb_angle_min: 45  # deg, smallest heading offset of a perturbation
  perturb_angle_max: 180  # deg, largest heading offset of a perturbation
  label: none  # none: recorded poses are the labels; rollout: also the heuristic team's rollout from every state
  policy: "heuristic"  # who drives the seekers: heuristic, a run folder, or name=run,... (as eval.policy)
  team: ""  # k+m split of a mixed team of learned policies, empty for one policy
  aggregate_rounds: 0  # scripts/pipeline: rounds of dataset aggregation with IL-Long's policy (0: the paper's plain imitation)
  aggregate_episodes: 60  # scripts/pipeline: episodes per setting per round
  driver_subset: 0  # scripts/pipeline: train.subset of the IL-Long that drives aggregation round 1 (0: train.subset)
  driver_epochs: 0  # scripts/pipeline: train.epochs of the IL-Long that drives aggregation round 1 (0: train.epochs)
  driver_size: 0  # scripts/pipeline: observation.size of the IL-Long that drives each aggregation round (0: observation.size)
eval:  # hns eval
  setting: "3v3"  # NvM: N seekers against M hiders
  seeds: 3  # number of evaluation seeds
  first_seed: 1000  # first evaluation seed
  episodes: 150  # episodes per seed
  policy: "heuristic"  # heuristic, a run folder, or name=path,... for a mixed team
  team: ""  # k+m split of a mixed team, empty for a single policy
  precision: fp32  # learned policies' arithmetic when they act (bf16, int8: cpu only)
  calibration: ""  # int8: the dataset its activation ranges are measured on (empty: the run's first D_heuristic)
  calibration_samples: 1024  # int8: samples of the calibration dataset
  small_convs: dense  # learned policies' convolutions on inputs of 2 x 2 pixels or less: dense (matrix products, faster) or kernels (oneDNN's, as builds before the option)
train:  # hns train (learning.md)
  method: pe-t  # the method
  epochs: 150  # epochs of each stage on D_heuristic
  finetune_epochs: 50  # epochs of fine-tuning on D_human
  batch: 128  # batch size (fine-tuning: per half)
  lr: 0.001  # Adam learning rate
  finetune_lr: 0  # Adam learning rate of fine-tuning on D_human (0: train.lr)
  seed: 42  # training seed (init, subset, split, shuffling)
  subset: 0.2  # random fraction of all samples kept
  val_fraction: 0.1  # validation share of the kept samples
  horizon_il: 1  # decision steps ahead for IL
  horizon_long: 5  # decision steps ahead for IL-Long and team targets
  pad_sentinel: -30  # m, padding of absent seekers in team targets
  max_seekers: 4  # team targets padded to this many seekers
  targets: world  # world positions (paper's simulation), offsets from the seeker's position, or the unit direction to the position (paper's robots; acted on as a waypoint direction_step along it)
  direction_step: 0.5  # m, targets=direction: how far along the direction the waypoint is
  mask_padding: true  # leave absent seekers' padded pairs out of the team losses
  team_own_weight: 1  # weight of the seeker's own pair in PE-T's team loss (1: the paper's plain MSE)
  team_frame: reference  # targets=relative: the teammates' team targets (PE-T's team stage, PE-N's and PE-H's teammate network) as offsets from the seeker's position now (reference, the paper's) or each teammate's move from its own position now (own: every entry on one scale)
  pet_head: features  # PE-T's acting head reads the encoder's features (features, the paper's) or those and the team head's predictions of the teammates' moves from the team stage's frozen network (team, as PE-N's head reads its network A)
  head_encoders: frozen  # PE-T/PE-H head stage: encoders frozen (paper) or trained with the new head from their pretrained weights
  bn_recalibrate: 50  # training batches over which BatchNorm statistics are re-estimated after each epoch (0: off)
  lr_schedule: constant  # learning rate over a stage: constant (paper) or cosine to 0
  augment: none  # full-network stages on D_heuristic: none (paper) or dihedral (each sample of a batch rotated or reflected by one of the square arena's 8 symmetries, its targets alike)
  guidance_fraction: 1  # share of D_human episodes for fine-tuning
  guidance_minutes: 0  # min of guidance for fine-tuning: whole D_human episodes, in turn from each dataset, up to this session length in all (0: guidance_fraction)
  device: cpu  # torch device
  threads: 0  # intra-op threads, 0 = all cores
  small_convs: dense  # training's convolutions on inputs of 2 x 2 pixels or less, on the CPU: dense (matrix products, faster; the same sums in another order) or kernels (oneDNN's, as builds before the option trained)
  precision: fp32  # training's arithmetic: fp32, bf16 (mixed precision on the CPU: convolutions and matrix products in bfloat16, weights, optimiser state, BatchNorm statistics and the loss in fp32) or auto (bf16 where the CPU has avx512_bf16 or AMX, fp32 elsewhere)
  samples: auto  # D_heuristic's frame stacks: memory (rendered once and held; fastest where they fit), stream (rendered each epoch by worker threads into a shuffle buffer; memory set by buffer_samples), auto (memory when the estimate fits in 60% of the available memory)
  buffer_samples: 4096  # samples=stream: shuffle buffer size in samples (its memory: this x the stack's bytes)
  stream_workers: 1  # samples=stream: threads that read and render episodes
  human_target: future  # own targets of human-controlled steps: where the seeker went (future, the paper's) or the waypoint the operator clicked (waypoint)
  finetune_encoder: none  # what fine-tuning on D_human trains besides the head: none (the paper's), the encoder's top block (layer4) or the whole encoder (all); BatchNorm statistics are kept as trained
  human_share: 0.5  # weight of the human-controlled half of each fine-tuning batch in its loss, the heuristic-controlled half the rest (0.5: the paper's balanced batches)
  finetune_team: false  # pet_head=team: fine-tuning on D_human also trains the team head's teammate rows on the teammates' moves at the same instant (beside the acting head on the own target; beyond the paper)
  keep_epochs: false  # keep every epoch's checkpoint as stages/NAME/epoch_N.pt (hns analyze guidance --course reads them)
guide:  # hns guide and its headless operators
  operator: human  # who guides: a person in the window, the scripted play, or the planner (the expert stand-in)
  setting: "3v3"  # NvM
  episodes: 10  # episodes to record
  seed: 0  # run seed (human-guidance seed stream)
  time_scale: 1  # window speed, 1 = real time
  view_scale: 4  # window pixels per map pixel
  reaction_delay: 0.4  # s, headless operators' reaction delay (the view they act on is this old)
  min_click_interval: 1  # s, headless operators' minimum time between clicks
  intercept_lead: 8  # m, scripted: cut-off point ahead of a fleeing hider
  handback_distance: 4  # m, scripted: hand back this close to the hider
  engage_distance: 18  # m, scripted: act on hiders this close to a chaser
  planner_horizon: 5  # s, planner: simulated future of each candidate click
  planner_intercepts: 4  # planner: intercept candidates along each hider's predicted escape
  planner_flank: 6  # m, planner: candidates beside a hider's escape line (0: none)
  planner_margin: 0.05  # planner: score gain a click must bring over doing nothing
  planner_distance_weight: 0.5  # planner: score cost of a free hider's distance to its nearest seeker (per 20 m)
  planner_view: full  # planner: plans on the world as it is (full, the paper's operator sees the whole arena) or as the seekers have seen it (team: a hider in a seeker's view square now is where it is, else where last seen, unseen ones unknown; beyond the paper)
run:  # execution
  jobs: 0  # worker threads, 0 = all cores
