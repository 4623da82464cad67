#pragma once
// Training targets as tensors, and the MSE losses over them (learning.md), with
// the option of leaving padded team pairs out (train.mask_padding).
#include <torch/torch.h>

#include <vector>

#include "hns/learn/samples.hpp"

namespace hns {

// Which of a sample's targets a stage learns.
enum class Target { OwnIl, OwnLong, Team, Mates };

int target_dim(Target t);
const float* target_ptr(const SampleTargets& s, Target t);

// The targets of samples idx of a set: float [idx.size(), target_dim(t)].
torch::Tensor gather_targets(const SampleSet& set, const std::vector<size_t>& idx, Target t);

// Summed squared errors of a batch and how many values they cover. With
// mask_padding, the padded pairs of team and teammate targets count for nothing.
struct SquaredError {
  torch::Tensor sum;
  double count = 0;
};
// own_weight scales the own pair of team targets (train.team_own_weight): with
// relative targets the teammates' offsets (tens of metres) otherwise drown it.
SquaredError squared_error(const torch::Tensor& pred, const SampleSet& set, const std::vector<size_t>& idx, Target t,
                           bool mask_padding, double own_weight = 1.0);
// The mean over the values that count.
torch::Tensor mean_squared_error(const torch::Tensor& pred, const SampleSet& set, const std::vector<size_t>& idx,
                                 Target t, bool mask_padding, double own_weight = 1.0);

}  // namespace hns
