// The simulator: obstacles, spawns, capture, time limit and determinism.
#include <gtest/gtest.h>

#include <set>

#include "hns/policy/episode.hpp"
#include "hns/sim/map.hpp"
#include "hns/sim/world.hpp"

namespace hns {
namespace {

TEST(Obstacles, ShapesHaveTheSpecSizes) {
  const ObstacleConfig cfg;
  auto shapes = [&](ObstacleType t) { return obstacle_shapes({t, {0, 0}, 0.3}, cfg); };
  const auto wall = shapes(ObstacleType::Wall);
  ASSERT_EQ(wall.size(), 1u);
  EXPECT_DOUBLE_EQ(wall[0].half.x() * 2, 8.0);
  EXPECT_DOUBLE_EQ(wall[0].half.y() * 2, 0.3);
  const auto cylinder = shapes(ObstacleType::Cylinder);
  ASSERT_EQ(cylinder.size(), 1u);
  EXPECT_DOUBLE_EQ(cylinder[0].radius * 2, 6.0);
  const auto cross = shapes(ObstacleType::Cross);
  ASSERT_EQ(cross.size(), 2u);
  for (const Shape& s : cross) {
    EXPECT_DOUBLE_EQ(s.half.x() * 2, 6.0);
    EXPECT_DOUBLE_EQ(s.half.y() * 2, 0.26);
    EXPECT_NEAR((s.centre - Vec2(0, 0)).norm(), 0.0, 1e-12);  // bars cross at their middles
  }
  EXPECT_NEAR(std::abs(wrap_angle(cross[0].angle - cross[1].angle)), kPi / 2, 1e-12);
  const auto l = shapes(ObstacleType::LShape);
  ASSERT_EQ(l.size(), 2u);
  EXPECT_DOUBLE_EQ(l[0].half.x() * 2, 6.0);
  EXPECT_DOUBLE_EQ(l[0].half.y() * 2, 0.6);
  EXPECT_NEAR(std::abs(wrap_angle(l[0].angle - l[1].angle)), kPi / 2, 1e-12);
  // The bars meet at one end: the L's outer corner is shared by both bars' ends.
  const Vec2 end0 = l[0].centre - unit(l[0].angle) * 2.7, end1 = l[1].centre - unit(l[1].angle) * 2.7;
  EXPECT_NEAR((end0 - end1).norm(), 0.0, 1e-9);
}

TEST(Obstacles, PlacementOnePerQuadrantAndOneAtTheCentre) {
  const SimConfig cfg;
  std::set<int> types;
  const std::set<double> grid = {8.5, 9.5, 10.5, 11.5}, centre = {-1.5, -0.5, 0.5, 1.5};
  for (uint64_t seed = 0; seed < 300; ++seed) {
    Rng rng(seed);
    const MapLayout map = generate_map(cfg, rng);
    ASSERT_EQ(map.obstacles.size(), 5u);
    std::set<std::pair<int, int>> quadrants;
    for (int i = 0; i < 4; ++i) {
      const Vec2 p = map.obstacles[i].position;
      EXPECT_TRUE(grid.count(std::abs(p.x())) && grid.count(std::abs(p.y()))) << p.transpose();
      quadrants.insert({p.x() > 0, p.y() > 0});
    }
    EXPECT_EQ(quadrants.size(), 4u);
    const Vec2 c = map.obstacles[4].position;
    EXPECT_TRUE(centre.count(c.x()) && centre.count(c.y())) << c.transpose();
    for (const Obstacle& o : map.obstacles) {
      EXPECT_GE(o.yaw, 0.0);
      EXPECT_LT(o.yaw, 2 * kPi);
      types.insert(int(o.type));
    }
  }
  EXPECT_EQ(types.size(), 4u);
}

TEST(Obstacles, UniformPlacementStaysInRange) {
  SimConfig cfg;
  cfg.obstacles.placement = ObstaclePlacement::Uniform;
  for (uint64_t seed = 0; seed < 100; ++seed) {
    Rng rng(seed);
    const MapLayout map = generate_map(cfg, rng);
    for (int i = 0; i < 4; ++i)
      for (double v : {map.obstacles[i].position.x(), map.obstacles[i].position.y()}) {
        EXPECT_GE(std::abs(v), 8.5);
        EXPECT_LE(std::abs(v), 11.5);
      }
  }
}

TEST(Spawns, RingSeparationAndFreeOfObstacles) {
  const SimConfig cfg;
  for (uint64_t seed = 0; seed < 200; ++seed) {
    World world(cfg, Setting{4, 4}, seed);
    std::vector<Vec2> points;
    for (const auto* team : {&world.seekers(), &world.hiders()})
      for (const Agent& a : *team) points.push_back(a.pose.position);
    for (size_t i = 0; i < points.size(); ++i) {
      const double ring = std::max(std::abs(points[i].x()), std::abs(points[i].y()));
      EXPECT_GE(ring, 14.5);
      EXPECT_LE(ring, 18.5);
      for (const Shape& s : world.scene().shapes) EXPECT_FALSE(box_overlaps(s, points[i], 0.5));
      for (size_t j = 0; j < i; ++j) EXPECT_GE((points[i] - points[j]).norm(), 10.0);
    }
  }
}

// A scene with no obstacles where nobody turns: the seeker drives +x at the hider.
struct Approach {
  SimConfig cfg;
  Approach() {
    cfg.agents.hider_speed = 0.0;
  }
};

TEST(Capture, AtTouchAndNotBefore) {
  Approach a;
  MapLayout empty = make_layout({}, a.cfg);
  World world(a.cfg, empty, {{{0, 0}, 0.0}}, {{{6.03, 0}, 0.0}});
  double previous = 6.03;
  for (int step = 0; step < 100 && world.hiders()[0].alive; ++step) {
    EXPECT_GT(previous, 1.5);
    world.step({0.0}, {0.0});
    previous = (world.seekers()[0].pose.position - world.hiders()[0].pose.position).norm();
    if (previous > 1.5) EXPECT_TRUE(world.hiders()[0].alive) << "caught at " << previous;
  }
  EXPECT_FALSE(world.hiders()[0].alive);
  EXPECT_LE(previous, 1.5);
  EXPECT_GT(previous, 1.5 - 0.1 - 1e-6);  // caught on the first step within reach
  EXPECT_TRUE(world.all_caught());
  EXPECT_NEAR(world.hiders()[0].caught_at, world.time(), 1e-12);
}

TEST(Capture, HidersPassThroughEachOther) {
  SimConfig cfg;
  MapLayout empty = make_layout({}, cfg);
  World world(cfg, empty, {{{-20, -20}, 0.0}}, {{{-3, 0}, 0.0}, {{3, 0}, kPi}});
  for (int i = 0; i < 50; ++i) world.step({0.0}, {0.0, kPi});
  EXPECT_GT(world.hiders()[0].pose.position.x(), 3.0);  // swapped places without bouncing
  EXPECT_LT(world.hiders()[1].pose.position.x(), -3.0);
}

TEST(Capture, SeekersCollideWithEachOther) {
  SimConfig cfg;
  MapLayout empty = make_layout({}, cfg);
  World world(cfg, empty, {{{-3, 0}, 0.0}, {{3, 0}, kPi}}, {{{-20, -20}, 0.0}});
  for (int i = 0; i < 50; ++i) world.step({0.0, kPi}, {0.0});
  EXPECT_GE((world.seekers()[0].pose.position - world.seekers()[1].pose.position).norm(), 1.5 - 0.02);
}

TEST(Time, EpisodeEndsAtTheLimit) {
  SimConfig cfg;
  cfg.agents.seeker_speed = 0.0;
  cfg.agents.hider_speed = 0.0;
  Episode episode(cfg, make_layout({}, cfg), {{{-10, 0}, 0.0}}, {{{10, 0}, 0.0}});
  while (!episode.done()) episode.step();
  EXPECT_EQ(episode.world().physics_steps(), 6000);
  const EpisodeRecord r = episode.finish();
  EXPECT_EQ(r.num_steps, 600);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.seekers_pose.size(), 601u * 3);
}

// Runs the heuristic team of a fixed random episode for n physics steps.
uint64_t hash_after(uint64_t seed, int physics_steps) {
  const SimConfig cfg;
  Episode episode(cfg, Setting{3, 3}, seed);
  std::vector<double> s, h;
  for (int i = 0; i < physics_steps && !episode.world().done(); ++i) {
    episode.team().headings(episode.world(), s, h);
    episode.world().step(s, h);
  }
  return episode.world().state_hash();
}

TEST(Determinism, SameSeedSameStateHash) {
  const uint64_t seed = episode_seed(SeedPurpose::Test, 0, 0);
  EXPECT_EQ(hash_after(seed, 1000), hash_after(seed, 1000));
  EXPECT_NE(hash_after(seed, 1000), hash_after(seed + 1, 1000));
}

TEST(Determinism, GoldenStateHashOfACanonicalScene) {
  // Changes whenever the simulation's arithmetic changes: update deliberately.
  constexpr uint64_t kGolden = 16598296100417994464ull;
  const uint64_t got = hash_after(episode_seed(SeedPurpose::Test, 0, 0), 1500);
  EXPECT_EQ(got, kGolden) << "state hash after 1500 steps is now " << got;
}

TEST(Determinism, EpisodeReRunsAloneFromItsSeed) {
  const SimConfig cfg;
  const uint64_t seed = episode_seed(SeedPurpose::Collect, 7, 42);
  const EpisodeRecord a = run_heuristic_episode(cfg, {2, 2}, seed, 42);
  const EpisodeRecord b = run_heuristic_episode(cfg, {2, 2}, seed, 42);
  EXPECT_EQ(a.seekers_pose, b.seekers_pose);
  EXPECT_EQ(a.hiders_pose, b.hiders_pose);
  EXPECT_EQ(a.num_steps, b.num_steps);
}

TEST(Rng, SeedStreamsDoNotCollide) {
  std::set<uint64_t> seen;
  for (auto purpose : {SeedPurpose::Collect, SeedPurpose::Human, SeedPurpose::Eval})
    for (uint64_t run = 0; run < 5; ++run)
      for (uint64_t i = 0; i < 200; ++i) EXPECT_TRUE(seen.insert(episode_seed(purpose, run, i)).second);
}

TEST(Setting, ParsesAndRejects) {
  EXPECT_EQ(parse_setting("3v2"), (Setting{3, 2}));
  for (const char* bad : {"3vx", "0v2", "v3", "3v", "3x3", "9v1", "-1v2", ""})
    EXPECT_THROW(parse_setting(bad), std::invalid_argument) << bad;
  EXPECT_EQ(parse_settings("all").size(), 10u);
  EXPECT_EQ(parse_settings("2v1,3v3").size(), 2u);
}

}  // namespace
}  // namespace hns
