#pragma once
// Learned policies in evaluation: loading a run or checkpoint, and mixed teams
// whose learned seekers decide together in one batched forward pass.
//
// No torch in this header.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hns/eval/collect.hpp"
#include "hns/eval/evaluate.hpp"

namespace hns {

// The waypoint a network output means: a world position (targets = world), an offset
// from the seeker (relative), or a direction followed direction_step metres (direction).
Vec2 waypoint_of(const Vec2& output, const Vec2& position, const std::string& targets, double direction_step);

class LearnedPolicy {
 public:
  // A run folder (its policy.pt) or a checkpoint file. Throws TrainError when the
  // checkpoint's input spec (frames, size) does not match cfg.observation.
  static std::shared_ptr<LearnedPolicy> load(const std::string& run_or_checkpoint, const Config& cfg);
  ~LearnedPolicy();

  const std::string& path() const;
  const std::string& method() const;
  // The input it was trained on: stacks of channels x size x size.
  int input_channels() const;
  int input_size() const;
  // n stacks (uint8 [n, frames*4, size, size]) of seekers now at `positions`
  // -> n world positions (a policy trained on relative targets adds them back).
  std::vector<Vec2> predict(const uint8_t* stacks, const std::vector<Vec2>& positions);

 private:
  struct Impl;
  explicit LearnedPolicy(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Who drives each seeker: nullptr = its own heuristic.
struct TeamSpec {
  std::string label;  // e.g. "il-long+pe-t"
  std::string team;   // "single" or "2+1"
  std::vector<std::shared_ptr<LearnedPolicy>> per_seeker;
};

// Parses --policy and --team for a setting: "heuristic", "RUN", or
// "name=RUN,name=RUN" (or heuristic in place of a RUN) split by --team k+m.
TeamSpec parse_team(const std::string& policy, const std::string& team, const Setting& setting, const Config& cfg);

// A Decider that drives the seekers a policy owns (per_seeker non-null) and that
// a human does not control at this step: for guidance with learned teammates.
DeciderFactory learned_teammates(const Config& cfg, const TeamSpec& team);

struct LearnedEvalStats {
  long decisions = 0;  // learned seeker decisions
  double seconds = 0;
};

// Evaluates a team over cfg.eval's seeds; `make_decider` (may be null) adds an
// operator on top. Episodes run in lockstep so all learned seekers of a decision
// step share one forward pass per policy.
// `shard` plays only its part (hns eval --shard).
EvalResult evaluate_team(const Config& cfg, const TeamSpec& team, const DeciderFactory& make_decider,
                         LearnedEvalStats* stats = nullptr, const Shard& shard = {}, const EpisodeSink& keep = {});

// One episode to play: its seed and its index in the run.
struct EpisodeJob {
  uint64_t seed = 0;
  int index = 0;
};
using EpisodeDone = std::function<void(int job, EpisodeRecord& record)>;
// Plays the jobs of one setting with the team, 128 episodes in lockstep; every
// finished episode goes to `done` (with rollout labels when horizons are given).
// Returns the learned decisions made.
long play_team_episodes(const Config& cfg, const TeamSpec& team, const Setting& setting,
                        const std::vector<EpisodeJob>& jobs, const DeciderFactory& make_decider,
                        const std::vector<int>& rollout_horizons, const EpisodeDone& done);

// `hns collect` with cfg.collect.policy (a run) driving every seeker: dataset
// aggregation. With collect.label = rollout every state also stores the heuristic
// team's rollout from it. Crash-safe and resumable like collect().
CollectSummary collect_with_policy(const Config& cfg, const std::string& out, bool resume);

}  // namespace hns
