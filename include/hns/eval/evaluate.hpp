#pragma once
// Success rates over evaluation seeds, the paper's protocol (3 seeds x 150 episodes).
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hns/config/config.hpp"
#include "hns/eval/episode.hpp"

namespace hns {

// Gives seekers waypoints at each decision step (a learned policy, an operator).
class Decider {
 public:
  virtual ~Decider() = default;
  virtual void decide(Episode& episode) = 0;
};
// Makes the decider of one episode (nullptr: the heuristic team alone).
using DeciderFactory = std::function<std::unique_ptr<Decider>(Episode&)>;

struct SeedResult {
  int seed = 0;
  int episodes = 0;
  double success_rate = 0.0;         // fraction in [0, 1]
  double mean_last_capture_s = 0.0;  // over successful episodes; -1 if none
  double human_share = 0.0;          // human-controlled share of seeker-steps
};

struct EvalResult {
  Setting setting;
  std::string policy;
  std::string team;
  std::vector<SeedResult> seeds;
  double success_mean = 0.0;  // over seeds
  double success_std = 0.0;   // population std over seeds (numpy's default)
  bool guided = false;
};

// Runs one episode with an optional decider.
EpisodeRecord run_episode(const SimConfig& cfg, Setting setting, uint64_t seed, int index, Decider* decider);

// Evaluates cfg.eval.{setting, seeds, first_seed, episodes} with `jobs` threads.
EvalResult evaluate(const Config& cfg, const DeciderFactory& make_decider, const std::string& policy_name);

std::string to_json(const EvalResult& result, const std::string& config_yaml);
// A human-readable table of one or more results.
std::string format_table(const std::vector<EvalResult>& results);

// Fraction of seeker-steps under human control in a record.
double human_share(const EpisodeRecord& record);

}  // namespace hns
