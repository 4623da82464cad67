#pragma once
// The network's forward passes over training samples: the whole network, or the head
// on features cached once for a set (head-only stages, PE-N's frozen network A),
// and the mean losses over a pool or a stream.
#include <torch/torch.h>

#include <vector>

#include "distributed.hpp"
#include "hns/learn/model.hpp"
#include "hns/learn/samples.hpp"
#include "loss.hpp"
#include "methods.hpp"
#include "stream.hpp"

namespace hns {

// The stacks of some samples of a set as the network's input.
torch::Tensor gather_input(const SampleSet& set, const std::vector<size_t>& idx, const torch::Device& device,
                           bool channels_last);

// The head's inputs for every sample of a set, computed once with the frozen encoders.
torch::Tensor cache_features(PolicyNet& net, const SampleSet& set, const torch::Device& device, int batch,
                             bool channels_last, bool bf16 = false);

// PE-N's frozen network A on every sample, once: it is in eval mode and frozen, so
// its predictions are the same on every pass (a quarter of each step's work).
torch::Tensor cache_mate_predictions(PolicyNet& net, const SampleSet& set, const torch::Device& device, int batch,
                                     bool channels_last, bool bf16 = false);

// A forward pass over some samples of one set: full network, cached features, or
// (PE-N) the trained encoder beside network A's cached predictions.
struct Forward {
  PolicyNet net;
  const SampleSet* set = nullptr;
  torch::Tensor features;  // defined in head-only modes
  torch::Device device;
  bool channels_last = false;
  torch::Tensor mate_predictions;  // defined in PE-N's full stage
  bool bf16 = false;               // train.precision = bf16: the pass under CPU autocast, its output in fp32
  torch::Tensor operator()(const std::vector<size_t>& idx);
  // PE-N's kind, fine-tuned with train.finetune_team: the acting output and network
  // A's teammate predictions from one pass; the acting head reads them detached, so
  // only the teammates' loss trains A's head.
  std::pair<torch::Tensor, torch::Tensor> own_and_mates(const std::vector<size_t>& idx);
};

// The mean loss over a pool. In a distributed run each rank takes every W-th
// sample and the sums are all-reduced.
double mean_loss(Forward& f, const std::vector<size_t>& all, Target t, int batch, bool mask_padding,
                 ProcessGroup* group);

// The mean distance (m) between predicted and target positions, pair by pair, over a
// pool (the team targets: own, nearest teammate, ...; the teammates' for Mates),
// counting the real seekers' pairs only.
std::vector<double> slot_errors(Forward& f, const std::vector<size_t>& pool, Target t, int batch);

// slot_errors of a stage's epoch as one log line.
std::string slot_error_line(Forward& f, const std::vector<size_t>& pool, const StageDef& s, const TrainConfig& t,
                            int epoch);

// Sample indices 0..n-1: every sample of a streamed batch.
std::vector<size_t> all_of(const SampleSet& batch);

// The mean loss over a stream, in order.
double streamed_mean_loss(Forward& f, SampleStream& stream, Target t, int batch, bool mask_padding);

}  // namespace hns
