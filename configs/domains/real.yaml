# The paper's robot domain, simulated (environment.md "Real-world domain"; the seed's
# table "platforms"): DJI RoboMaster S1 robots in a 5 x 5 m arena under motion capture.
# Compose it with any command: hns collect --config configs/domains/real.yaml ...
#
# From the paper: the arena, the two obstacles (a cross and a rectangle), the 60 s
# limit, the wheel speeds (65 rpm seekers, 130 rpm hiders), the visual ranges (1.5 m
# and 1.25 m), the 0.4 m capture, 3-frame stacks and the direction action (15 steps
# ahead, followed 0.5 m). Everything else is scaled from the simulation or a stated
# assumption, marked below.
sim:
  arena:
    half_size: 2.5            # paper: 5 x 5 m
    wall_thickness: 0.05      # assumption: a thin board fence
  obstacles:
    layout: scatter           # paper: 2 obstacles, a cross and a rectangle, at random places
    scatter_kinds: "cross,wall"
    scatter_extent: 1.0       # assumption: centres in the middle 2 x 2 m, clear of the spawn ring
    scatter_separation: 1.4   # assumption: the two never touch (half bar lengths plus a robot)
    wall_length: 1.0          # assumption: the rectangle is 1.0 x 0.2 m
    wall_thickness: 0.2
    cross_bar_length: 0.8     # assumption: a cross of two 0.8 x 0.1 m bars
    cross_bar_thickness: 0.1
  spawn:                      # the simulation's ring scaled to the arena (x 0.1, clear of the walls)
    ring_inner: 1.6
    ring_outer: 2.2
    clear_half_size: 0.25
    min_separation: 1.0
  agents:
    # An S1's footprint is 0.32 x 0.24 m (DJI datasheet): the disc circumscribing it.
    radius: 0.2
    # Wheel speed x wheel circumference: the S1's mecanum wheels are 100 mm across
    # (radius 0.05 m), so 65 rpm = 2 pi 0.05 65 / 60 = 0.340 m/s and 130 rpm = 0.681 m/s.
    seeker_speed: 0.340
    hider_speed: 0.681
    # Mecanum wheels translate in any direction: no turning limit; the sluggishness
    # is the actuation lag below.
    seeker_turn_rate: 0
    hider_turn_rate: 0
    capture_distance: 0.4     # paper
  time:
    physics_hz: 50
    decision_every: 10        # 0.2 s decisions, as in the simulation
    episode_seconds: 60       # paper
  seeker:                     # lengths of the simulation's heuristic scaled x 0.1
    detect_half_size: 1.5     # paper: seeker visual range 1.5 m
    ray_range: 0.5
    ray_clearance: 0.05
    last_seen_arrive: 0.2
    wall_forget: 0.3
    explore_inset: 0.5
    explore_lookahead: 0.6
  hider:
    sense_radius: 1.25        # paper: hider visual range 1.25 m
    wall_sense: 0.4
    wall_margin: 0.25
    ray_range: 0.5
    ray_clearance: 0.05
  navigator:
    push_out: 0.15            # under the 0.5 m a direction is followed
    arrive: 0.1
    ray_range: 0.5
    ray_clearance: 0.05
  noise:
    # Motion capture, one frame per physics step (50 Hz); every controller reads it. Marker jitter of an optical system is sub-millimetre (OptiTrack
    # and Vicon quote 0.1-0.5 mm), but a robot's pose passes through a rigid-body fit
    # and 20-30 ms of latency at 0.34-0.68 m/s: assumption 1 cm and 1 degree.
    pose_position_std: 0.01
    pose_yaw_std: 1.0
    pose_dropout: 0.02        # assumption: markers occluded by robots or obstacles, 1 frame in 50 (50 Hz frames)
    # Actuation. Assumptions: wheel-speed control on a floor mat within 10%, a
    # heading error of 5 degrees per command, and a chassis reaching its commanded
    # velocity with a 0.3 s time constant.
    actuation_speed_std: 0.1
    actuation_heading_std: 5.0
    actuation_lag: 0.3
observation:
  size: 64                    # 0.08 m per pixel: a robot is a 5-pixel disc
  view_half: 1.45             # the simulation's 14.5 m x 0.1
  frames: 3                   # paper: 3 frames on the robots
  frame_spacing: 5
  hider_view_radius: 1.0
collect:
  settings: "2v1,2v2,3v2,3v3"  # paper: the four real-world settings
  episodes: 50                 # paper: 50 episodes per setting
guide:
  setting: "3v3"
  episodes: 20                 # paper: 20 guided episodes per setting
  intercept_lead: 0.8          # the scripted operator's lengths x 0.1
  handback_distance: 0.4
  engage_distance: 1.8
train:
  targets: direction           # paper: the unit direction to the position 15 steps ahead,
  horizon_long: 15             # followed 0.5 m along it
  direction_step: 0.5
  pad_sentinel: -2             # absent teammates' directions: outside the unit circle (masked)
eval:
  setting: "3v3"
  episodes: 20                 # paper: 20 trials per setting
