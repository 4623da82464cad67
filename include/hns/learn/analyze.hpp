#pragma once
// `hns analyze targets`: how a policy's predicted targets compare with the labels,
// on the held-out episodes of a dataset (the run's own episode split).
//
// A low error alone does not make a seeker that closes in: the cosine with the
// seeker's own past motion shows a copycat (a policy that keeps going), the cosine
// with the true displacement one that follows the label.
#include <string>

#include "hns/config/config.hpp"

namespace hns {

struct TargetReport {
  long samples = 0;
  int episodes = 0;
  double error_m = 0;            // mean distance from the label's position, m
  double mse_per_coordinate = 0; // m^2, as training reports it
  double cos_true = 0;           // mean cosine of the predicted and true displacement
  double within_90deg = 0;       // share of predictions less than 90 deg off the true displacement
  double cos_past = 0;           // mean cosine of the prediction and the seeker's own last second of motion
  double cos_true_past = 0;      // the same for the labels (how often "keep going" is right)
};

// The policy's own horizon (IL: horizon_il, the others horizon_long) on the held-out
// episodes of `data` (train.val_fraction, train.seed as in hns train); all episodes
// when `all_episodes`.
TargetReport analyze_targets(const std::string& policy, const std::string& data, const Config& cfg, bool all_episodes);

}  // namespace hns
