// The robot domain's noise (sim.noise) and arena (configs/domains/real.yaml): seeded,
// independent streams, the right statistics, and nothing drawn when off.
#include <gtest/gtest.h>

#include <cmath>

#include "hns/config/config.hpp"
#include "hns/policy/episode.hpp"
#include "hns/sim/noise.hpp"
#include "hns/sim/world.hpp"

namespace hns {
namespace {

Config real_domain() { return load_config(std::string(HNS_SOURCE_DIR) + "/configs/domains/real.yaml", {}); }

// Observed and true seeker poses over a heuristic episode's first `decisions` steps.
struct Trace {
  std::vector<Pose> observed, truth;
  uint64_t hash = 0;
};
Trace trace(const SimConfig& cfg, uint64_t seed, int decisions) {
  Episode episode(cfg, {2, 2}, seed);
  Trace t;
  for (int k = 0; k < decisions && !episode.done(); ++k) {
    for (int s = 0; s < 2; ++s) {
      t.observed.push_back(episode.world().seekers()[s].pose);
      t.truth.push_back(episode.world().true_seekers()[s].pose);
    }
    episode.step();
  }
  t.hash = episode.world().state_hash();
  return t;
}

TEST(Noise, OffMeansObservedIsTrueAndNothingChanges) {
  const Trace t = trace(SimConfig{}, 11, 50);
  for (size_t i = 0; i < t.truth.size(); ++i) {
    EXPECT_EQ(t.observed[i].position, t.truth[i].position);
    EXPECT_EQ(t.observed[i].yaw, t.truth[i].yaw);
  }
}

TEST(Noise, SameSeedSameNoiseOtherSeedOtherNoise) {
  const SimConfig cfg = real_domain().sim;
  const Trace a = trace(cfg, 5, 60), b = trace(cfg, 5, 60), c = trace(cfg, 6, 60);
  EXPECT_EQ(a.hash, b.hash);
  ASSERT_EQ(a.observed.size(), b.observed.size());
  for (size_t i = 0; i < a.observed.size(); ++i) EXPECT_EQ(a.observed[i].position, b.observed[i].position);
  EXPECT_NE(a.hash, c.hash);
}

TEST(Noise, MotionCaptureJitterHasItsStdAndDroppedFramesHold) {
  NoiseConfig cfg;
  cfg.pose_position_std = 0.01;
  cfg.pose_yaw_std = 2.0;
  PoseSensor sensor(cfg, 3);
  const Pose truth{Vec2(1.0, -1.0), 0.5};
  double sum = 0, sum2 = 0, yaw2 = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const Pose seen = sensor.measure(0, truth);
    const double dx = seen.position.x() - 1.0;
    sum += dx, sum2 += dx * dx;
    yaw2 += std::pow(seen.yaw - 0.5, 2);
  }
  EXPECT_NEAR(sum / n, 0.0, 0.0005);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.01, 0.0005);
  EXPECT_NEAR(std::sqrt(yaw2 / n), deg2rad(2.0), deg2rad(0.1));
  // Every frame after the first dropped: the first measurement is held.
  cfg.pose_dropout = 1.0;
  PoseSensor dropping(cfg, 3);
  const Pose first = dropping.measure(0, truth);
  Pose last = first;
  for (int k = 0; k < 10; ++k) last = dropping.measure(0, {Vec2(2.0, 2.0), 1.0});
  EXPECT_EQ(last.position, first.position);
  // About the configured share of frames is dropped.
  cfg.pose_dropout = 0.2;
  PoseSensor some(cfg, 4);
  Vec2 before = some.measure(0, truth).position;
  int held = 0;
  for (int k = 0; k < n; ++k) {
    const Vec2 now = some.measure(0, {Vec2(5.0 + k, 0.0), 0.0}).position;
    held += now == before ? 1 : 0;
    before = now;
  }
  EXPECT_NEAR(double(held) / n, 0.2, 0.01);
}

