// hns analyze team: the baselines a team stage's slot errors are read against
// (standing still, constant velocity), the own-map bound's matching of a teammate's
// own sample, and the one clear error for a run without a team stage.
#include "hns/learn/analyze_team.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numeric>

#include "hns/learn/errors.hpp"
#include "hns/util/files.hpp"
#include "learn_helpers.hpp"

namespace hns {
namespace {

// Three seekers in straight lines at constant speeds (hand_made_episode), every step a sample.
struct HandMadeSet {
  std::vector<EpisodeRecord> records;
  SampleSet set;
  std::vector<size_t> all;
};
HandMadeSet hand_made_set(const Config& cfg) {
  HandMadeSet h;
  h.records = {hand_made_episode(30)};
  h.records[0].obstacles = {};
  h.set = samples_from_records(h.records, cfg, 1.0);
  h.all.resize(h.set.size_n());
  std::iota(h.all.begin(), h.all.end(), 0);
  return h;
}

Config relative_config(TeamFrame frame) {
  Config cfg;
  cfg.observation.size = 32;
  cfg.train.targets = Targets::Relative;
  cfg.train.team_frame = frame;
  return cfg;
}

// The labels themselves as the network's predictions.
std::vector<std::array<float, 8>> labels_as_predictions(const SampleSet& set, const std::vector<size_t>& pool) {
  std::vector<std::array<float, 8>> p(pool.size());
  for (size_t k = 0; k < pool.size(); ++k)
    std::copy(set.targets[pool[k]].team, set.targets[pool[k]].team + 8, p[k].begin());
  return p;
}

// Samples whose last and next second are both recorded (from t = 1 past the episode's end
// the label stops at its last step): there a straight line at constant speed is exact.
std::vector<size_t> mid_episode(const SampleSet& set, int steps) {
  std::vector<size_t> pool;
  for (size_t i = 0; i < set.size_n(); ++i)
    if (set.step[i] >= 1 && set.step[i] + 5 <= steps) pool.push_back(i);
  return pool;
}

// Each teammate's own frame: a pair is that seeker's 1-s move, so standing still misses
// by the label's norm, constant velocity by nothing, and the labels predicted from each
// teammate's own sample match every teammate pair exactly.
TEST(AnalyzeTeam, BaselinesInTheTeammatesOwnFrame) {
  const Config cfg = relative_config(TeamFrame::Own);
  const HandMadeSet h = hand_made_set(cfg);
  const std::vector<size_t> pool = mid_episode(h.set, 30);
  const std::vector<TeamSlot> slots = team_slots(h.set, h.records, pool, labels_as_predictions(h.set, pool), cfg.train);
  ASSERT_EQ(slots.size(), 4u);
  for (int k = 0; k < 3; ++k) {
    double norm = 0;
    for (size_t i : pool) norm += std::hypot(h.set.targets[i].team[2 * k], h.set.targets[i].team[2 * k + 1]);
    EXPECT_EQ(slots[k].samples, static_cast<long>(pool.size()));
    EXPECT_NEAR(slots[k].standing_still, norm / pool.size(), 1e-4) << "slot " << k;
    EXPECT_NEAR(slots[k].constant_velocity, 0.0, 1e-4) << "slot " << k;
    EXPECT_NEAR(slots[k].network, 0.0, 1e-6);
  }
  // Every teammate is a sample of its own at the same step.
  EXPECT_TRUE(std::isnan(slots[0].own_map_bound));
  EXPECT_EQ(slots[0].bound_samples, 0);
  for (int k = 1; k < 3; ++k) {
    EXPECT_EQ(slots[k].bound_samples, static_cast<long>(pool.size()));
    EXPECT_NEAR(slots[k].own_map_bound, 0.0, 1e-4);
  }
  // A 3-seeker team has no third teammate.
  EXPECT_EQ(slots[3].samples, 0);
  EXPECT_TRUE(std::isnan(slots[3].standing_still));
}

// The paper's shared frame: a teammate's pair is measured from the seeker, yet standing
// still still misses by that teammate's move (5 steps at s + 1 m per step), and the
// bound, an own-slot prediction, is moved into the seeker's frame before it is compared.
TEST(AnalyzeTeam, BaselinesInTheReferenceFrameAreTheSeekersMoves) {
  const Config cfg = relative_config(TeamFrame::Reference);
  const HandMadeSet h = hand_made_set(cfg);
  const std::vector<size_t> pool = mid_episode(h.set, 30);
  const std::vector<TeamSlot> slots = team_slots(h.set, h.records, pool, labels_as_predictions(h.set, pool), cfg.train);
  for (int k = 0; k < 3; ++k) {
    double move = 0;
    for (size_t i : pool) move += 5.0 * (h.set.targets[i].seeker_of[k] + 1);
    EXPECT_NEAR(slots[k].standing_still, move / pool.size(), 1e-4) << "slot " << k;
    EXPECT_NEAR(slots[k].constant_velocity, 0.0, 1e-4) << "slot " << k;
  }
  for (int k = 1; k < 3; ++k) EXPECT_NEAR(slots[k].own_map_bound, 0.0, 1e-4);
}

// At t = 0 no past is recorded: constant velocity stands still; early on it scales the
// displacement over the steps there are up to the horizon.
TEST(AnalyzeTeam, ConstantVelocityEarlyInAnEpisode) {
  const Config cfg = relative_config(TeamFrame::Own);
  const HandMadeSet h = hand_made_set(cfg);
  std::vector<size_t> first, early;
  for (size_t i : h.all) (h.set.step[i] == 0 ? first : early).push_back(i);
  early.resize(3 * 4);  // steps 1-4
  const std::vector<TeamSlot> at_start =
      team_slots(h.set, h.records, first, labels_as_predictions(h.set, first), cfg.train);
  EXPECT_NEAR(at_start[0].constant_velocity, at_start[0].standing_still, 1e-6);
  EXPECT_GT(at_start[0].standing_still, 4.0);
  const std::vector<TeamSlot> soon =
      team_slots(h.set, h.records, early, labels_as_predictions(h.set, early), cfg.train);
  EXPECT_NEAR(soon[0].constant_velocity, 0.0, 1e-4);
}

// A teammate network (PE-N's, 6 outputs) has no own slot: no network error there, no bound.
TEST(AnalyzeTeam, ATeammateNetworkHasNoOwnSlotAndNoBound) {
  const Config cfg = relative_config(TeamFrame::Own);
  const HandMadeSet h = hand_made_set(cfg);
  std::vector<std::array<float, 8>> predicted = labels_as_predictions(h.set, h.all);
  for (auto& p : predicted) p[0] = p[1] = std::nanf("");
  const std::vector<TeamSlot> slots = team_slots(h.set, h.records, h.all, predicted, cfg.train);
  EXPECT_TRUE(std::isnan(slots[0].network));
  EXPECT_FALSE(std::isnan(slots[0].standing_still));
  EXPECT_NEAR(slots[1].network, 0.0, 1e-6);
  EXPECT_EQ(slots[1].bound_samples, 0);
  EXPECT_TRUE(std::isnan(slots[1].own_map_bound));
}

// A run folder without a team stage (IL-Long) is one clear error.
TEST(AnalyzeTeam, ARunWithoutATeamStageIsRefused) {
  const std::string run = scratch("il_long_run");
  std::filesystem::create_directories(run + "/stages/il-long");
  write_file_atomically(run + "/stages/il-long/best.pt", "");
  Config cfg;
  cfg.train.method = Method::IlLong;
  try {
    analyze_team(run, {}, cfg);
    FAIL() << "no error";
  } catch (const TrainError& e) {
    EXPECT_NE(std::string(e.what()).find("no team stage"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("il-long"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hns
