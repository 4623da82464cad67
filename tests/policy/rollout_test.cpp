// World clones, heuristic rollouts, the rollout oracle, learned seekers holding
// their targets, and collection perturbations.
#include <gtest/gtest.h>

#include "hns/eval/collect.hpp"
#include "hns/policy/episode.hpp"
#include "hns/eval/evaluate.hpp"
#include "hns/eval/teachers.hpp"
#include "hns/policy/rollout.hpp"

namespace hns {
namespace {

constexpr uint64_t kSeed = 0xC0FFEE;

TEST(Clone, StepsExactlyAsTheOriginal) {
  Episode episode(SimConfig{}, {3, 3}, kSeed);
  for (int k = 0; k < 40; ++k) episode.step();
  std::unique_ptr<World> copy = episode.world().clone();
  EXPECT_EQ(copy->state_hash(), episode.world().state_hash());
  TeamController team = episode.team();
  std::vector<double> a, b, c, d;
  for (int k = 0; k < 500; ++k) {
    episode.team().headings(episode.world(), a, b);
    episode.world().step(a, b);
    team.headings(*copy, c, d);
    copy->step(c, d);
  }
  EXPECT_EQ(copy->state_hash(), episode.world().state_hash());
}

TEST(Clone, LeavesTheOriginalUntouched) {
  Episode episode(SimConfig{}, {2, 1}, kSeed);
  for (int k = 0; k < 10; ++k) episode.step();
  const uint64_t before = episode.world().state_hash();
  heuristic_rollout(episode.world(), episode.team(), {1, 5});
  EXPECT_EQ(episode.world().state_hash(), before);
}

TEST(Rollout, OfTheHeuristicTeamIsItsOwnFuture) {
  // A heuristic episode's recorded positions at t+1 and t+5 are what a rollout
  // from the state at t predicts (nothing else acts in it).
  Config cfg;
  cfg.sim.time.episode_seconds = 30;
  Episode episode(cfg.sim, {3, 2}, kSeed);
  episode.label_rollouts({1, 5});
  const EpisodeRecord r = play(episode);
  ASSERT_EQ(r.rollout.size(), static_cast<size_t>(r.num_steps) * 3 * 2 * 2);
  int checked = 0, equal = 0;
  for (int t = 0; t + 5 <= r.num_steps; t += 7)
    for (int s = 0; s < 3; ++s) {
      ++checked;
      const bool one = (r.rollout_at(t, s, 0) - r.seeker_pose(t + 1, s).position).norm() < 1e-3;
      const bool five = (r.rollout_at(t, s, 1) - r.seeker_pose(t + 5, s).position).norm() < 1e-3;
      equal += one && five;
    }
  EXPECT_GT(checked, 30);
  EXPECT_EQ(equal, checked);
}

TEST(Rollout, StopsMovingWhenTheEpisodeEnds) {
  Config cfg;
  cfg.sim.time.episode_seconds = 1.0;  // 5 decision steps
  Episode episode(cfg.sim, {2, 1}, kSeed);
  for (int k = 0; k < 4; ++k) episode.step();
  const auto at = heuristic_rollout(episode.world(), episode.team(), {1, 5, 20});
  // One decision step was left: t+1 is the end, and later horizons stay there.
  EXPECT_NE(at[0][0], episode.world().seekers()[0].pose.position);
  EXPECT_EQ(at[0][0], at[1][0]);
  EXPECT_EQ(at[1][0], at[2][0]);
}

TEST(Oracle, RolloutTargetsWinWhereTheHeuristicTeamOftenLoses) {
  Config cfg;
  cfg.eval.setting = {2, 1};
  cfg.eval.seeds = 1;
  cfg.eval.episodes = 12;
  const Setting setting = cfg.eval.setting;
  const EvalResult heuristic = evaluate(cfg, heuristic_team(setting));
  const EvalResult oracle = evaluate(cfg, heuristic_team(setting, "oracle"), oracle_factory("rollout:5"));
  EXPECT_GE(oracle.success_mean, 0.9);
  EXPECT_GT(oracle.success_mean, heuristic.success_mean + 0.2);
  EXPECT_THROW(oracle_factory("rollout"), std::invalid_argument);
  EXPECT_THROW(oracle_factory("rollout:x"), std::invalid_argument);
  EXPECT_THROW(oracle_factory("future:5"), std::invalid_argument);
}

TEST(Team, LearnedSeekersHoldTheirTargetHumansHandBack) {
  SimConfig cfg;
  for (ControllerKind kind : {ControllerKind::Learned, ControllerKind::Human}) {
    Episode episode(cfg, make_layout({}, cfg), {{{0, 0}, 0.0}}, {{{-20, -20}, 0.0}});
    episode.team().command(episode.world(), 0, {3, 0}, kind);
    for (int k = 0; k < 10; ++k) episode.step();  // 2 s: long arrived
    const SeekerSlot& slot = episode.team().slots()[0];
    if (kind == ControllerKind::Learned) {
      EXPECT_EQ(slot.kind, ControllerKind::Learned);
      ASSERT_TRUE(slot.waypoint);
      // It stays about its target instead of wandering off under the heuristic.
      EXPECT_LT((episode.world().seekers()[0].pose.position - Vec2(3, 0)).norm(), 1.6);
    } else {
      EXPECT_EQ(slot.kind, ControllerKind::Own);
      EXPECT_FALSE(slot.waypoint);
    }
  }
}

TEST(Perturb, FlagsItsStepsAndIsSeededByTheEpisode) {
  Config cfg;
  cfg.sim.time.episode_seconds = 40;
  cfg.collect.perturb_prob = 0.05;
  cfg.collect.perturb_steps = 4;
  const EpisodeRecord a = collect_episode(cfg, {3, 3}, kSeed, 0), b = collect_episode(cfg, {3, 3}, kSeed, 0);
  EXPECT_EQ(a.seekers_pose, b.seekers_pose);
  EXPECT_EQ(a.controller, b.controller);
  // Runs of Perturbed steps last perturb_steps (or end with the episode).
  int perturbed = 0;
  for (int s = 0; s < 3; ++s) {
    int run = 0;
    for (int t = 0; t < a.num_steps; ++t) {
      const bool p = a.controller_at(t, s) == static_cast<uint8_t>(ControllerKind::Perturbed);
      perturbed += p;
      if (p) ++run;
      if (!p && run) {
        EXPECT_EQ(run % 4, 0) << "seeker " << s << " t " << t;
        run = 0;
      }
    }
  }
  EXPECT_GT(perturbed, 10);
  cfg.collect.perturb_prob = 0;
  const EpisodeRecord plain = collect_episode(cfg, {3, 3}, kSeed, 0);
  for (uint8_t c : plain.controller) EXPECT_EQ(c, 0);
  EXPECT_NE(plain.seekers_pose, a.seekers_pose);
}

}  // namespace
}  // namespace hns
