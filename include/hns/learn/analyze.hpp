#pragma once
// `hns analyze targets`: how a policy's predicted targets compare with the labels,
// on the held-out episodes of a dataset (the run's own episode split).
//
// A low error alone does not make a seeker that closes in: the cosine with the
// seeker's own past motion shows a copycat (a policy that keeps going), the cosine
// with the true displacement one that follows the label.
#include <string>
#include <vector>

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

// `hns analyze guidance`: does the operator's guidance reach the policy? On the
// human-controlled steps of guided episodes held out from fine-tuning (a D_human
// recorded with another guide.seed), the same policy before and after its
// fine-tuning stage:
// - the head's error: the predicted position against where the guided seeker went
//   (the own_long label fine-tuning trains on);
// - agreement: how often the policy's move points within 45 deg of the operator's
//   move (from the seeker to the waypoint it clicked).
// The labels' own agreement with the clicks says whether the data carries the
// operator's intent at all (the navigator detours round obstacles).
struct GuidanceSide {
  double error_m = 0;       // mean distance from the label's position, m
  double within_45deg = 0;  // share of moves within 45 deg of the operator's move
  double cos_operator = 0;  // mean cosine of the move and the operator's move
  std::vector<double> step_agrees, step_error_m;  // per step, for the paired change
};
// After minus before on the same steps: the mean change with its 95% half-width. Steps of
// one episode are not independent draws, so the interval is clustered by episode (the
// episodes are the pairs' independent units; a step-level interval would be too narrow).
struct PairedChange {
  double mean = 0, ci95 = 0;
  int clusters = 0;
};
PairedChange paired_change(const std::vector<double>& before, const std::vector<double>& after,
                           const std::vector<int>& cluster);
// Where fine-tuning stops (with `fit`, the D_human the policy was fine-tuned on, selected
// and split as hns train does: its training episodes):
// - fit or generalisation: the same measures on the fine-tuning samples themselves,
//   and, with `course` (a run trained with train.keep_epochs), after every epoch;
// - do the features carry the operator's move: a linear probe (ridge regression) from
//   the frozen encoder's features (the `before` policy's) to the unit direction of the
//   operator's move, fitted on the fine-tuning set's human-controlled steps, scored
//   on both (single-encoder policies: IL, IL-Long, PE-T).
struct GuidanceEpoch {
  int epoch = 0;
  GuidanceSide fit, held_out;
};
struct GuidanceProbe {
  int features = 0;
  double fit_within_45deg = 0, held_out_within_45deg = 0;
};
struct GuidanceRequest {
  std::string before, after;
  std::vector<std::string> held_out;  // guided episodes held out from fine-tuning
  std::vector<std::string> fit;       // the fine-tuning D_human (optional)
  std::string course;                 // the fine-tuned run, with epoch checkpoints (optional)
};
struct GuidanceReport {
  int episodes = 0;
  long steps = 0, human_samples = 0;  // seeker-steps in all, and human-controlled ones
  GuidanceSide before, after;
  PairedChange agreement_change, error_change;  // held-out, after minus before
  double label_within_45deg = 0;  // the labels' moves within 45 deg of the operator's
  long fit_samples = 0;           // human-controlled steps of the fine-tuning set (0: no fit given)
  GuidanceSide fit_before, fit_after;
  GuidanceProbe probe;
  std::vector<GuidanceEpoch> course;
};
GuidanceReport analyze_guidance(const GuidanceRequest& request, const Config& cfg);

}  // namespace hns
