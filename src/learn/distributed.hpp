#pragma once
// Data-parallel training on PyTorch's own engine, c10d: a TCPStore for the
// rendezvous and ProcessGroupGloo for the collectives (CUDA tensors are staged
// through host memory; NCCL is not wired, it cannot be tested here).
#include <torch/torch.h>

#include <memory>
#include <vector>

#include "hns/learn/model.hpp"
#include "hns/learn/train.hpp"

namespace hns {

class ProcessGroup {
 public:
  // Connects to the group (rank 0 hosts the store); throws TrainError when the
  // other ranks do not arrive within spec.timeout_s.
  explicit ProcessGroup(const DistSpec& spec);
  ~ProcessGroup();
  int rank() const { return rank_; }
  int size() const { return size_; }

  // In place, summed over the ranks; every rank gets the same bits.
  void allreduce_sum(torch::Tensor& t);
  void broadcast(torch::Tensor& t, int root = 0);
  void barrier();
  // Seconds spent inside collectives, since construction.
  double comm_seconds() const { return comm_seconds_; }

 private:
  template <class Op> void run(const char* what, Op&& op);
  struct Impl;  // the c10d store and Gloo group
  int rank_ = 0, size_ = 1;
  double comm_seconds_ = 0;
  std::unique_ptr<Impl> impl_;
};

// The group that SyncBatchNorm layers reduce their statistics over while set
// (nullptr: plain BatchNorm). Set for the length of a distributed training run.
ProcessGroup* batchnorm_group();
class BatchNormGroupScope {
 public:
  explicit BatchNormGroupScope(ProcessGroup* group);
  ~BatchNormGroupScope();
};

// Every parameter and buffer of `module`, as rank `root` has them.
void broadcast_module(ProcessGroup& group, torch::nn::Module& module, int root = 0);
// The Adam state of `params` (moments and step), as rank `root` has it.
void broadcast_adam_state(ProcessGroup& group, torch::optim::Adam& optimizer, const std::vector<torch::Tensor>& params,
                          int root = 0);

// Batch normalisation in training mode over the global batch of every rank
// (the statistics and their gradients all-reduced), with the running averages
// updated as torch::nn::BatchNorm2d does: W ranks with batch B/W normalise as one
// process with batch B.
torch::Tensor sync_batch_norm(ProcessGroup& group, SyncBatchNorm2dImpl& bn, const torch::Tensor& x);

// This rank's contiguous part of a global batch (sizes differ by at most one;
// a part may be empty when the batch is smaller than the group).
std::vector<size_t> rank_slice(const std::vector<size_t>& batch, int rank, int size);

}  // namespace hns
