// The headless operators (scripted, planner): deterministic, one seeker at a time,
// clicks spaced; the planner wins more games than the team alone.
#include <gtest/gtest.h>

#include <filesystem>

#include "../scratch.hpp"
#include "hns/data/dataset.hpp"
#include "hns/guide/record.hpp"
#include "hns/guide/planner_operator.hpp"
#include "hns/guide/scripted_operator.hpp"
#include "hns/sim/rng.hpp"

namespace hns {
namespace {

struct Trace {
  std::vector<uint8_t> controller;
  std::vector<double> click_times;
  uint64_t hash = 0;
  bool success = false;
};

Trace run(uint64_t seed, const GuideConfig& cfg, const SimConfig& sim = {}) {
  Episode episode(sim, {3, 3}, seed);
  const std::unique_ptr<Operator> op_ptr = make_operator(episode, cfg);
  Operator& op = *op_ptr;
  Trace trace;
  int clicks = 0;
  while (!episode.done()) {
    episode.begin_decision_step();
    op.decide(episode);
    if (op.session().interventions() != clicks) {
      clicks = op.session().interventions();
      trace.click_times.push_back(episode.world().time());
    }
    // Never two seekers under human control at once.
    int human = 0;
    for (const auto& slot : episode.team().slots()) human += slot.kind == ControllerKind::Human;
    EXPECT_LE(human, 1);
    episode.run_decision_step();
  }
  const EpisodeRecord r = episode.finish();
  trace.controller = r.controller;
  trace.hash = episode.world().state_hash();
  trace.success = r.success;
  return trace;
}

GuideConfig with_operator(const std::string& kind) {
  GuideConfig cfg;
  cfg.operator_kind = parse_choice<OperatorKind>(kind).value();
  return cfg;
}

// Stands in for a person quitting: on the second episode, at decision step 30.
struct QuitAt : Decider {
  int step;
  explicit QuitAt(int at) : step(at) {}
  void decide(Episode& episode) override {
    if (episode.decision_step() == step) request_guide_stop();
  }
};

TEST(Guidance, AStoppedSessionKeepsTheEpisodeInProgress) {
  Config cfg;
  cfg.sim.time.episode_seconds = 20;
  cfg.guide.operator_kind = OperatorKind::Scripted;
  cfg.guide.setting = {2, 1};
  cfg.guide.episodes = 3;
  const std::string out =
      (test_scratch_folder("hns_guide_") / "stop.h5").string();
  int made = 0;
  const DeciderFactory quit_on_second = [&](Episode&) -> std::unique_ptr<Decider> {
    return ++made == 2 ? std::make_unique<QuitAt>(30) : nullptr;
  };
  const GuideSummary first = record_guidance(cfg, out, false, quit_on_second);
  EXPECT_TRUE(first.stopped);
  EXPECT_EQ(first.written, 2);
  {
    DatasetReader reader(out);
    ASSERT_EQ(reader.episodes().size(), 2u);
    EXPECT_FALSE(reader.read(0).truncated);
    const EpisodeRecord cut = reader.read(1);
    EXPECT_TRUE(cut.truncated);
    // The stop came during step 30, which ran to its end: 31 steps, 32 states.
    EXPECT_EQ(cut.num_steps, 31);
    EXPECT_EQ(cut.seekers_pose.size(), 32u * 2 * 3);
    EXPECT_EQ(cut.controller.size(), 31u * 2);
  }
  // --resume starts the next episode; the truncated one stays.
  const GuideSummary rest = record_guidance(cfg, out, true);
  EXPECT_EQ(rest.skipped, 2);
  EXPECT_EQ(rest.written, 1);
  DatasetReader reader(out);
  ASSERT_EQ(reader.episodes().size(), 3u);
  EXPECT_TRUE(reader.read(1).truncated);
  EXPECT_FALSE(reader.read(2).truncated);
  std::filesystem::remove(out);
}

class HeadlessOperator : public ::testing::TestWithParam<std::string> {};

TEST_P(HeadlessOperator, DeterministicForASeed) {
  const GuideConfig cfg = with_operator(GetParam());
  const Trace a = run(11, cfg), b = run(11, cfg);
  EXPECT_EQ(a.controller, b.controller);
  EXPECT_EQ(a.click_times, b.click_times);
  EXPECT_EQ(a.hash, b.hash);
}

TEST_P(HeadlessOperator, KeepsItsLimits) {
  GuideConfig cfg = with_operator(GetParam());
  cfg.min_click_interval = 1.4;
  int total_clicks = 0;
  for (uint64_t seed = 0; seed < 6; ++seed) {
    const Trace t = run(seed, cfg);
    total_clicks += static_cast<int>(t.click_times.size());
    for (size_t i = 1; i < t.click_times.size(); ++i)
      EXPECT_GE(t.click_times[i] - t.click_times[i - 1], 1.4 - 1e-9);
    for (size_t k = 0; k < t.controller.size(); k += 3) {
      int human = 0;
      for (int s = 0; s < 3; ++s) human += t.controller[k + s] == 1;
      EXPECT_LE(human, 1);
    }
  }
  EXPECT_GT(total_clicks, 5);  // it does intervene
}

INSTANTIATE_TEST_SUITE_P(Kinds, HeadlessOperator, ::testing::Values("scripted", "planner"));

// With motion-capture noise the planner's clones draw their own dice: the game it
// guides is the same whether its clones' noise streams are replayed or not.
TEST(PlannerOperator, DeterministicWithNoise) {
  SimConfig sim;
  sim.noise.pose_position_std = 0.05;
  sim.noise.actuation_heading_std = 3;
  const GuideConfig cfg = with_operator("planner");
  const Trace a = run(5, cfg, sim), b = run(5, cfg, sim);
  EXPECT_EQ(a.hash, b.hash);
  EXPECT_EQ(a.controller, b.controller);
}

// The expert stand-in must teach something: on test seeds (none of evaluation's),
// a heuristic 3v3 team under the planner wins clearly more games than alone.
TEST(PlannerOperator, WinsMoreThanTheTeamAlone) {
  const SimConfig sim;
  const GuideConfig cfg = with_operator("planner");
  int alone = 0, guided = 0;
  constexpr int kEpisodes = 12;
  for (int i = 0; i < kEpisodes; ++i) {
    const uint64_t seed = episode_seed(SeedPurpose::Test, 21, i);
    alone += run_heuristic_episode(sim, {3, 3}, seed).success;
    guided += run(seed, cfg, sim).success;
  }
  EXPECT_GE(guided, alone + 3) << "alone " << alone << ", planner " << guided << " of " << kEpisodes;
}

TEST(GuideSession, LeftClickThenArrivalThenOwnPolicy) {
  const SimConfig sim;
  Episode episode(sim, make_layout({}, sim), {{{0, 0}, 0}, {{5, 5}, 0}}, {{{-20, -20}, 0}});
  GuideSession session(episode);
  session.select(1);
  session.click({5, -3});
  EXPECT_TRUE(session.human_controlled(1));
  EXPECT_FALSE(session.human_controlled(0));
  session.select(0);
  session.click({-3, 0});  // one at a time: seeker 1 goes back to its own policy
  EXPECT_FALSE(session.human_controlled(1));
  for (int t = 0; t < 20 && session.human_controlled(0); ++t) episode.step();
  EXPECT_FALSE(session.human_controlled(0));
  session.click({4, 0});
  session.hand_back();  // right click: hand back and select the next
  EXPECT_FALSE(session.human_controlled(0));
  EXPECT_EQ(session.selected(), 1);
}

}  // namespace
}  // namespace hns

