#pragma once
// Every tunable number of hns, with its unit, its default (the reference spec,
// docs/spec/environment.md) and its allowed range, in one place.
//
// Works with: yaml_io.hpp (reading/writing through visit()), load_config() below.
#include <optional>
#include <string>
#include <vector>

#include "hns/config/choices.hpp"
#include "hns/config/fields.hpp"

namespace hns {

struct ArenaConfig {
  double half_size = 25.0;      // usable area is [-half_size, half_size]^2
  double wall_thickness = 0.5;  // boundary walls centred at +-(half_size + thickness/2)
  template <class V>
  void visit(V& v) {
    v.number("half_size", half_size, 1.0, 500.0, "m, half-width of the usable square");
    v.number("wall_thickness", wall_thickness, 0.01, 10.0, "m, boundary wall thickness");
  }
};

struct ObstacleConfig {
  // quadrants: one random obstacle per quadrant plus one near the centre (simulation);
  // scatter: exactly the obstacles of scatter_kinds, anywhere in the scatter square
  // (the paper's real arena: a cross and a rectangle).
  ObstacleLayout layout = ObstacleLayout::Quadrants;
  std::string scatter_kinds = "cross,wall";
  double scatter_extent = 1.2;      // centres in [-extent, extent]^2
  double scatter_separation = 1.4;  // between obstacle centres
  ObstaclePlacement placement = ObstaclePlacement::Grid;  // grid: 1 m cell centres (public code); uniform: continuous
  double quadrant_min = 8.5;       // each coordinate of a quadrant obstacle, from the origin
  double quadrant_max = 11.5;
  double centre_extent = 1.5;  // centre obstacle coordinates in [-extent, extent]
  bool centre_obstacle = true;
  double wall_length = 8.0;
  double wall_thickness = 0.3;
  double cylinder_diameter = 6.0;
  double l_bar_length = 6.0;
  double l_bar_thickness = 0.6;
  double cross_bar_length = 6.0;
  double cross_bar_thickness = 0.26;
  template <class V>
  void visit(V& v) {
    v.choice("layout", layout,
             "quadrants: 4 quadrant obstacles + a centre one (simulation); scatter: the scatter_kinds anywhere (real arena)");
    v.text("scatter_kinds", scatter_kinds, "scatter: comma list of obstacle kinds, each placed once (wall, cylinder, l, cross)");
    v.number("scatter_extent", scatter_extent, 0.0, 500.0, "m, scatter: centres in [-e, e] in x and y");
    v.number("scatter_separation", scatter_separation, 0.0, 500.0, "m, scatter: least distance between centres");
    v.choice("placement", placement, "grid: cell centres 8.5..11.5 (public code); uniform: any value in the range");
    v.number("quadrant_min", quadrant_min, 0.0, 100.0, "m, min |x|,|y| of a quadrant obstacle centre");
    v.number("quadrant_max", quadrant_max, 0.0, 100.0, "m, max |x|,|y| of a quadrant obstacle centre");
    v.number("centre_extent", centre_extent, 0.0, 100.0, "m, centre obstacle coordinates in [-e, e]");
    v.flag("centre_obstacle", centre_obstacle, "place a fifth obstacle near the centre");
    v.number("wall_length", wall_length, 0.1, 100.0, "m, straight wall length");
    v.number("wall_thickness", wall_thickness, 0.01, 10.0, "m, straight wall thickness");
    v.number("cylinder_diameter", cylinder_diameter, 0.1, 100.0, "m");
    v.number("l_bar_length", l_bar_length, 0.1, 100.0, "m, each bar of the L");
    v.number("l_bar_thickness", l_bar_thickness, 0.01, 10.0, "m");
    v.number("cross_bar_length", cross_bar_length, 0.1, 100.0, "m, each bar of the +");
    v.number("cross_bar_thickness", cross_bar_thickness, 0.01, 10.0, "m");
  }
};

struct SpawnConfig {
  double ring_inner = 14.5;  // spawn where ring_inner <= max(|x|,|y|) <= ring_outer
  double ring_outer = 18.5;
  double clear_half_size = 0.5;  // the box around a spawn point must be free of obstacles
  double min_separation = 10.0;  // from every agent already placed
  int max_tries = 1000;
  template <class V>
  void visit(V& v) {
    v.number("ring_inner", ring_inner, 0.0, 500.0, "m, inner edge of the square spawn ring");
    v.number("ring_outer", ring_outer, 0.0, 500.0, "m, outer edge of the square spawn ring");
    v.number("clear_half_size", clear_half_size, 0.0, 10.0, "m, half-size of the obstacle-free box");
    v.number("min_separation", min_separation, 0.0, 100.0, "m, distance to every placed agent");
    v.number("max_tries", max_tries, 1, 1000000, "tries per agent before taking the last one");
  }
};

struct AgentConfig {
  double radius = 0.75;
  double seeker_speed = 5.0;
  double hider_speed = 8.0;
  double seeker_turn_rate = 720.0;  // deg/s
  double hider_turn_rate = 0.0;     // deg/s, 0 = turns at once
  double capture_distance = 1.5;    // centre distance that counts as touch
  template <class V>
  void visit(V& v) {
    v.number("radius", radius, 0.05, 10.0, "m, disc radius of every agent");
    v.number("seeker_speed", seeker_speed, 0.0, 100.0, "m/s, constant");
    v.number("hider_speed", hider_speed, 0.0, 100.0, "m/s, constant");
    v.number("seeker_turn_rate", seeker_turn_rate, 0.0, 100000.0, "deg/s, 0 = instant");
    v.number("hider_turn_rate", hider_turn_rate, 0.0, 100000.0, "deg/s, 0 = instant");
    v.number("capture_distance", capture_distance, 0.0, 100.0, "m, centre distance of a capture");
  }
};

// What makes the robot domain noisy (environment.md "Real-world domain"), all off by
// default. Each has its own seeded stream per episode, so turning one on changes
// nothing else's draws.
struct NoiseConfig {
  // Motion capture: every physics step (a 50 Hz frame) each agent's pose is
  // measured with Gaussian position and yaw jitter, or the frame is dropped and the
  // last measurement held. Everything but the physics reads the measured poses
  // (heuristics, navigator, operator, maps, datasets), as on the paper's robots.
  double pose_position_std = 0.0;  // m
  double pose_yaw_std = 0.0;       // deg
  double pose_dropout = 0.0;       // chance per agent and frame
  PoseAgents pose_agents = PoseAgents::All;  // whose poses are measured: all, seekers or hiders (the others: true)
  // Actuation: each decision step every agent's speed is scaled by 1 + N(0, speed_std)
  // and its heading offset by N(0, heading_std); the velocity follows the command
  // through a first-order lag of time constant `lag`.
  double actuation_speed_std = 0.0;    // fraction of the speed
  double actuation_heading_std = 0.0;  // deg
  double actuation_lag = 0.0;          // s, 0: the velocity is the command at once
  bool any_pose() const { return pose_position_std > 0 || pose_yaw_std > 0 || pose_dropout > 0; }
  bool any_actuation() const { return actuation_speed_std > 0 || actuation_heading_std > 0 || actuation_lag > 0; }
  template <class V>
  void visit(V& v) {
    v.number("pose_position_std", pose_position_std, 0.0, 10.0, "m, motion-capture position jitter (Gaussian std)");
    v.number("pose_yaw_std", pose_yaw_std, 0.0, 180.0, "deg, motion-capture yaw jitter (Gaussian std)");
    v.number("pose_dropout", pose_dropout, 0.0, 1.0, "chance per agent and motion-capture frame (physics step) that the last pose is held");
    v.choice("pose_agents", pose_agents,
             "whose poses the motion capture measures (the others are read true): all, seekers or hiders");
    v.number("actuation_speed_std", actuation_speed_std, 0.0, 1.0, "speed error per decision step, fraction (Gaussian std)");
    v.number("actuation_heading_std", actuation_heading_std, 0.0, 180.0, "deg, heading error per decision step (Gaussian std)");
    v.number("actuation_lag", actuation_lag, 0.0, 10.0, "s, first-order lag of the velocity on its command (0: none)");
  }
};

struct TimeConfig {
  int physics_hz = 50;
  int decision_every = 10;  // physics steps per decision step (0.2 s)
  double episode_seconds = 120.0;
  template <class V>
  void visit(V& v) {
    v.number("physics_hz", physics_hz, 1, 10000, "Hz, physics and heuristic rate");
    v.number("decision_every", decision_every, 1, 10000, "physics steps per decision step");
    v.number("episode_seconds", episode_seconds, 0.1, 100000.0, "s, time limit");
  }
};

struct SeekerConfig {
  double detect_half_size = 16.0;  // axis-aligned detection box
  bool occlusion = false;          // obstacles hide hiders (off in the paper)
  double fan_half_angle = 60.0;    // deg
  double fan_step = 10.0;          // deg between fan rays
  double ray_range = 5.0;
  double ray_clearance = 0.3;  // rays test the obstacles grown by this margin
  double avoid_max = 50.0;     // deg, largest heading offset tried
  double avoid_step = 10.0;
  double side_ray = 10.0;       // deg, the extra rays either side of a tried heading
  double blocked_turn = 60.0;   // deg, turn when nothing is clear
  double last_seen_arrive = 1.0;  // forget the last-seen position within this distance
  double wall_forget = 1.5;       // ... or when it lies this close to a boundary wall
  double explore_inset = 4.0;     // m from the boundary, the loop followed when exploring
  double explore_lookahead = 5.0;
  template <class V>
  void visit(V& v) {
    v.number("detect_half_size", detect_half_size, 0.0, 500.0, "m, half-size of the detection box");
    v.flag("occlusion", occlusion, "obstacles hide hiders from seekers (paper: false)");
    v.number("fan_half_angle", fan_half_angle, 0.0, 180.0, "deg, obstacle ray fan half-angle");
    v.number("fan_step", fan_step, 0.5, 90.0, "deg, angle between fan rays");
    v.number("ray_range", ray_range, 0.1, 100.0, "m, obstacle ray range");
    v.number("ray_clearance", ray_clearance, 0.0, 5.0, "m, obstacles are grown by this for rays");
    v.number("avoid_max", avoid_max, 0.0, 180.0, "deg, largest heading offset tried");
    v.number("avoid_step", avoid_step, 0.5, 90.0, "deg, offset step");
    v.number("side_ray", side_ray, 0.0, 90.0, "deg, rays either side of a tried heading");
    v.number("blocked_turn", blocked_turn, 0.0, 180.0, "deg, turn when no heading is clear");
    v.number("last_seen_arrive", last_seen_arrive, 0.0, 100.0, "m, forget last-seen within this");
    v.number("wall_forget", wall_forget, 0.0, 100.0, "m, forget a last-seen this close to a wall");
    v.number("explore_inset", explore_inset, 0.0, 100.0, "m, wall-following loop inset");
    v.number("explore_lookahead", explore_lookahead, 0.1, 100.0, "m, lookahead along the loop");
  }
};

struct HiderConfig {
  double sense_radius = 10.0;
  bool occlusion = false;
  double wall_sense = 3.25;  // walls closer than this block escape arcs (calibrated: see README)
  double wall_margin = 1.5;  // turn away from / slide along walls closer than this
  double gap_hold = 0.6;     // s, keep a run-through-the-gap choice
  double avoid_step = 10.0;
  double side_ray = 10.0;
  double ray_range = 5.0;
  double ray_clearance = 0.3;
  template <class V>
  void visit(V& v) {
    v.number("sense_radius", sense_radius, 0.0, 500.0, "m, seekers sensed within this radius");
    v.flag("occlusion", occlusion, "obstacles hide seekers from hiders (paper: false)");
    v.number("wall_sense", wall_sense, 0.0, 100.0, "m, walls within this are gap-search blockers");
    v.number("wall_margin", wall_margin, 0.0, 100.0, "m, slide along walls closer than this");
    v.number("gap_hold", gap_hold, 0.0, 100.0, "s, hold a run-through-the-gap choice");
    v.number("avoid_step", avoid_step, 0.5, 90.0, "deg, obstacle avoidance rotation step");
    v.number("side_ray", side_ray, 0.0, 90.0, "deg, rays either side of the heading");
    v.number("ray_range", ray_range, 0.1, 100.0, "m, obstacle ray range");
    v.number("ray_clearance", ray_clearance, 0.0, 5.0, "m, obstacles are grown by this for rays");
  }
};

struct NavigatorConfig {
  double push_out = 1.5;  // targets closer than this are pushed out to it
  double arrive = 0.76;
  double ray_step = 9.0;  // deg, over 360
  double ray_range = 5.0;
  double ray_clearance = 0.3;
  template <class V>
  void visit(V& v) {
    v.number("push_out", push_out, 0.0, 100.0, "m, minimum target distance");
    v.number("arrive", arrive, 0.0, 100.0, "m, arrival radius");
    v.number("ray_step", ray_step, 0.5, 90.0, "deg, candidate heading step over 360");
    v.number("ray_range", ray_range, 0.1, 100.0, "m, obstacle ray range");
    v.number("ray_clearance", ray_clearance, 0.0, 5.0, "m, obstacles are grown by this for rays");
  }
};

// The simulation domain: every number of environment.md.
struct SimConfig {
  ArenaConfig arena;
  ObstacleConfig obstacles;
  SpawnConfig spawn;
  AgentConfig agents;
  TimeConfig time;
  SeekerConfig seeker;
  HiderConfig hider;
  NavigatorConfig navigator;
  NoiseConfig noise;
  template <class V>
  void visit(V& v) {
    v.section("arena", arena, "arena square and boundary walls");
    v.section("obstacles", obstacles, "random obstacles (the simulation: five, one per quadrant and one near the centre)");
    v.section("spawn", spawn, "spawn ring rules");
    v.section("agents", agents, "disc agents");
    v.section("time", time, "physics and decision rates");
    v.section("seeker", seeker, "heuristic seeker");
    v.section("hider", hider, "heuristic hider");
    v.section("navigator", navigator, "waypoint navigator (policies and the human)");
    v.section("noise", noise, "pose and actuation noise of the robot domain (off: the simulation)");
  }
};

// The seekers' SLAM-style maps and the policy input (environment.md "What each agent sees").
struct ObservationConfig {
  int size = 156;           // pixels, square image of the whole arena
  double view_half = 14.5;  // m, half-size of the square refreshed around a seeker
  Reveal reveal = Reveal::Square;
  bool teammates = true;    // draw the other seekers (off: the teammate ablation)
  int frames = 5;           // stacked frames
  int frame_spacing = 5;    // decision steps between stacked frames
  int hider_view_size = 64;
  double hider_view_radius = 10.0;
  template <class V>
  void visit(V& v) {
    v.number("size", size, 32, 2048, "pixels, width = height of a seeker's map");
    v.number("view_half", view_half, 0.5, 500.0, "m, half-size of the refreshed square");
    v.choice("reveal", reveal, "square: all of the square (paper); line_of_sight: only what obstacles do not hide");
    v.flag("teammates", teammates, "draw the other seekers on each map (false: teammate ablation)");
    v.number("frames", frames, 1, 32, "frames stacked into the policy input");
    v.number("frame_spacing", frame_spacing, 1, 100, "decision steps between stacked frames");
    v.number("hider_view_size", hider_view_size, 16, 2048, "pixels, the hider's circular view");
    v.number("hider_view_radius", hider_view_radius, 0.5, 500.0, "m, radius of the hider's view");
  }
};

struct CollectConfig {
  SettingList settings;  // "all" = the spec's 10 settings, or "2v1,3v3"
  int episodes = 800;            // per setting
  int seed = 0;
  // Beyond the paper (off by default): random heading perturbations, so that the
  // data shows recoveries from states the heuristic itself never reaches.
  double perturb_prob = 0.0;       // per seeker and decision step, chance to start one
  int perturb_steps = 5;           // decision steps a perturbation lasts
  double perturb_angle_min = 45.0; // deg, |offset| from the current heading
  double perturb_angle_max = 180.0;
  // none: the recorded poses are the labels (paper); rollout: every decision step
  // also stores where the heuristic team would put each seeker (dataset aggregation).
  CollectLabel label = CollectLabel::None;
  std::string policy = "heuristic";  // who drives the seekers: heuristic, or a run folder
  std::string team = "";             // k+m split when policy names several runs (as eval.team)
  // scripts/pipeline: rounds of dataset aggregation (0: plain imitation, the paper),
  // each collecting this many episodes per setting with the newest IL-Long policy.
  int aggregate_rounds = 0;
  int aggregate_episodes = 60;
  // The IL-Long that drives round 1 may be trained longer than the methods (0: train's).
  double driver_subset = 0.0;
  int driver_epochs = 0;
  // The aggregation drivers may see smaller maps than the methods (cheaper to train).
  int driver_size = 0;
  template <class V>
  void visit(V& v) {
    v.settings("settings", settings, "'all' (the 10 settings) or a comma list such as 2v1,3v3");
    v.number("episodes", episodes, 1, 100000000, "episodes per setting");
    v.number("seed", seed, 0, 2000000000, "run seed; episode seeds derive from it");
    v.number("perturb_prob", perturb_prob, 0.0, 1.0, "chance per seeker and decision step of a random heading (0: off)");
    v.number("perturb_steps", perturb_steps, 1, 1000, "decision steps a perturbation lasts");
    v.number("perturb_angle_min", perturb_angle_min, 0.0, 180.0, "deg, smallest heading offset of a perturbation");
    v.number("perturb_angle_max", perturb_angle_max, 0.0, 180.0, "deg, largest heading offset of a perturbation");
    v.choice("label", label,
             "none: recorded poses are the labels; rollout: also the heuristic team's rollout from every state");
    v.text("policy", policy, "who drives the seekers: heuristic, a run folder, or name=run,... (as eval.policy)");
    v.text("team", team, "k+m split of a mixed team of learned policies, empty for one policy");
    v.number("aggregate_rounds", aggregate_rounds, 0, 100,
             "scripts/pipeline: rounds of dataset aggregation with IL-Long's policy (0: the paper's plain imitation)");
    v.number("aggregate_episodes", aggregate_episodes, 1, 100000000, "scripts/pipeline: episodes per setting per round");
    v.number("driver_subset", driver_subset, 0.0, 1.0,
             "scripts/pipeline: train.subset of the IL-Long that drives aggregation round 1 (0: train.subset)");
    v.number("driver_epochs", driver_epochs, 0, 100000,
             "scripts/pipeline: train.epochs of the IL-Long that drives aggregation round 1 (0: train.epochs)");
    v.number("driver_size", driver_size, 0, 1024,
             "scripts/pipeline: observation.size of the IL-Long that drives each aggregation round (0: observation.size)");
  }
};

struct EvalConfig {
  Setting setting{3, 3};
  int seeds = 3;
  int first_seed = 1000;  // evaluation seeds 1000, 1001, ... in their own seed stream
  int episodes = 150;     // per seed
  std::string policy = "heuristic";
  std::string team = "";  // "2+1" for a mixed team; empty = single policy
  // Arithmetic of learned policies when they act (evaluation, guidance teammates):
  // fp32 (as trained), bf16 on the CPU (oneDNN; about 1.9x faster with AMX), or
  // int8 on the CPU (the encoders' convolutions quantised after training, calibrated
  // on D_heuristic samples; learn/int8.hpp).
  ActPrecision precision = ActPrecision::Fp32;
  // int8's calibration set: a dataset (empty: the first D_heuristic the policy's run
  // trained on, from its stages' inputs.txt) and how many of its samples.
  std::string calibration = "";
  int calibration_samples = 1024;
  // Their convolutions on inputs of at most 2 x 2 pixels (ResNet-18's last stages
  // at 32 x 32): dense matrix products (~1.45x faster inference here, the same sums
  // rounded in another order) or oneDNN's kernels (as every build before this
  // option acted: its results replay bit for bit). train.small_convs is training's.
  SmallConvs small_convs = SmallConvs::Dense;
  template <class V>
  void visit(V& v) {
    v.setting("setting", setting, "NvM: N seekers against M hiders");
    v.number("seeds", seeds, 1, 1000, "number of evaluation seeds");
    v.number("first_seed", first_seed, 0, 2000000000, "first evaluation seed");
    v.number("episodes", episodes, 1, 100000000, "episodes per seed");
    v.text("policy", policy, "heuristic, a run folder, or name=path,... for a mixed team");
    v.text("team", team, "k+m split of a mixed team, empty for a single policy");
    v.choice("precision", precision, "learned policies' arithmetic when they act (bf16, int8: cpu only)");
    v.text("calibration", calibration,
           "int8: the dataset its activation ranges are measured on (empty: the run's first D_heuristic)");
    v.number("calibration_samples", calibration_samples, 16, 1000000, "int8: samples of the calibration dataset");
    v.choice("small_convs", small_convs,
             "learned policies' convolutions on inputs of 2 x 2 pixels or less: dense (matrix products, faster) or kernels (oneDNN's, as builds before the option)");
  }
};

// Training (learning.md "Training", the public code's values) and the devices.
struct TrainConfig {
  Method method = Method::PeT;
  int epochs = 150;          // stages on D_heuristic
  int finetune_epochs = 50;  // stages on D_human
  int batch = 128;
  double lr = 1e-3;
  double finetune_lr = 0;  // fine-tuning's learning rate (0: train.lr, the paper's)
  int seed = 42;
  double subset = 0.2;         // random fraction of all samples kept
  double val_fraction = 0.1;   // of the kept samples
  int horizon_il = 1;          // decision steps ahead, IL
  int horizon_long = 5;        // IL-Long and the team targets
  double pad_sentinel = -30.0; // m, the (x, y) of missing seekers in team targets
  int max_seekers = 4;         // team targets are padded to this many seekers
  // world: targets are world positions (paper); relative: the same positions minus
  // the seeker's own position at t (world axes), added back when acting.
  Targets targets = Targets::World;
  double direction_step = 0.5;  // m, targets = direction: waypoint distance along it
  bool mask_padding = true;    // leave absent seekers' padded pairs out of the loss
  double team_own_weight = 1.0;  // weight of the seeker's own pair in the team loss (paper: 1)
  // Where the teammates' team targets are measured from (targets = relative): the
  // seeker's own position now (reference, the paper's shared frame: a teammate's
  // entry is tens of metres, the seeker's own a few), or each teammate's own
  // position now (own: every entry a seeker's move, on one scale).
  TeamFrame team_frame = TeamFrame::Reference;
  // What PE-T's acting head reads (beyond the paper): the encoder's features
  // (features, the paper's), or those and the team head's predictions of the
  // teammates' moves, as PE-N's head reads its network A's (team).
  PetHead pet_head = PetHead::Features;
  // PE-T's and PE-H's new head: on frozen encoders (paper) or training them too.
  HeadEncoders head_encoders = HeadEncoders::Frozen;
  int bn_recalibrate = 50;     // batches; after each epoch BatchNorm statistics are re-estimated (0: off)
  LrSchedule lr_schedule = LrSchedule::Constant;
  // Beyond the paper: each training batch of a full-network stage moved by one of the
  // arena's 8 symmetries per sample (none: the paper's samples as recorded).
  Augment augment = Augment::None;
  double guidance_fraction = 1.0;  // share of D_human episodes used for fine-tuning
  double guidance_minutes = 0.0;   // or: whole guided episodes up to this many minutes (0: use the fraction)
  DeviceKind device = DeviceKind::Cpu;
  int threads = 0;             // intra-op threads, 0 = all cores
  // The same for training on the CPU (gathered from the weights each step; ~1.3x
  // faster steps at 40 x 40, ~2x at 32 x 32 here) or oneDNN's kernels (builds
  // before the option). CUDA training always runs the kernels.
  SmallConvs small_convs = SmallConvs::Dense;
  // Training's arithmetic: fp32 (the paper's), bf16 mixed precision on the CPU
  // (convolutions and matrix products in bfloat16, weights, optimiser state,
  // BatchNorm statistics and the loss in fp32), or auto: bf16 where the CPU has
  // bf16 hardware (avx512_bf16 or AMX), fp32 elsewhere.
  TrainPrecision precision = TrainPrecision::Fp32;
  // D_heuristic's frame stacks held in memory, or streamed from the datasets through
  // a shuffle buffer (memory bounded by the buffer); auto: memory when it fits.
  SampleMode samples = SampleMode::Auto;
  int buffer_samples = 4096;
  int stream_workers = 1;
  bool keep_epochs = false;  // every epoch's checkpoint kept (stages/NAME/epoch_N.pt)
  // The own targets of human-controlled steps: where the seeker went (future, the
  // paper's) or the waypoint the operator clicked (waypoint, beyond the paper).
  HumanTarget human_target = HumanTarget::Future;
  // Fine-tuning trains the head only (none, the paper's), the encoder's top block
  // too (layer4) or the whole encoder (all); BatchNorm statistics stay as trained.
  FinetuneEncoder finetune_encoder = FinetuneEncoder::None;
  double human_share = 0.5;  // weight of the human-controlled half of a fine-tuning batch's loss
  // Beyond the paper, with pet_head = team: fine-tuning also trains the team head's
  // teammate rows (network A's head) on the teammates' moves at the same instant,
  // so what the acting head reads of its team is the guided team's future.
  bool finetune_team = false;
  template <class V>
  void visit(V& v) {
    v.choice("method", method, "the method");
    v.number("epochs", epochs, 1, 100000, "epochs of each stage on D_heuristic");
    v.number("finetune_epochs", finetune_epochs, 1, 100000, "epochs of fine-tuning on D_human");
    v.number("batch", batch, 1, 65536, "batch size (fine-tuning: per half)");
    v.number("lr", lr, 1e-8, 10.0, "Adam learning rate");
    v.number("finetune_lr", finetune_lr, 0.0, 10.0, "Adam learning rate of fine-tuning on D_human (0: train.lr)");
    v.number("seed", seed, 0, 2000000000, "training seed (init, subset, split, shuffling)");
    v.number("subset", subset, 1e-6, 1.0, "random fraction of all samples kept");
    v.number("val_fraction", val_fraction, 0.0, 0.9, "validation share of the kept samples");
    v.number("horizon_il", horizon_il, 1, 100, "decision steps ahead for IL");
    v.number("horizon_long", horizon_long, 1, 100, "decision steps ahead for IL-Long and team targets");
    v.number("pad_sentinel", pad_sentinel, -1000.0, 1000.0, "m, padding of absent seekers in team targets");
    v.number("max_seekers", max_seekers, 1, 8, "team targets padded to this many seekers");
    v.choice("targets", targets,
             "world positions (paper's simulation), offsets from the seeker's position, or the unit direction to the "
             "position (paper's robots; acted on as a waypoint direction_step along it)");
    v.number("direction_step", direction_step, 0.01, 100.0, "m, targets=direction: how far along the direction the waypoint is");
    v.flag("mask_padding", mask_padding, "leave absent seekers' padded pairs out of the team losses");
    v.number("team_own_weight", team_own_weight, 0.0, 1000.0,
             "weight of the seeker's own pair in PE-T's team loss (1: the paper's plain MSE)");
    v.choice("team_frame", team_frame,
             "targets=relative: the teammates' team targets (PE-T's team stage, PE-N's and PE-H's teammate network) "
             "as offsets from the seeker's position now (reference, the paper's) or each teammate's move from its own "
             "position now (own: every entry on one scale)");
    v.choice("pet_head", pet_head,
             "PE-T's acting head reads the encoder's features (features, the paper's) or those and the team head's "
             "predictions of the teammates' moves from the team stage's frozen network (team, as PE-N's head reads "
             "its network A)");
    v.choice("head_encoders", head_encoders,
             "PE-T/PE-H head stage: encoders frozen (paper) or trained with the new head from their pretrained weights");
    v.number("bn_recalibrate", bn_recalibrate, 0, 100000,
             "training batches over which BatchNorm statistics are re-estimated after each epoch (0: off)");
    v.choice("lr_schedule", lr_schedule, "learning rate over a stage: constant (paper) or cosine to 0");
    v.choice("augment", augment,
             "full-network stages on D_heuristic: none (paper) or dihedral (each sample of a batch rotated or "
             "reflected by one of the square arena's 8 symmetries, its targets alike)");
    v.number("guidance_fraction", guidance_fraction, 0.01, 1.0, "share of D_human episodes for fine-tuning");
    v.number("guidance_minutes", guidance_minutes, 0.0, 100000.0,
             "min of guidance for fine-tuning: whole D_human episodes, in turn from each dataset, up to this session "
             "length in all (0: guidance_fraction)");
    v.choice("device", device, "torch device");
    v.number("threads", threads, 0, 1024, "intra-op threads, 0 = all cores");
    v.choice("small_convs", small_convs,
             "training's convolutions on inputs of 2 x 2 pixels or less, on the CPU: dense (matrix products, faster; the "
             "same sums in another order) or kernels (oneDNN's, as builds before the option trained)");
    v.choice("precision", precision,
             "training's arithmetic: fp32, bf16 (mixed precision on the CPU: convolutions and matrix products in "
             "bfloat16, weights, optimiser state, BatchNorm statistics and the loss in fp32) or auto (bf16 where the "
             "CPU has avx512_bf16 or AMX, fp32 elsewhere)");
    v.choice("samples", samples,
             "D_heuristic's frame stacks: memory (rendered once and held; fastest where they fit), stream (rendered each "
             "epoch by worker threads into a shuffle buffer; memory set by buffer_samples), auto (memory when the "
             "estimate fits in 60% of the available memory)");
    v.number("buffer_samples", buffer_samples, 1, 100000000,
             "samples=stream: shuffle buffer size in samples (its memory: this x the stack's bytes)");
    v.number("stream_workers", stream_workers, 1, 256, "samples=stream: threads that read and render episodes");
    v.choice("human_target", human_target,
             "own targets of human-controlled steps: where the seeker went (future, the paper's) or the waypoint the "
             "operator clicked (waypoint)");
    v.choice("finetune_encoder", finetune_encoder,
             "what fine-tuning on D_human trains besides the head: none (the paper's), the encoder's top block "
             "(layer4) or the whole encoder (all); BatchNorm statistics are kept as trained");
    v.number("human_share", human_share, 0.0, 1.0,
             "weight of the human-controlled half of each fine-tuning batch in its loss, the heuristic-controlled "
             "half the rest (0.5: the paper's balanced batches)");
    v.flag("finetune_team", finetune_team,
           "pet_head=team: fine-tuning on D_human also trains the team head's teammate rows on the teammates' moves "
           "at the same instant (beside the acting head on the own target; beyond the paper)");
    v.flag("keep_epochs", keep_epochs,
           "keep every epoch's checkpoint as stages/NAME/epoch_N.pt (hns analyze guidance --course reads them)");
  }
};

// Single-human guidance (environment.md "Single-human guidance") and the headless operators.
struct GuideConfig {
  OperatorKind operator_kind = OperatorKind::Human;  // human (window), scripted or planner (headless)
  Setting setting{3, 3};
  int episodes = 10;
  int seed = 0;
  double time_scale = 1.0;
  int view_scale = 4;               // window pixels per map pixel
  double reaction_delay = 0.4;      // s, scripted: the state it acts on is this old
  double min_click_interval = 1.0;  // s, scripted: never two clicks closer in time
  double intercept_lead = 8.0;      // m, scripted: how far ahead of a fleeing hider to cut it off
  double handback_distance = 4.0;   // m, scripted: hand back when this close to its hider
  double engage_distance = 18.0;    // m, scripted: plays only for hiders this close to a chaser
  double planner_horizon = 5.0;     // s, planner: how far ahead each candidate click is simulated
  int planner_intercepts = 4;       // planner: intercept points along each hider's predicted escape
  double planner_flank = 6.0;       // m, planner: points beside a hider's escape line (0: none)
  double planner_margin = 0.05;     // planner: score gain a click must bring over doing nothing
  double planner_distance_weight = 0.5;  // planner: cost of a free hider's distance to the nearest seeker
  PlannerView planner_view = PlannerView::Full;  // planner: plans on the world (full) or on what the seekers saw (team)
  template <class V>
  void visit(V& v) {
    v.choice("operator", operator_kind,
             "who guides: a person in the window, the scripted play, or the planner (the expert stand-in)");
    v.setting("setting", setting, "NvM");
    v.number("episodes", episodes, 1, 100000, "episodes to record");
    v.number("seed", seed, 0, 2000000000, "run seed (human-guidance seed stream)");
    v.number("time_scale", time_scale, 0.05, 100.0, "window speed, 1 = real time");
    v.number("view_scale", view_scale, 1, 16, "window pixels per map pixel");
    v.number("reaction_delay", reaction_delay, 0.0, 10.0, "s, headless operators' reaction delay (the view they act on is this old)");
    v.number("min_click_interval", min_click_interval, 0.0, 60.0, "s, headless operators' minimum time between clicks");
    v.number("intercept_lead", intercept_lead, 0.0, 50.0, "m, scripted: cut-off point ahead of a fleeing hider");
    v.number("handback_distance", handback_distance, 0.0, 50.0, "m, scripted: hand back this close to the hider");
    v.number("engage_distance", engage_distance, 0.0, 100.0, "m, scripted: act on hiders this close to a chaser");
    v.number("planner_horizon", planner_horizon, 0.2, 60.0, "s, planner: simulated future of each candidate click");
    v.number("planner_intercepts", planner_intercepts, 0, 50, "planner: intercept candidates along each hider's predicted escape");
    v.number("planner_flank", planner_flank, 0.0, 50.0, "m, planner: candidates beside a hider's escape line (0: none)");
    v.number("planner_margin", planner_margin, 0.0, 100.0, "planner: score gain a click must bring over doing nothing");
    v.number("planner_distance_weight", planner_distance_weight, 0.0, 100.0,
             "planner: score cost of a free hider's distance to its nearest seeker (per 20 m)");
    v.choice("planner_view", planner_view,
             "planner: plans on the world as it is (full, the paper's operator sees the whole arena) or as the seekers "
             "have seen it (team: a hider in a seeker's view square now is where it is, else where last seen, unseen "
             "ones unknown; beyond the paper)");
  }
};

struct RunConfig {
  int jobs = 0;  // worker threads for episodes; 0 = all cores
  template <class V>
  void visit(V& v) { v.number("jobs", jobs, 0, 1024, "worker threads, 0 = all cores"); }
};

// The whole resolved configuration of a command.
struct Config {
  SimConfig sim;
  ObservationConfig observation;
  CollectConfig collect;
  EvalConfig eval;
  TrainConfig train;
  GuideConfig guide;
  RunConfig run;
  template <class V>
  void visit(V& v) {
    v.section("sim", sim, "simulation domain (environment.md)");
    v.section("observation", observation, "seeker maps and policy input (learning.md)");
    v.section("collect", collect, "hns collect");
    v.section("eval", eval, "hns eval");
    v.section("train", train, "hns train (learning.md)");
    v.section("guide", guide, "hns guide and its headless operators");
    v.section("run", run, "execution");
  }
};

// Defaults, then the YAML file (if any), then each "key.path=value" override.
// Throws ConfigError naming the file or override and the key.
Config load_config(const std::optional<std::string>& file, const std::vector<std::string>& overrides);
// The same on top of a given base config (e.g. the one stored in a dataset).
Config load_config(Config base, const std::optional<std::string>& file, const std::vector<std::string>& overrides);

// Whether the files' `methods:` blocks take effect (hns train, and hns config, which
// prints what a run gets) or are only checked (every other command: collecting or
// playing is not a run of a method, and its recorded config stays the files').
enum class MethodBlocks { Check, Apply };

// Several files in order (a later file's keys win, as Hydra composes), then the
// overrides; validated once, at the end.
Config load_configs(Config base, const std::vector<std::string>& files, const std::vector<std::string>& overrides,
                    MethodBlocks blocks = MethodBlocks::Check);

// Applies one YAML document (text) on top of cfg; `source` names it in errors.
void apply_yaml(Config& cfg, const std::string& yaml_text, const std::string& source);

// The resolved config as commented YAML; apply_yaml(Config{}, to_yaml(c)) == c.
std::string to_yaml(const Config& cfg);

// Every field's dotted path, kind and doc.
std::vector<FieldInfo> config_schema();

// sim.obstacles.scatter_kinds as obstacle type numbers (0 wall, 1 cylinder, 2 L,
// 3 cross, as ObstacleType), or none when an item is not one of them.
std::optional<std::vector<int>> obstacle_kinds(const std::string& list);

// Cross-field checks (ranges that depend on each other); throws ConfigError.
void validate(const Config& cfg, const std::string& source);

}  // namespace hns
