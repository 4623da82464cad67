#pragma once
// The one episode runner: every team of seekers (heuristic, learned, mixed,
// guided) plays its episodes through run_episodes, for hns eval, collect (with or
// without --policy), eval --save-rollouts, the benches and the oracle.
//
// A team without learned seekers plays its episodes on cfg.run.jobs threads; one
// with learned seekers plays 128 of them in lockstep, so every learned seeker of a
// decision step is in one batched predict() per policy. Either way, each finished
// episode is handed to `done` in job order: outputs are the same bytes whatever
// the thread count or the order episodes end in.
#include <functional>
#include <vector>

#include "hns/config/config.hpp"
#include "hns/policy/episode.hpp"
#include "hns/policy/seeker_policy.hpp"

namespace hns {

// One episode to play: its seed and its index in the run.
struct EpisodeJob {
  uint64_t seed = 0;
  int index = 0;
};
using EpisodeDone = std::function<void(int job, EpisodeRecord& record)>;

// What an episode gets besides its team: a decider acting after the team's
// policies at every decision step (an operator, the oracle, the collector's
// perturbations; may be empty), and the rollout horizons it is labelled with.
struct EpisodeExtras {
  DeciderFactory decider;
  std::vector<int> rollout_horizons;
  // Asked before every decision step (may be empty): once it says yes, the episodes in
  // flight end where they are, marked truncated, and are handed on; jobs not yet
  // started are handed on as truncated records of no step (threads) or not at all
  // (lockstep).
  std::function<bool()> stop;
};

// Plays `jobs` of one setting; returns the learned seeker decisions made.
long run_episodes(const Config& cfg, const TeamSpec& team, const Setting& setting, const std::vector<EpisodeJob>& jobs,
                  const EpisodeExtras& extras, const EpisodeDone& done);

// A decider that drives, one episode at a time, the seekers a policy of `team`
// owns and that a human does not control at this step: guidance's teammates.
DeciderFactory policy_teammates(const Config& cfg, const TeamSpec& team);

}  // namespace hns