namespace hns {
namespace {

// Clicks of a planner over the first 2 s of a scene where the only hider is far
// from both seekers (outside every view square), and where one that is near.
int planner_clicks(const std::string& view, const Vec2& hider, double view_half = 14.5) {
  SimConfig sim;
  const MapLayout map = make_layout({}, sim);
  Episode episode(sim, map, {{{-20, -20}, 0}, {{-17, -20}, 0}}, {{hider, 0}});
  GuideConfig cfg = with_operator("planner");
  cfg.planner_view = parse_choice<PlannerView>(view).value();
  ObservationConfig obs;
  obs.view_half = view_half;
  PlannerOperator op(episode, cfg, obs);
  for (int t = 0; t < 10 && !episode.done(); ++t) {  // 2 s: the seekers are still far from it
    episode.begin_decision_step();
    op.decide(episode);
    episode.run_decision_step();
  }
  return op.session().interventions();
}

TEST(PlannerOperator, TheTeamViewKnowsOnlyTheHidersTheSeekersHaveSeen) {
  // The full view sends a seeker after the far hider; the team view knows of none.
  EXPECT_GT(planner_clicks("full", {20, 20}), 0);
  EXPECT_EQ(planner_clicks("team", {20, 20}), 0);
  // A view square that covers the arena: the team view is the full view.
  EXPECT_EQ(planner_clicks("team", {20, 20}, 60), planner_clicks("full", {20, 20}));
}

}  // namespace
}  // namespace hns
