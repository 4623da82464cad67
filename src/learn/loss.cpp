#include "loss.hpp"

#include <algorithm>
#include <cstring>

namespace hns {

int target_dim(Target t) { return t == Target::Team ? 8 : t == Target::Mates ? 6 : 2; }

const float* target_ptr(const SampleTargets& s, Target t) {
  switch (t) {
    case Target::OwnIl: return s.own_il;
    case Target::OwnLong: return s.own_long;
    case Target::Team: return s.team;
    case Target::Mates: return s.mates;
  }
  return s.own_long;
}

torch::Tensor gather_targets(const SampleSet& set, const std::vector<size_t>& idx, Target t) {
  const int dim = target_dim(t);
  torch::Tensor out = torch::empty({static_cast<int64_t>(idx.size()), dim});
  float* p = out.data_ptr<float>();
  for (size_t i = 0; i < idx.size(); ++i) std::memcpy(p + i * dim, target_ptr(set.targets[idx[i]], t), dim * sizeof(float));
  return out;
}

SquaredError squared_error(const torch::Tensor& pred, const SampleSet& set, const std::vector<size_t>& idx, Target t,
                           bool mask_padding, double own_weight) {
  const torch::Tensor target = gather_targets(set, idx, t).to(pred.device());
  const int dim = target_dim(t);
  const bool weighted = t == Target::Team && own_weight != 1.0;
  if (!weighted && (!mask_padding || (t != Target::Team && t != Target::Mates)))
    return {torch::mse_loss(pred, target, torch::Reduction::Sum), double(idx.size() * dim)};
  // One weight per value: 1 where its pair is a real seeker (the teammate
  // variant starts at pair 1, the team's second seeker).
  torch::Tensor weight = torch::empty({static_cast<int64_t>(idx.size()), dim});
  float* w = weight.data_ptr<float>();
  const int first_pair = t == Target::Team ? 0 : 1;
  double count = 0;
  for (size_t i = 0; i < idx.size(); ++i)
    for (int j = 0; j < dim; ++j) {
      const float present = mask_padding ? float(set.targets[idx[i]].present[first_pair + j / 2]) : 1.f;
      const float scale = weighted && j < 2 ? float(own_weight) : 1.f;
      w[i * dim + j] = present * scale;
      count += present * scale;
    }
  weight = weight.to(pred.device());
  return {(weight * (pred - target).square()).sum(), count};
}

torch::Tensor mean_squared_error(const torch::Tensor& pred, const SampleSet& set, const std::vector<size_t>& idx,
                                 Target t, bool mask_padding, double own_weight) {
  const SquaredError e = squared_error(pred, set, idx, t, mask_padding, own_weight);
  return e.sum / std::max(1.0, e.count);
}

}  // namespace hns