TEST(Noise, ActuationLagSpeedAndHeadingErrors) {
  NoiseConfig cfg;
  cfg.actuation_lag = 0.3;
  Actuation lagging(cfg, 1, 1);
  lagging.new_command();
  // From rest, one 0.02 s step covers 1 - exp(-0.02 / 0.3) of the way to the command.
  const Vec2 v = lagging.velocity(0, 0.0, 0.34, Vec2::Zero(), 0.02);
  EXPECT_NEAR(v.x(), 0.34 * (1 - std::exp(-0.02 / 0.3)), 1e-12);
  EXPECT_NEAR(v.y(), 0.0, 1e-12);
  cfg = NoiseConfig{};
  cfg.actuation_speed_std = 0.1;
  cfg.actuation_heading_std = 5.0;
  Actuation noisy(cfg, 2, 1);
  double speed = 0, speed2 = 0, heading2 = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    noisy.new_command();
    const Vec2 u = noisy.velocity(0, 0.0, 1.0, Vec2::Zero(), 0.02);
    speed += u.norm(), speed2 += u.squaredNorm(), heading2 += std::pow(std::atan2(u.y(), u.x()), 2);
  }
  EXPECT_NEAR(speed / n, 1.0, 0.005);
  EXPECT_NEAR(std::sqrt(speed2 / n - std::pow(speed / n, 2)), 0.1, 0.005);
  EXPECT_NEAR(std::sqrt(heading2 / n), deg2rad(5.0), deg2rad(0.2));
}

// With pose noise every controller reads the motion capture: the heuristic team
// plays differently, and what it reads is the measurement, not the truth.
TEST(Noise, ControllersReadTheMotionCapture) {
  Config noisy = real_domain(), clean = real_domain();
  clean.sim.noise = NoiseConfig{};
  clean.sim.noise.actuation_lag = noisy.sim.noise.actuation_lag;
  clean.sim.noise.actuation_speed_std = noisy.sim.noise.actuation_speed_std;
  clean.sim.noise.actuation_heading_std = noisy.sim.noise.actuation_heading_std;
  const Trace a = trace(noisy.sim, 12, 80), b = trace(clean.sim, 12, 80);
  EXPECT_NE(a.hash, b.hash);
  World world(noisy.sim, {2, 2}, 12);
  EXPECT_NE(world.seekers()[0].pose.position, world.true_seekers()[0].pose.position);
  EXPECT_EQ(world.hiders()[1].alive, world.true_hiders()[1].alive);
}

// pose_agents: one team's poses measured, the other's read true.
TEST(Noise, PoseNoiseCanBeLimitedToOneTeam) {
  Config cfg = real_domain();
  cfg.sim.noise.pose_agents = PoseAgents::Hiders;
  World world(cfg.sim, {2, 2}, 13);
  EXPECT_EQ(world.seekers()[0].pose.position, world.true_seekers()[0].pose.position);
  EXPECT_NE(world.hiders()[0].pose.position, world.true_hiders()[0].pose.position);
  cfg.sim.noise.pose_agents = PoseAgents::Seekers;
  World other(cfg.sim, {2, 2}, 13);
  EXPECT_NE(other.seekers()[0].pose.position, other.true_seekers()[0].pose.position);
  EXPECT_EQ(other.hiders()[0].pose.position, other.true_hiders()[0].pose.position);
}

// Each noise has its own stream: actuation noise on or off, the motion capture draws
// the same jitter (measured minus true) at the first measurement.
TEST(Noise, StreamsAreIndependent) {
  Config with = real_domain(), without = real_domain();
  without.sim.noise.actuation_speed_std = 0;
  without.sim.noise.actuation_heading_std = 0;
  without.sim.noise.actuation_lag = 0;
  const Trace a = trace(with.sim, 9, 1), b = trace(without.sim, 9, 1);
  for (int s = 0; s < 2; ++s)
    EXPECT_EQ(a.observed[s].position - a.truth[s].position, b.observed[s].position - b.truth[s].position);
}

