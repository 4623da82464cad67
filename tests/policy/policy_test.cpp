// Heuristic seeker, heuristic hider and the waypoint navigator.
#include <gtest/gtest.h>

#include "hns/policy/episode.hpp"
#include "hns/policy/heuristic_hider.hpp"
#include "hns/policy/heuristic_seeker.hpp"
#include "hns/policy/navigator.hpp"

namespace hns {
namespace {

double angle_between(double a, double b) { return std::abs(wrap_angle(a - b)); }

// A world with no obstacles and the given agents.
std::unique_ptr<World> open_world(const std::vector<Vec2>& seekers, const std::vector<Vec2>& hiders,
                                  SimConfig cfg = {}) {
  std::vector<Pose> s, h;
  for (const Vec2& p : seekers) s.push_back({p, 0.0});
  for (const Vec2& p : hiders) h.push_back({p, 0.0});
  return std::make_unique<World>(cfg, make_layout({}, cfg), s, h);
}

TEST(Navigator, PushesCloseTargetsOutTo1_5m) {
  const NavigatorConfig cfg;
  const Vec2 pushed = push_out_target({0, 0}, 0.0, {0.6, 0.8}, cfg);
  EXPECT_NEAR(pushed.norm(), 1.5, 1e-12);
  EXPECT_NEAR(heading_of(pushed), heading_of(Vec2(0.6, 0.8)), 1e-12);
  EXPECT_EQ(push_out_target({0, 0}, 0.0, {3, 0}, cfg), Vec2(3, 0));
  EXPECT_NEAR((push_out_target({1, 1}, kPi / 2, {1, 1}, cfg) - Vec2(1, 2.5)).norm(), 0.0, 1e-12);
}

TEST(Navigator, ArrivesWithin0_76mThenOwnPolicyResumes) {
  SimConfig cfg;
  Episode episode(cfg, make_layout({}, cfg), {{{0, 0}, 0.0}}, {{{-20, -20}, 0.0}});
  episode.team().command(episode.world(), 0, {10, 5}, ControllerKind::Human);
  int steps = 0;
  while (episode.team().slots()[0].waypoint && steps < 200) {
    episode.step();
    ++steps;
  }
  EXPECT_EQ(episode.team().slots()[0].kind, ControllerKind::Own);
  EXPECT_LE((episode.world().seekers()[0].pose.position - Vec2(10, 5)).norm(), 0.76 + 0.11);
  // 11.2 m at 5 m/s: about 2.2 s = 11 decision steps.
  EXPECT_NEAR(steps, 11, 2);
}

TEST(Navigator, StepsAroundAnObstacle) {
  SimConfig cfg;
  const MapLayout map = make_layout({{ObstacleType::Wall, {3, 0}, kPi / 2}}, cfg);
  const double heading = navigator_heading(map.scene, {0, 0}, {8, 0}, cfg.navigator);
  EXPECT_GT(angle_between(heading, 0.0), deg2rad(8));
  EXPECT_TRUE(map.scene.clear({0, 0}, heading, 5.0, cfg.navigator.ray_clearance));
}

TEST(Hider, FleesStraightAwayFromOneSeeker) {
  auto world = open_world({{-5, 0}}, {{0, 0}});
  HeuristicHider hider(0);
  EXPECT_LT(angle_between(hider.heading(*world), 0.0), deg2rad(1.0));
  auto world2 = open_world({{3, 4}}, {{0, 0}});
  HeuristicHider hider2(0);
  EXPECT_LT(angle_between(hider2.heading(*world2), heading_of(Vec2(-3, -4))), deg2rad(1.0));
}

TEST(Hider, SurroundedLeavesThroughTheWidestGap) {
  // Seekers at 0, 100 and 200 deg: the widest gap is 200..360 deg.
  std::vector<Vec2> seekers;
  for (double deg : {0.0, 100.0, 200.0}) seekers.push_back(unit(deg2rad(deg)) * 5.0);
  auto world = open_world(seekers, {{0, 0}});
  HeuristicHider hider(0);
  const double h = hider.heading(*world);
  EXPECT_LT(angle_between(h, deg2rad(280)), deg2rad(2.0)) << rad2deg(h);
  // Held for gap_hold even when a seeker moves into the gap.
  EXPECT_NEAR(hider.heading(*world), h, 1e-12);
}

TEST(Hider, GapAimKeepsMoreClearanceFromTheNearerSeeker) {
  const EscapeArc arc = widest_escape_arc({{0.0, 2.0}, {deg2rad(90), 6.0}, {deg2rad(200), 6.0}}, {});
  // Widest arc 200..360 deg; its end (0 deg) seeker is nearer, so aim nearer 200.
  EXPECT_NEAR(rad2deg(arc.width), 160.0, 1.01);
  EXPECT_LT(rad2deg(wrap_angle(arc.aim())) + 360.0, 280.0);
}

TEST(Hider, CorneredAgainstAWallSlidesAlongIt) {
  // Hider 1 m from the north wall, a seeker coming straight up at it.
  auto world = open_world({{0.5, 18}}, {{0, 24}});
  HeuristicHider hider(0);
  const double h = hider.heading(*world);
  EXPECT_LT(std::abs(std::sin(h)), 0.2) << rad2deg(h);  // along the wall
  EXPECT_LT(std::cos(h), 0.0) << rad2deg(h);             // away from the seeker's side (+x)
}

TEST(Hider, AloneKeepsGoingAndTurnsAwayFromWalls) {
  auto world = open_world({{-20, -20}}, {{0, 0}});
  HeuristicHider hider(0);
  EXPECT_NEAR(hider.heading(*world), 0.0, 1e-12);
  EXPECT_LT(std::cos(turn_away_from_walls({24.5, 0}, 0.3, 25.0, 1.5)), 0.0);
}

TEST(Hider, AvoidsObstaclesAhead) {
  SimConfig cfg;
  const MapLayout map = make_layout({{ObstacleType::Wall, {3, 0}, kPi / 2}}, cfg);
  World world(cfg, map, {{{-5, 0}, 0.0}}, {{{0, 0}, 0.0}});
  HeuristicHider hider(0);
  const double h = hider.heading(world);
  EXPECT_GT(angle_between(h, 0.0), deg2rad(5));
  EXPECT_TRUE(map.scene.clear({0, 0}, h, 5.0, cfg.hider.ray_clearance));
}

TEST(Seeker, ChasesTheNearestDetectedHider) {
  auto world = open_world({{0, 0}}, {{6, 0}, {0, -10}, {-3, 20}});
  HeuristicSeeker seeker(0, 1);
  EXPECT_LT(angle_between(seeker.heading(*world), 0.0), 1e-9);
  ASSERT_TRUE(seeker.last_seen());
  EXPECT_EQ(*seeker.last_seen(), Vec2(6, 0));
}

TEST(Seeker, IgnoresHidersOutsideTheDetectionBox) {
  auto world = open_world({{0, 0}}, {{16.5, 2}});
  HeuristicSeeker seeker(0, 1);
  seeker.heading(*world);
  EXPECT_FALSE(seeker.last_seen());
}

TEST(Seeker, ExploresAlongTheWallsWhenNothingIsSeen) {
  SimConfig cfg;
  cfg.agents.hider_speed = 0.0;
  cfg.seeker.detect_half_size = 0.0;  // sees nothing: explores all the time
  Episode episode(cfg, make_layout({}, cfg), {{{0, -21}, 0.0}}, {{{-24, 24}, 0.0}});
  std::set<int> sides;
  for (int t = 0; t < 150; ++t) {  // 30 s at 5 m/s: most of the 168 m loop
    episode.step();
    const Vec2 p = episode.world().seekers()[0].pose.position;
    EXPECT_GT(episode.world().scene().wall_distance(p), 1.0);
    if (std::abs(p.y() + 21) < 1) sides.insert(0);
    if (std::abs(p.x() - 21) < 1) sides.insert(1);
    if (std::abs(p.y() - 21) < 1) sides.insert(2);
    if (std::abs(p.x() + 21) < 1) sides.insert(3);
    if (!episode.world().hiders()[0].alive) break;
  }
  EXPECT_GE(sides.size(), 3u);
}

TEST(Seeker, GoesToTheLastSeenPositionThenForgetsIt) {
  SimConfig cfg;
  auto world = open_world({{0, 0}}, {{10, 0}}, cfg);
  HeuristicSeeker seeker(0, 1);
  seeker.heading(*world);
  ASSERT_TRUE(seeker.last_seen());
  // The hider leaves the box; the seeker still heads where it was.
  auto moved = open_world({{0, 0}}, {{20, 20}}, cfg);
  EXPECT_LT(angle_between(seeker.heading(*moved), 0.0), 1e-9);
  auto arrived = open_world({{9.5, 0}}, {{-20, -20}}, cfg);
  seeker.heading(*arrived);
  EXPECT_FALSE(seeker.last_seen());
}

TEST(Seeker, AvoidsAnObstacleInItsWay) {
  SimConfig cfg;
  const MapLayout map = make_layout({{ObstacleType::Wall, {3, 0}, kPi / 2}}, cfg);
  World world(cfg, map, {{{0, 0}, 0.0}}, {{{8, 0}, 0.0}});
  HeuristicSeeker seeker(0, 1);
  const double h = seeker.heading(world);
  EXPECT_GT(angle_between(h, 0.0), deg2rad(5));
}

}  // namespace
}  // namespace hns
