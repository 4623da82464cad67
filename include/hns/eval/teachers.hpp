#pragma once
// Deciders that teach rather than play: random heading perturbations during
// collection (collect.perturb_*), and the rollout oracle that drives the
// learned-control path with the heuristic team's own future (hns eval --oracle).
#include <vector>

#include "hns/config/config.hpp"
#include "hns/policy/episode.hpp"
#include "hns/sim/rng.hpp"

namespace hns {

// Now and then a seeker under its own heuristic takes a random heading for
// perturb_steps decision steps (controller Perturbed); then its heuristic resumes.
// Seeded by the episode: the same episode is perturbed the same way.
class Perturber : public Decider {
 public:
  Perturber(const CollectConfig& cfg, uint64_t episode_seed, int seekers);
  void decide(Episode& episode) override;

 private:
  CollectConfig cfg_;
  Rng rng_;
  std::vector<int> steps_left_;
  std::vector<double> heading_;
};
DeciderFactory perturber_factory(const CollectConfig& cfg);

// Every seeker is commanded, as a learned policy would be (controller Learned), to
// where the heuristic team would put it `horizon` decision steps from now.
class RolloutOracle : public Decider {
 public:
  explicit RolloutOracle(int horizon) : horizon_(horizon) {}
  void decide(Episode& episode) override;

 private:
  int horizon_;
};
// "rollout:K" -> an oracle factory; throws std::invalid_argument otherwise.
DeciderFactory oracle_factory(const std::string& spec);

}  // namespace hns
