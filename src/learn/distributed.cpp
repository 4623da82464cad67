#include "distributed.hpp"

#include <c10/util/Logging.h>

#include <chrono>

#ifdef HNS_WITH_GLOO
#include <torch/csrc/distributed/c10d/PrefixStore.hpp>
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>
#endif

namespace hns {

namespace {

// Per thread: tests run two ranks as two threads of one process.
thread_local ProcessGroup* g_batchnorm_group = nullptr;

}  // namespace

#ifdef HNS_WITH_GLOO

namespace {

std::string first_line(const std::string& text) {
  const auto end = text.find('\n');
  return end == std::string::npos ? text : text.substr(0, end);
}

bool is_loopback(const std::string& host) { return host == "localhost" || host.rfind("127.", 0) == 0; }

// c10d logs its retries and timeouts itself; hns reports a failure in one line.
void quiet_c10_logging() {
#ifdef C10_USE_GLOG
  FLAGS_minloglevel = std::max(FLAGS_minloglevel, 3);
#else
  FLAGS_caffe2_log_level = std::max(FLAGS_caffe2_log_level, 3);
#endif
}

}  // namespace

struct ProcessGroup::Impl {
  c10::intrusive_ptr<c10d::Store> store;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> group;
};

ProcessGroup::ProcessGroup(const DistSpec& spec)
    : rank_(spec.rank), size_(spec.world_size), impl_(std::make_unique<Impl>()) {
  const std::string where = "rank " + std::to_string(rank_) + "/" + std::to_string(size_) + " at " + spec.master_addr +
                            ":" + std::to_string(spec.master_port);
  if (size_ < 1 || rank_ < 0 || rank_ >= size_) throw TrainError(where + ": the rank must be in 0.." + std::to_string(size_ - 1));
  const auto timeout = std::chrono::milliseconds(static_cast<long>(spec.timeout_s * 1000));
  quiet_c10_logging();
  try {
    // Rank 0 hosts the store and waits for the others, as torchrun's rendezvous does.
    c10d::TCPStoreOptions options;
    options.port = static_cast<uint16_t>(spec.master_port);
    options.isServer = rank_ == 0 && !spec.external_store;
    options.numWorkers = size_;
    options.waitWorkers = true;
    options.timeout = timeout;
    impl_->store = c10::make_intrusive<c10d::TCPStore>(spec.master_addr, options);
    auto gloo = c10d::ProcessGroupGloo::Options::create(timeout);
    // Loopback runs bind to 127.0.0.1; others to this host's interface
    // (GLOO_SOCKET_IFNAME picks one, as in PyTorch).
    const char* interface = std::getenv("GLOO_SOCKET_IFNAME");
    gloo->devices.push_back(interface ? c10d::ProcessGroupGloo::createDeviceForInterface(interface)
                            : is_loopback(spec.master_addr) ? c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1")
                                                            : c10d::ProcessGroupGloo::createDefaultDevice());
    auto prefixed = c10::make_intrusive<c10d::PrefixStore>("hns", impl_->store);
    impl_->group = c10::make_intrusive<c10d::ProcessGroupGloo>(prefixed, rank_, size_, gloo);
  } catch (const std::exception& e) {
    throw TrainError(where + ": cannot join the process group (" + first_line(e.what()) +
                     "); are the other ranks started with the same --world-size and --master?");
  }
}

ProcessGroup::~ProcessGroup() = default;

// Any failure of a collective (a rank that died, a timeout) ends this rank with one line.
template <class Op> void ProcessGroup::run(const char* what, Op&& op) {
  const auto t0 = std::chrono::steady_clock::now();
  try {
    op()->wait();
  } catch (const std::exception& e) {
    throw TrainError("rank " + std::to_string(rank_) + ": " + what + " failed (" + first_line(e.what()) +
                     "): another rank stopped or the network failed");
  }
  comm_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void ProcessGroup::allreduce_sum(torch::Tensor& t) {
  // Gloo reduces host tensors: CUDA ones go through host memory.
  torch::Tensor host = t.is_cuda() ? t.to(torch::kCPU) : t.contiguous();
  std::vector<torch::Tensor> tensors{host};
  run("allreduce", [&] { return impl_->group->allreduce(tensors); });
  if (t.is_cuda() || !host.is_same(t)) t.copy_(host);
}

void ProcessGroup::broadcast(torch::Tensor& t, int root) {
  torch::Tensor host = t.is_cuda() ? t.to(torch::kCPU) : t.contiguous();
  std::vector<torch::Tensor> tensors{host};
  c10d::BroadcastOptions options;
  options.rootRank = root;
  run("broadcast", [&] { return impl_->group->broadcast(tensors, options); });
  if (t.is_cuda() || !host.is_same(t)) t.copy_(host);
}

void ProcessGroup::barrier() {
  run("barrier", [&] { return impl_->group->barrier(); });
}

#else

struct ProcessGroup::Impl {};

ProcessGroup::ProcessGroup(const DistSpec& spec) : rank_(spec.rank), size_(spec.world_size) {
  throw TrainError("--world-size " + std::to_string(size_) +
                   ": this build has no c10d/Gloo (install libgloo-dev and rebuild, or use a LibTorch with distributed)");
}
ProcessGroup::~ProcessGroup() = default;
void ProcessGroup::allreduce_sum(torch::Tensor&) {}
void ProcessGroup::broadcast(torch::Tensor&, int) {}
void ProcessGroup::barrier() {}

#endif

ProcessGroup* batchnorm_group() { return g_batchnorm_group; }
BatchNormGroupScope::BatchNormGroupScope(ProcessGroup* group) { g_batchnorm_group = group; }
BatchNormGroupScope::~BatchNormGroupScope() { g_batchnorm_group = nullptr; }

void broadcast_module(ProcessGroup& group, torch::nn::Module& module, int root) {
  torch::NoGradGuard no_grad;
  for (auto& p : module.parameters()) group.broadcast(p, root);
  for (auto& b : module.buffers()) group.broadcast(b, root);
}

void broadcast_adam_state(ProcessGroup& group, torch::optim::Adam& optimizer, const std::vector<torch::Tensor>& params,
                          int root) {
  auto& state = optimizer.state();
  for (const auto& p : params) {
    const std::string key = c10::guts::to_string(p.unsafeGetTensorImpl());
    // Whether the root has a state for this parameter, and its step count.
    auto it = state.find(key);
    auto* adam = it == state.end() ? nullptr : static_cast<torch::optim::AdamParamState*>(it->second.get());
    torch::Tensor header = torch::tensor({adam ? 1L : 0L, adam ? adam->step() : 0L}, torch::kInt64);
    group.broadcast(header, root);
    if (header[0].item<int64_t>() == 0) {
      state.erase(key);
      continue;
    }
    if (!adam) {
      auto fresh = std::make_unique<torch::optim::AdamParamState>();
      fresh->exp_avg(torch::zeros_like(p));
      fresh->exp_avg_sq(torch::zeros_like(p));
      adam = fresh.get();
      state[key] = std::move(fresh);
    }
    adam->step(header[1].item<int64_t>());
    torch::Tensor avg = adam->exp_avg(), avg_sq = adam->exp_avg_sq();
    group.broadcast(avg, root);
    group.broadcast(avg_sq, root);
  }
}

namespace {

// y = (x - mean) * invstd * weight + bias with the global mean and invstd; the
// backward pass all-reduces the two per-channel sums the input gradient needs.
struct SyncBatchNormFunction : torch::autograd::Function<SyncBatchNormFunction> {
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, torch::Tensor x, torch::Tensor weight,
                               torch::Tensor bias, torch::Tensor mean, torch::Tensor invstd, double count,
                               ProcessGroup* group) {
    ctx->save_for_backward({x, weight, mean, invstd});
    ctx->saved_data["count"] = count;
    ctx->saved_data["group"] = reinterpret_cast<int64_t>(group);
    const torch::Tensor xhat = (x - mean.view({1, -1, 1, 1})) * invstd.view({1, -1, 1, 1});
    return xhat * weight.view({1, -1, 1, 1}) + bias.view({1, -1, 1, 1});
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const auto saved = ctx->get_saved_variables();
    const torch::Tensor &x = saved[0], &weight = saved[1], &mean = saved[2], &invstd = saved[3];
    const double count = ctx->saved_data["count"].toDouble();
    auto* group = reinterpret_cast<ProcessGroup*>(ctx->saved_data["group"].toInt());
    const torch::Tensor dy = grads[0];
    const torch::Tensor xhat = (x - mean.view({1, -1, 1, 1})) * invstd.view({1, -1, 1, 1});
    const torch::Tensor sum_dy = dy.sum({0, 2, 3}), sum_dy_xhat = (dy * xhat).sum({0, 2, 3});
    torch::Tensor sums = torch::cat({sum_dy, sum_dy_xhat});
    group->allreduce_sum(sums);
    const int64_t c = sum_dy.size(0);
    const torch::Tensor mean_dy = (sums.slice(0, 0, c) / count).view({1, -1, 1, 1});
    const torch::Tensor mean_dy_xhat = (sums.slice(0, c, 2 * c) / count).view({1, -1, 1, 1});
    const torch::Tensor dx = (weight * invstd).view({1, -1, 1, 1}) * (dy - mean_dy - xhat * mean_dy_xhat);
    // The weight and bias gradients are this rank's part: the gradient all-reduce sums them.
    return {dx, sum_dy_xhat, sum_dy, torch::Tensor(), torch::Tensor(), torch::Tensor(), torch::Tensor()};
  }
};

}  // namespace

torch::Tensor sync_batch_norm(ProcessGroup& group, SyncBatchNorm2dImpl& bn, const torch::Tensor& x) {
  const int64_t channels = x.size(1);
  torch::Tensor mean, var, invstd;
  double count = 0;
  {
    // Two passes over the global batch: the mean, then the variance about it.
    torch::NoGradGuard no_grad;
    torch::Tensor sums = torch::cat({x.sum({0, 2, 3}), torch::full({1}, double(x.numel() / std::max<int64_t>(1, channels)), x.options())});
    group.allreduce_sum(sums);
    count = sums[channels].item<double>();
    mean = sums.slice(0, 0, channels) / count;
    torch::Tensor squares = (x - mean.view({1, -1, 1, 1})).square().sum({0, 2, 3});
    group.allreduce_sum(squares);
    var = squares / count;
    invstd = (var + bn.eps).rsqrt();
    // The running averages, as BatchNorm2d keeps them (unbiased variance).
    bn.num_batches_tracked += 1;
    const double factor = bn.momentum ? *bn.momentum : 1.0 / bn.num_batches_tracked.item<double>();
    bn.running_mean.mul_(1 - factor).add_(mean, factor);
    bn.running_var.mul_(1 - factor).add_(var * (count / std::max(1.0, count - 1)), factor);
  }
  return SyncBatchNormFunction::apply(x, bn.weight, bn.bias, mean, invstd, count, &group);
}

std::vector<size_t> rank_slice(const std::vector<size_t>& batch, int rank, int size) {
  const size_t n = batch.size(), base = n / size, extra = n % size;
  const size_t begin = rank * base + std::min<size_t>(rank, extra);
  const size_t count = base + (static_cast<size_t>(rank) < extra ? 1 : 0);
  return {batch.begin() + begin, batch.begin() + begin + count};
}

}  // namespace hns