// Rollout labels clone noisy worlds: a clone goes on exactly as the original.
TEST(Noise, ClonesContinueIdentically) {
  const SimConfig cfg = real_domain().sim;
  World world(cfg, {2, 1}, 21);
  const std::vector<double> seekers = {0.3, 2.0}, hiders = {-1.0};
  for (int k = 0; k < 37; ++k) world.step(seekers, hiders);
  const auto copy = world.clone();
  for (int k = 0; k < 100; ++k) {
    world.step(seekers, hiders);
    copy->step(seekers, hiders);
  }
  EXPECT_EQ(world.state_hash(), copy->state_hash());
  EXPECT_EQ(world.seekers()[1].pose.position, copy->seekers()[1].pose.position);
}

// A clone given its own noise seed (a planner's) draws other dice than the game will,
// and stepping it leaves the original's stream untouched.
TEST(Noise, ClonesWithTheirOwnDiceDiverge) {
  const SimConfig cfg = real_domain().sim;
  World world(cfg, {2, 1}, 21);
  const std::vector<double> seekers = {0.3, 2.0}, hiders = {-1.0};
  for (int k = 0; k < 37; ++k) world.step(seekers, hiders);
  const auto same = world.clone(), own = world.clone(77);
  for (int k = 0; k < 100; ++k) {
    own->step(seekers, hiders);
    world.step(seekers, hiders);
    same->step(seekers, hiders);
  }
  EXPECT_EQ(world.state_hash(), same->state_hash());
  EXPECT_NE(world.state_hash(), own->state_hash());
}

// Datasets hold the poses as observed, so replays draw what the seekers saw.
TEST(Noise, EpisodesRecordTheObservedPoses) {
  const SimConfig cfg = real_domain().sim;
  Episode episode(cfg, {2, 1}, 33);
  const Pose seen = episode.world().seekers()[0].pose, truth = episode.world().true_seekers()[0].pose;
  ASSERT_NE(seen.position, truth.position);
  episode.step();
  const EpisodeRecord r = episode.finish();
  EXPECT_FLOAT_EQ(r.seekers_pose[0], float(seen.position.x()));
  EXPECT_FLOAT_EQ(r.seekers_pose[1], float(seen.position.y()));
}

TEST(RealDomain, ArenaObstaclesAndSpeedsFollowThePaper) {
  const Config cfg = real_domain();
  EXPECT_DOUBLE_EQ(cfg.sim.arena.half_size * 2, 5.0);
  EXPECT_NEAR(cfg.sim.agents.seeker_speed, 2 * kPi * 0.05 * 65 / 60, 0.001);  // 65 rpm on 50 mm wheels
  EXPECT_NEAR(cfg.sim.agents.hider_speed, 2 * cfg.sim.agents.seeker_speed, 0.002);
  EXPECT_EQ(cfg.observation.frames, 3);
  EXPECT_EQ(cfg.train.targets, Targets::Direction);
  EXPECT_EQ(cfg.train.horizon_long, 15);
  for (uint64_t seed = 0; seed < 50; ++seed) {
    World world(cfg.sim, {3, 3}, seed);
    const auto& obstacles = world.map().obstacles;
    ASSERT_EQ(obstacles.size(), 2u);
    EXPECT_EQ(obstacles[0].type, ObstacleType::Cross);
    EXPECT_EQ(obstacles[1].type, ObstacleType::Wall);
    EXPECT_GE((obstacles[0].position - obstacles[1].position).norm(), cfg.sim.obstacles.scatter_separation);
    for (const auto& o : obstacles) EXPECT_LE(o.position.cwiseAbs().maxCoeff(), cfg.sim.obstacles.scatter_extent);
    for (const auto& a : world.seekers()) EXPECT_LE(a.pose.position.cwiseAbs().maxCoeff(), 2.5 - cfg.sim.agents.radius);
  }
  // An unknown obstacle kind is one clear error.
  EXPECT_THROW(load_config(std::string(HNS_SOURCE_DIR) + "/configs/domains/real.yaml",
                           {"sim.obstacles.scatter_kinds=cross,star"}),
               ConfigError);
}

}  // namespace
}  // namespace hns
