// The episode runner: its two paths (threads for heuristic teams, lockstep lanes
// for teams with policies) play the same episodes, and hand them on in job order.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <stdexcept>

#include "hns/eval/runner.hpp"

namespace hns {
namespace {

// A deterministic stand-in for a network: each seeker is sent a fixed offset
// from where it is, turned by the brightness of its stack (so the observation
// matters). Counts the seekers it is asked about.
class OffsetPolicy : public SeekerPolicy {
 public:
  explicit OffsetPolicy(size_t stack_bytes) : stack_bytes_(stack_bytes) {}
  std::vector<Vec2> predict(const uint8_t* stacks, const std::vector<Vec2>& positions) override {
    std::vector<Vec2> out;
    for (size_t i = 0; i < positions.size(); ++i) {
      long sum = 0;
      for (size_t b = 0; b < stack_bytes_; ++b) sum += stacks[i * stack_bytes_ + b];
      const double angle = static_cast<double>(sum % 628) / 100.0;
      out.push_back(positions[i] + 4.0 * Vec2(std::cos(angle), std::sin(angle)));
    }
    asked += static_cast<long>(positions.size());
    return out;
  }
  std::atomic<long> asked{0};

 private:
  size_t stack_bytes_;
};

Config small_config() {
  Config cfg;
  cfg.sim.time.episode_seconds = 8;
  cfg.observation.size = 32;
  cfg.run.jobs = 2;
  return cfg;
}

std::vector<EpisodeJob> jobs_of(int n) {
  std::vector<EpisodeJob> jobs;
  for (int i = 0; i < n; ++i) jobs.push_back({0xABC0ull + static_cast<uint64_t>(i) * 7919, i});
  return jobs;
}

TEST(Runner, LockstepPlaysWhatEachEpisodeAlonePlays) {
  const Config cfg = small_config();
  const Setting setting{3, 2};
  const size_t bytes = static_cast<size_t>(cfg.observation.frames) * 4 * cfg.observation.size * cfg.observation.size;
  auto policy = std::make_shared<OffsetPolicy>(bytes);
  TeamSpec team = heuristic_team(setting, "offset");
  team.per_seeker = {policy, nullptr, policy};  // a mixed team: the middle seeker its own heuristic
  const std::vector<EpisodeJob> jobs = jobs_of(5);

  // Lockstep: all five episodes in one pool of lanes.
  std::vector<EpisodeRecord> lockstep;
  std::vector<int> order;
  const long decisions = run_episodes(cfg, team, setting, jobs, {}, [&](int j, EpisodeRecord& r) {
    order.push_back(j);
    lockstep.push_back(std::move(r));
  });
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4}));  // job order, whatever order they ended in
  EXPECT_EQ(decisions, policy->asked.load());
  EXPECT_GT(decisions, 0);

  // Alone: the heuristic team on threads, the same policy driving the same seekers
  // as guidance's teammates do.
  std::vector<EpisodeRecord> alone;
  run_episodes(cfg, heuristic_team(setting), setting, jobs, {policy_teammates(cfg, team), {}},
               [&](int, EpisodeRecord& r) { alone.push_back(std::move(r)); });
  ASSERT_EQ(alone.size(), lockstep.size());
  int learned_steps = 0;
  for (size_t e = 0; e < alone.size(); ++e) {
    EXPECT_EQ(alone[e].num_steps, lockstep[e].num_steps) << e;
    EXPECT_EQ(alone[e].seekers_pose, lockstep[e].seekers_pose) << e;
    EXPECT_EQ(alone[e].controller, lockstep[e].controller) << e;
    for (uint8_t c : lockstep[e].controller) learned_steps += c == static_cast<uint8_t>(ControllerKind::Learned);
  }
  EXPECT_GT(learned_steps, 0);
}

TEST(Runner, AHeuristicTeamOnThreadsIsTheSameOnOne) {
  Config cfg = small_config();
  const Setting setting{2, 2};
  const std::vector<EpisodeJob> jobs = jobs_of(6);
  std::vector<EpisodeRecord> two, one;
  run_episodes(cfg, heuristic_team(setting), setting, jobs, {}, [&](int, EpisodeRecord& r) { two.push_back(std::move(r)); });
  cfg.run.jobs = 1;
  run_episodes(cfg, heuristic_team(setting), setting, jobs, {}, [&](int, EpisodeRecord& r) { one.push_back(std::move(r)); });
  ASSERT_EQ(two.size(), 6u);
  for (size_t e = 0; e < two.size(); ++e) {
    EXPECT_EQ(two[e].index, static_cast<int>(e));
    EXPECT_EQ(two[e].seekers_pose, one[e].seekers_pose) << e;
  }
}

// A stop (guidance's q or a signal) asked before each decision step: the episodes in
// flight end truncated where they are and are handed on; no episode runs past it.
TEST(Runner, AStopEndsTheEpisodesInFlightTruncated) {
  Config cfg = small_config();
  cfg.run.jobs = 1;
  const Setting setting{2, 1};
  int asked = 0;
  EpisodeExtras extras;
  extras.stop = [&] { return ++asked > 45; };  // episodes are at most 40 decision steps
  std::vector<EpisodeRecord> records;
  run_episodes(cfg, heuristic_team(setting), setting, jobs_of(4), extras,
               [&](int, EpisodeRecord& r) { records.push_back(std::move(r)); });
  ASSERT_EQ(records.size(), 4u);
  EXPECT_FALSE(records[0].truncated);
  EXPECT_TRUE(records[1].truncated);
  EXPECT_GT(records[1].num_steps, 0);
  EXPECT_EQ(records[0].num_steps + records[1].num_steps, 45);  // asked once before each step
  EXPECT_TRUE(records[2].truncated && records[3].truncated);
  EXPECT_EQ(records[2].num_steps + records[3].num_steps, 0);

  // Lockstep: every lane in flight is cut at the same step; no job starts after.
  const size_t bytes = static_cast<size_t>(cfg.observation.frames) * 4 * cfg.observation.size * cfg.observation.size;
  TeamSpec team = heuristic_team(setting, "offset");
  team.per_seeker = {std::make_shared<OffsetPolicy>(bytes), nullptr};
  asked = 0;
  extras.stop = [&] { return ++asked > 10; };
  records.clear();
  run_episodes(cfg, team, setting, jobs_of(3), extras, [&](int, EpisodeRecord& r) { records.push_back(std::move(r)); });
  ASSERT_EQ(records.size(), 3u);
  for (const EpisodeRecord& r : records) {
    EXPECT_TRUE(r.truncated);
    EXPECT_EQ(r.num_steps, 10);
  }
}

TEST(Runner, RefusesATeamOfTheWrongSize) {
  const Config cfg = small_config();
  EXPECT_THROW(run_episodes(cfg, heuristic_team({2, 1}), {3, 1}, jobs_of(1), {}, [](int, EpisodeRecord&) {}),
               std::invalid_argument);
}

}  // namespace
}  // namespace hns
