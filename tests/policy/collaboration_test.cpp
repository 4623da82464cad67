// The seekers' collaboration figures: the close-in angle of hand-built captures (a
// pincer is 180 deg, one pack 0), the spread and clustering of known positions, what
// one seeker or no hider seen gives, and a played episode measured through Episode.
#include <gtest/gtest.h>

#include "hns/policy/collaboration.hpp"
#include "hns/policy/episode.hpp"

namespace hns {
namespace {

// A state of seekers at `seekers` and one hider at the origin, free or caught.
TeamSnapshot state(const std::vector<Vec2>& seekers, bool free, bool seen = true) {
  return {seekers, {{0, 0}}, {free}, seen};
}

// Seekers moving by `velocity` (m per decision step) for `steps` steps, the hider
// caught at the last: the meter's close-in angle.
std::optional<double> close_in_after(std::vector<Vec2> seekers, const std::vector<Vec2>& velocity, int steps) {
  CollaborationMeter meter(5);
  for (int t = 0; t <= steps; ++t) {
    meter.decision_step(state(seekers, t < steps));
    for (size_t s = 0; s < seekers.size(); ++s) seekers[s] += velocity[s];
  }
  return meter.motion().close_in_deg();
}

TEST(Collaboration, SeekersFromOppositeSidesCloseInAt180Degrees) {
  const auto angle = close_in_after({{-6, 0}, {6, 0}}, {{1, 0}, {-1, 0}}, 5);
  ASSERT_TRUE(angle.has_value());
  EXPECT_NEAR(*angle, 180.0, 1e-9);
}

TEST(Collaboration, SeekersFromOneSideCloseInAt0Degrees) {
  const auto angle = close_in_after({{-6, 0.5}, {-7, -0.5}}, {{1, 0}, {1, 0}}, 5);
  ASSERT_TRUE(angle.has_value());
  EXPECT_NEAR(*angle, 0.0, 1e-6);
}

TEST(Collaboration, AtRightAnglesIs90AndAFarThirdSeekerDoesNotCount) {
  // The third seeker, 20 m off and moving away from the others' directions, is not one of
  // the two nearest the capture.
  const auto angle = close_in_after({{-6, 0}, {0, -6}, {0, 20}}, {{1, 0}, {0, 1}, {-1, -1}}, 5);
  ASSERT_TRUE(angle.has_value());
  EXPECT_NEAR(*angle, 90.0, 1e-9);
}

// An approach is the last second's displacement only (5 decision steps at 5 Hz).
TEST(Collaboration, AnApproachSpansTheLastSecondOnly) {
  CollaborationMeter meter(approach_steps(TimeConfig{}));
  std::vector<Vec2> seekers{{-6, -20}, {6, 0}};
  for (int t = 0; t < 20; ++t) {  // the first seeker comes up from the south for 4 s
    meter.decision_step(state(seekers, true));
    seekers[0] += Vec2(0, 1);
  }
  for (int t = 0; t <= 5; ++t) {  // then both straight at the hider, along x
    meter.decision_step(state(seekers, t < 5));
    seekers[0] += Vec2(1, 0);
    seekers[1] += Vec2(-1, 0);
  }
  ASSERT_EQ(meter.motion().close_ins, 1);
  EXPECT_NEAR(*meter.motion().close_in_deg(), 180.0, 1e-9);
  EXPECT_EQ(approach_steps(TimeConfig{}), 5);
}

// A capture in the episode's first second: the approach since the start.
TEST(Collaboration, AYoungEpisodesApproachIsItsWholeLength) {
  const auto angle = close_in_after({{-2, 0}, {0, 2}}, {{1, 0}, {0, -1}}, 2);
  ASSERT_TRUE(angle.has_value());
  EXPECT_NEAR(*angle, 90.0, 1e-9);
}

TEST(Collaboration, SpreadIsTheMeanPairDistanceOverTheStepsAHiderIsSeen) {
  CollaborationMeter meter(5);
  meter.decision_step(state({{0, 0}, {3, 0}, {0, 4}}, true));           // pairs 3, 4, 5 m: 4, clustered
  meter.decision_step(state({{0, 0}, {30, 0}, {0, 40}}, true, false));  // nothing seen: not counted
  meter.decision_step(state({{0, 0}, {6, 0}, {0, 8}}, true));           // pairs 6, 8, 10 m: 8
  const TeamMotion& m = meter.motion();
  EXPECT_EQ(m.seen_steps, 2);
  EXPECT_EQ(m.clustered_steps, 1);
  EXPECT_NEAR(*m.spread_m(), 6.0, 1e-12);
  EXPECT_FALSE(m.close_in_deg().has_value());  // no capture
  EXPECT_NEAR(mean_pair_distance({{0, 0}, {3, 4}}), 5.0, 1e-12);
  EXPECT_TRUE(any_pair_within({{0, 0}, {10, 0}, {12.9, 0}}, kClusteredM));
  EXPECT_FALSE(any_pair_within({{0, 0}, {10, 0}, {13.1, 0}}, kClusteredM));
}

TEST(Collaboration, OneSeekerOrNothingSeenMeasuresNothing) {
  CollaborationMeter alone(5);
  for (int t = 0; t < 3; ++t) alone.decision_step(state({{-3.0 + t, 0}}, t < 2));
  EXPECT_FALSE(alone.motion().spread_m().has_value());
  EXPECT_FALSE(alone.motion().close_in_deg().has_value());
  CollaborationMeter blind(5);
  blind.decision_step(state({{0, 0}, {5, 0}}, true, false));
  EXPECT_FALSE(blind.motion().spread_m().has_value());
  EXPECT_FALSE(angle_between_deg({0, 0}, {1, 0}).has_value());  // a still seeker has no direction
}

// "Seen" is the heuristic seeker's detection box: a hider 16.5 m off in x is not seen.
TEST(Collaboration, AHiderIsSeenInsideSomeSeekersDetectionBox) {
  SimConfig cfg;
  World in(cfg, make_layout({}, cfg), {{{0, 0}, 0.0}, {{-20, -20}, 0.0}}, {{{15, 15}, 0.0}});
  World out(cfg, make_layout({}, cfg), {{{0, 0}, 0.0}, {{-20, -20}, 0.0}}, {{{16.5, 2}, 0.0}});
  EXPECT_TRUE(snapshot_of(in).hider_seen);
  EXPECT_FALSE(snapshot_of(out).hider_seen);
}

// Played through Episode: two heuristic seekers either side of a standing hider run
// at it from opposite sides, and the record carries figures a second play repeats.
TEST(Collaboration, AnEpisodeRecordCarriesItsSeekersFigures) {
  SimConfig cfg;
  cfg.agents.hider_speed = 0.0;
  auto play_once = [&] {
    Episode episode(cfg, make_layout({}, cfg), {{{-8, 0}, 0.0}, {{8, 0}, kPi}}, {{{0, 0}, kPi / 2}});
    return play(episode);
  };
  const EpisodeRecord a = play_once(), b = play_once();
  ASSERT_TRUE(a.success);
  EXPECT_EQ(a.motion.seen_steps, a.num_steps);  // seen from the start to the capture
  EXPECT_GT(*a.motion.spread_m(), 2.0);
  EXPECT_LT(*a.motion.spread_m(), 16.0);
  ASSERT_EQ(a.motion.close_ins, 1);
  EXPECT_GT(*a.motion.close_in_deg(), 170.0);  // a pincer
  EXPECT_EQ(a.motion.spread_sum_m, b.motion.spread_sum_m);
  EXPECT_EQ(a.motion.close_in_sum_deg, b.motion.close_in_sum_deg);
}

}  // namespace
}  // namespace hns
