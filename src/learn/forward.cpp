#include "forward.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <numeric>

#include "hns/util/progress.hpp"
#include "autocast.hpp"

namespace hns {

torch::Tensor gather_input(const SampleSet& set, const std::vector<size_t>& idx, const torch::Device& device,
                           bool channels_last) {
  std::vector<const uint8_t*> stacks(idx.size());
  for (size_t i = 0; i < idx.size(); ++i) stacks[i] = set.stack(idx[i]);
  return to_input(stacks, set.frames * 4, set.size, device, channels_last);
}

// `compute` (a frozen part of the network) for every sample of a set, once, in
// eval mode and in batches (in the stage's arithmetic; kept in fp32).
namespace {

template <class Compute>
torch::Tensor cache_per_sample(PolicyNet& net, const SampleSet& set, const torch::Device& device, int batch,
                               bool channels_last, bool bf16, const char* what, Compute compute) {
  torch::NoGradGuard no_grad;
  net->eval();
  std::vector<torch::Tensor> parts;
  Progress progress(what, static_cast<long>(set.size_n()), "samples");
  for (size_t start = 0; start < set.size_n(); start += batch) {
    std::vector<size_t> idx;
    for (size_t i = start; i < std::min(set.size_n(), start + batch); ++i) idx.push_back(i);
    const torch::Tensor x = gather_input(set, idx, device, channels_last);
    const TrainAutocast autocast(bf16);
    parts.push_back(as_fp32(compute(x)));
    progress.tick(static_cast<long>(idx.size()));
  }
  return torch::cat(parts, 0);
}

}  // namespace

torch::Tensor cache_features(PolicyNet& net, const SampleSet& set, const torch::Device& device, int batch,
                             bool channels_last, bool bf16) {
  return cache_per_sample(net, set, device, batch, channels_last, bf16, "encode features",
                          [&](const torch::Tensor& x) { return net->features(x); });
}

torch::Tensor cache_mate_predictions(PolicyNet& net, const SampleSet& set, const torch::Device& device, int batch,
                                     bool channels_last, bool bf16) {
  return cache_per_sample(net, set, device, batch, channels_last, bf16, "network A",
                          [&](const torch::Tensor& x) { return net->mate_predictions(x); });
}

namespace {

torch::Tensor rows_of(const torch::Tensor& cache, const std::vector<size_t>& idx, const torch::Device& device) {
  const torch::Tensor rows = torch::tensor(std::vector<int64_t>(idx.begin(), idx.end()), torch::kInt64);
  return cache.index_select(0, rows.to(device));
}

}  // namespace

torch::Tensor Forward::operator()(const std::vector<size_t>& idx) {
  if (features.defined()) {
    const TrainAutocast autocast(bf16);
    return as_fp32(net->head_forward(rows_of(features, idx, device)));
  }
  const torch::Tensor x = gather_input(*set, idx, device, channels_last);
  const TrainAutocast autocast(bf16);
  if (mate_predictions.defined())
    return as_fp32(net->head_forward(net->features_given(x, rows_of(mate_predictions, idx, device))));
  return as_fp32(net->forward(x));
}

std::pair<torch::Tensor, torch::Tensor> Forward::own_and_mates(const std::vector<size_t>& idx) {
  const torch::Tensor x = gather_input(*set, idx, device, channels_last);
  const TrainAutocast autocast(bf16);
  const torch::Tensor mates = net->mates_head(net->mates_encoder(x));
  const torch::Tensor own = net->head_forward(net->features_given(x, mates.detach()));
  return {as_fp32(own), as_fp32(mates)};
}

double mean_loss(Forward& f, const std::vector<size_t>& all, Target t, int batch, bool mask_padding,
                 ProcessGroup* group) {
  if (all.empty()) return std::nan("");
  std::vector<size_t> mine;
  if (group)
    for (size_t i = group->rank(); i < all.size(); i += group->size()) mine.push_back(all[i]);
  const std::vector<size_t>& pool = group ? mine : all;
  torch::NoGradGuard no_grad;
  f.net->eval();
  double sum = 0, count = 0;
  for (size_t s = 0; s < pool.size(); s += batch) {
    std::vector<size_t> idx(pool.begin() + s, pool.begin() + std::min(pool.size(), s + batch));
    const SquaredError e = squared_error(f(idx), *f.set, idx, t, mask_padding);
    sum += e.sum.item<double>();
    count += e.count;
  }
  if (group) {
    torch::Tensor sums = torch::tensor({sum, count}, torch::kFloat64);
    group->allreduce_sum(sums);
    sum = sums[0].item<double>();
    count = sums[1].item<double>();
  }
  return sum / std::max(1.0, count);
}

std::vector<double> slot_errors(Forward& f, const std::vector<size_t>& pool, Target t, int batch) {
  const int pairs = target_dim(t) / 2, first_pair = t == Target::Mates ? 1 : 0;
  std::vector<double> sums(pairs, 0.0), counts(pairs, 0.0);
  torch::NoGradGuard no_grad;
  f.net->eval();
  for (size_t s = 0; s < pool.size(); s += batch) {
    const std::vector<size_t> idx(pool.begin() + s, pool.begin() + std::min(pool.size(), s + batch));
    const torch::Tensor gap = (f(idx).to(torch::kCPU) - gather_targets(*f.set, idx, t)).view({-1, pairs, 2});
    const torch::Tensor dist = gap.norm(2, 2).contiguous();
    const float* d = dist.data_ptr<float>();
    for (size_t i = 0; i < idx.size(); ++i)
      for (int j = 0; j < pairs; ++j)
        if (f.set->targets[idx[i]].present[first_pair + j]) sums[j] += d[i * pairs + j], counts[j] += 1;
  }
  for (int j = 0; j < pairs; ++j) sums[j] = counts[j] > 0 ? sums[j] / counts[j] : std::nan("");
  return sums;
}

std::string slot_error_line(Forward& f, const std::vector<size_t>& pool, const StageDef& s, const TrainConfig& t,
                            int epoch) {
  static const char* names[] = {"own", "teammate 1", "teammate 2", "teammate 3"};
  const std::vector<double> errors = slot_errors(f, pool, s.target, t.batch);
  std::string line = "stage " + s.name + " epoch " + std::to_string(epoch) +
                     " validation error by slot (" + (t.targets == Targets::Direction ? "unit vectors" : "m") +
                     ", train.team_frame=" + choice_name(t.team_frame) + "):";
  const size_t first = s.target == Target::Mates ? 1 : 0;
  char part[48];
  for (size_t j = 0; j < errors.size(); ++j) {
    std::snprintf(part, sizeof part, " %s %.2f", names[first + j], errors[j]);
    line += part;
  }
  return line;
}

std::vector<size_t> all_of(const SampleSet& batch) {
  std::vector<size_t> idx(batch.size_n());
  std::iota(idx.begin(), idx.end(), 0);
  return idx;
}

double streamed_mean_loss(Forward& f, SampleStream& stream, Target t, int batch, bool mask_padding) {
  if (stream.samples() == 0) return std::nan("");
  torch::NoGradGuard no_grad;
  f.net->eval();
  double sum = 0, count = 0;
  stream.for_each_batch(0, false, batch, [&](const SampleSet& b) {
    f.set = &b;
    const std::vector<size_t> idx = all_of(b);
    const SquaredError e = squared_error(f(idx), b, idx, t, mask_padding);
    sum += e.sum.item<double>();
    count += e.count;
    return true;
  });
  return sum / std::max(1.0, count);
}

}  // namespace hns
