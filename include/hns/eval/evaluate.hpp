#pragma once
// Success rates over evaluation seeds, the paper's protocol (3 seeds x 150 episodes).
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "hns/config/config.hpp"
#include "hns/eval/collect.hpp"
#include "hns/policy/episode.hpp"
#include "hns/policy/seeker_policy.hpp"

namespace hns {

// What evaluation keeps of one finished episode.
struct EpisodeOutcome {
  int episode = 0;  // index within its seed
  bool success = false;
  double last_capture_s = -1.0;
  size_t human_steps = 0, seeker_steps = 0;
  // The seekers' collaboration (hns/policy/collaboration.hpp): the mean spread (m) and
  // close-in angle (deg); none with one seeker, no hider seen or no capture measured,
  // or in a file from before they were measured. The steps with a hider seen, and of
  // them those with two seekers within 3 m.
  std::optional<double> spread_m, close_in_deg;
  int seen_steps = 0, clustered_steps = 0;
};

// The seekers' collaboration over some episodes: each figure's mean over the episodes
// that have it, and the share of all their hider-seen steps that were clustered (none
// where no episode has it).
struct CollaborationSummary {
  std::optional<double> spread_m, close_in_deg, clustered_share;
};
CollaborationSummary summarise_collaboration(const std::vector<EpisodeOutcome>& outcomes);

struct SeedResult {
  int seed = 0;
  int episodes = 0;
  double success_rate = 0.0;         // fraction in [0, 1]
  double mean_last_capture_s = 0.0;  // over successful episodes; -1 if none
  double human_share = 0.0;          // human-controlled share of seeker-steps
  CollaborationSummary collaboration;
  std::vector<EpisodeOutcome> outcomes;  // in episode order
};

// One distinct policy of an evaluated team, as the eval JSON lists it: a learned
// one with its run's train.method, train.seed and a digest of its config.yaml (all
// absent for the heuristic, or where no config.yaml is found).
struct EvalPolicy {
  std::string name, run;  // its label, and its run folder or checkpoint as given ("heuristic")
  std::optional<std::string> method;
  std::optional<int> train_seed;
  std::optional<std::string> config_digest;  // 16 hex digits, FNV-1a 64 of config.yaml's bytes
  bool operator==(const EvalPolicy&) const = default;
};

struct EvalResult {
  Setting setting;
  std::string policy;
  std::string team;
  // What was evaluated, beyond the setting (format version 2; absent in version 1).
  std::optional<ActPrecision> precision;
  std::optional<int> first_seed, episodes_per_seed;
  std::optional<std::vector<EvalPolicy>> policies;
  std::vector<SeedResult> seeds;
  double success_mean = 0.0;  // over seeds
  double success_std = 0.0;   // population std over seeds (numpy's default)
  // The seekers' collaboration over every episode of every seed.
  CollaborationSummary collaboration;
  bool guided = false;
  Shard shard;  // a part of the evaluation (hns eval --shard), for hns merge
};

EpisodeOutcome outcome_of(const EpisodeRecord& record);

// One seed's rates from its episodes, and the mean and std over seeds.
SeedResult summarise_seed(int seed, const std::vector<EpisodeOutcome>& outcomes);
void summarise_seeds(EvalResult& result);

// Episode i of evaluation seed `seed` (the eval seed stream).
uint64_t eval_episode_seed(int seed, const Setting& setting, int i);

// Whether episode i of the k-th seed is in the shard (positions k * per_seed + i).
inline bool eval_shard_contains(const Shard& shard, int k, int per_seed, int i) {
  return shard.contains(static_cast<long>(k) * per_seed + i);
}

// Each finished episode, in seed then episode order (hns eval --save-rollouts).
using EpisodeSink = std::function<void(EpisodeRecord& record, int seed_k)>;

// How fast the learned seekers of an evaluation decided.
struct EvalStats {
  long decisions = 0;  // learned seeker decisions
  double seconds = 0;
};

// Evaluates `team` on cfg.eval.{setting, seeds, first_seed, episodes} through the
// episode runner; `make_decider` (may be empty) adds an operator or the oracle on
// top. `shard` plays only its part (hns eval --shard).
EvalResult evaluate(const Config& cfg, const TeamSpec& team, const DeciderFactory& make_decider = {},
                    const Shard& shard = {}, const EpisodeSink& keep = {}, EvalStats* stats = nullptr);

// The eval JSON (format "hns-eval", kEvalFormatVersion) and its one reader.
inline constexpr int kEvalFormatVersion = 2;
std::string to_json(const EvalResult& result, const std::string& config_yaml);

// An eval JSON file as read: its result (seed summaries as written, their outcomes
// empty), every listed episode with its seed, and the config it ran with. A file
// without format_version is version 1 (the metadata fields absent).
struct EvalReport {
  int format_version = 1;
  EvalResult result;
  std::vector<std::pair<int, EpisodeOutcome>> episodes;  // (seed, outcome), as listed
  std::string config_yaml;
};

struct EvalFormatError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// Throws EvalFormatError, one line naming the file, for an unreadable or malformed
// file or a format_version newer than this build's.
EvalReport read_eval_json(const std::string& path);

// The distinct policies of a team, in team order, with their runs' metadata.
std::vector<EvalPolicy> eval_policies(const TeamSpec& team);

// A human-readable table of one or more results.
std::string format_table(const std::vector<EvalResult>& results);
// One line of a result's collaboration figures.
std::string format_collaboration(const EvalResult& result);

}  // namespace hns
