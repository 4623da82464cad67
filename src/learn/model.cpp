#include "hns/learn/model.hpp"

#include <ATen/Parallel.h>

#include <malloc.h>

#include <array>
#include <cstring>

#include "distributed.hpp"
#include "hns/util/parallel.hpp"

namespace hns {

namespace nn = torch::nn;

SyncBatchNorm2dImpl::SyncBatchNorm2dImpl(int64_t features) {
  weight = register_parameter("weight", torch::ones({features}));
  bias = register_parameter("bias", torch::zeros({features}));
  running_mean = register_buffer("running_mean", torch::zeros({features}));
  running_var = register_buffer("running_var", torch::ones({features}));
  num_batches_tracked = register_buffer("num_batches_tracked", torch::tensor(0, torch::kLong));
}

void SyncBatchNorm2dImpl::reset_running_stats() {
  running_mean.zero_();
  running_var.fill_(1);
  num_batches_tracked.zero_();
}

// As BatchNorm2d's forward, unless a distributed run is training.
torch::Tensor SyncBatchNorm2dImpl::forward(const torch::Tensor& x) {
  if (ProcessGroup* group = batchnorm_group(); group && is_training()) return sync_batch_norm(*group, *this, x);
  double factor = momentum.value_or(0.0);
  if (is_training()) {
    num_batches_tracked += 1;
    if (!momentum) factor = 1.0 / num_batches_tracked.item<double>();
  }
  return torch::batch_norm(x, weight, bias, running_mean, running_var, is_training(), factor, eps,
                           at::globalContext().userEnabledCuDNN());
}

BasicBlockImpl::BasicBlockImpl(int in, int out, int stride) {
  conv1 = register_module("conv1", nn::Conv2d(nn::Conv2dOptions(in, out, 3).stride(stride).padding(1).bias(false)));
  bn1 = register_module("bn1", SyncBatchNorm2d(out));
  conv2 = register_module("conv2", nn::Conv2d(nn::Conv2dOptions(out, out, 3).stride(1).padding(1).bias(false)));
  bn2 = register_module("bn2", SyncBatchNorm2d(out));
  if (stride != 1 || in != out) {
    downsample = register_module(
        "downsample",
        nn::Sequential(nn::Conv2d(nn::Conv2dOptions(in, out, 1).stride(stride).bias(false)), SyncBatchNorm2d(out)));
  }
}

torch::Tensor BasicBlockImpl::forward(const torch::Tensor& x) {
  torch::Tensor y = torch::relu(bn1(conv1(x)));
  y = bn2(conv2(y));
  return torch::relu(y + (downsample ? downsample->forward(x) : x));
}

namespace {
nn::Sequential stage(int in, int out, int stride) { return nn::Sequential(BasicBlock(in, out, stride), BasicBlock(out, out, 1)); }
}  // namespace

EncoderImpl::EncoderImpl(int in_channels) {
  conv1 = register_module("conv1", nn::Conv2d(nn::Conv2dOptions(in_channels, 64, 7).stride(2).padding(3).bias(false)));
  bn1 = register_module("bn1", SyncBatchNorm2d(64));
  layer1 = register_module("layer1", stage(64, 64, 1));
  layer2 = register_module("layer2", stage(64, 128, 2));
  layer3 = register_module("layer3", stage(128, 256, 2));
  layer4 = register_module("layer4", stage(256, 512, 2));
  // He initialisation as torchvision does.
  for (auto& m : modules(false))
    if (auto* conv = m->as<nn::Conv2d>()) nn::init::kaiming_normal_(conv->weight, 0.0, torch::kFanOut, torch::kReLU);
}

torch::Tensor EncoderImpl::forward(const torch::Tensor& x) {
  torch::Tensor y = torch::relu(bn1(conv1(x)));
  y = torch::max_pool2d(y, 3, 2, 1);
  y = layer4->forward(layer3->forward(layer2->forward(layer1->forward(y))));
  return torch::adaptive_avg_pool2d(y, {1, 1}).flatten(1);
}

HeadImpl::HeadImpl(int in, int out) {
  fc1 = register_module("fc1", nn::Linear(in, 256));
  fc2 = register_module("fc2", nn::Linear(256, 128));
  fc3 = register_module("fc3", nn::Linear(128, out));
}

torch::Tensor HeadImpl::forward(const torch::Tensor& x) { return fc3(torch::relu(fc2(torch::relu(fc1(x))))); }

PeNHeadImpl::PeNHeadImpl() {
  pred = register_module("pred", nn::Linear(6, 128));
  feat = register_module("feat", nn::Linear(512, 128));
  fc1 = register_module("fc1", nn::Linear(256, 128));
  fc2 = register_module("fc2", nn::Linear(128, 2));
}

torch::Tensor PeNHeadImpl::forward(const torch::Tensor& features, const torch::Tensor& predictions) {
  const torch::Tensor joined = torch::relu(torch::cat({feat(features), pred(predictions)}, 1));
  return fc2(torch::relu(fc1(joined)));
}

PolicyNetImpl::PolicyNetImpl(NetKind k, int in_channels, int out) : kind(k), outputs(out) {
  encoder = register_module("encoder", Encoder(in_channels));
  switch (kind) {
    case NetKind::Single:
      head = register_module("head", Head(512, outputs));
      break;
    case NetKind::PeN:
      mates_encoder = register_module("mates_encoder", Encoder(in_channels));
      mates_head = register_module("mates_head", Head(512, 6));
      pen_head = register_module("pen_head", PeNHead());
      break;
    case NetKind::PeH:
      mates_encoder = register_module("mates_encoder", Encoder(in_channels));
      head = register_module("head", Head(1024, outputs));
      break;
  }
}

torch::Tensor PolicyNetImpl::features(const torch::Tensor& x) {
  switch (kind) {
    case NetKind::Single:
      return encoder(x);
    case NetKind::PeN: {
      torch::Tensor predictions;
      {
        // Network A is frozen: its predictions are inputs, not something to train.
        torch::NoGradGuard no_grad;
        predictions = mates_head(mates_encoder(x));
      }
      return torch::cat({encoder(x), predictions}, 1);
    }
    case NetKind::PeH:
      return torch::cat({encoder(x), mates_encoder(x)}, 1);
  }
  return {};
}

torch::Tensor PolicyNetImpl::head_forward(const torch::Tensor& f) {
  if (kind == NetKind::PeN) return pen_head(f.slice(1, 0, 512), f.slice(1, 512, 518));
  return head(f);
}

torch::Tensor PolicyNetImpl::forward(const torch::Tensor& x) { return head_forward(features(x)); }

std::vector<torch::Tensor> PolicyNetImpl::head_parameters() {
  return kind == NetKind::PeN ? pen_head->parameters() : head->parameters();
}

void PolicyNetImpl::freeze_encoders() {
  for (auto& p : encoder->parameters()) p.set_requires_grad(false);
  if (mates_encoder)
    for (auto& p : mates_encoder->parameters()) p.set_requires_grad(false);
  if (mates_head)
    for (auto& p : mates_head->parameters()) p.set_requires_grad(false);
}

void to_channels_last(torch::nn::Module& module) {
  torch::NoGradGuard no_grad;
  for (auto& p : module.parameters(true))
    if (p.dim() == 4) p.set_data(p.data().contiguous(torch::MemoryFormat::ChannelsLast));
}

namespace {

// glibc hands every allocation above its (adaptive) mmap threshold to mmap and
// unmaps it on free, so each training step page-faults its large activations and
// gradients in afresh (a trap and a zeroed page per 4 KiB; costly on a virtual
// machine). With the threshold at its 32 MiB maximum and the heap trimmed only
// past 1 GiB free, a step reuses the memory the previous one freed: the network
// step ran ~1.35x faster here (bench train, 40 x 40, batch 128), the gain
// tcmalloc gave, without another allocator in the process.
void keep_freed_memory() {
  static const bool once = [] {
#ifdef __GLIBC__
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
    return true;
  }();
  (void)once;
}

}  // namespace

void set_torch_threads(int n) {
  keep_freed_memory();
  torch::set_num_threads(resolve_jobs(n));
}

namespace {

// v / 255 for every byte, exactly as a float tensor's div_(255) rounds it.
const std::array<float, 256>& unit_bytes() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int v = 0; v < 256; ++v) t[v] = static_cast<float>(v) / 255.0f;
    return t;
  }();
  return table;
}

}  // namespace

torch::Tensor to_input(const std::vector<const uint8_t*>& stacks, int64_t channels, int64_t size,
                       const torch::Device& device, bool channels_last) {
  const int64_t batch = static_cast<int64_t>(stacks.size()), plane = size * size, per_sample = channels * plane;
  if (!device.is_cpu()) {
    // Bytes cross to the device (a quarter of the floats) and are converted there.
    torch::Tensor bytes = torch::empty({batch, channels, size, size}, torch::kUInt8);
    for (int64_t i = 0; i < batch; ++i) std::memcpy(bytes.data_ptr<uint8_t>() + i * per_sample, stacks[i], per_sample);
    torch::Tensor t = bytes.to(device).to(torch::kFloat32).div_(255.0f);
    return channels_last ? t.contiguous(torch::MemoryFormat::ChannelsLast) : t;
  }
  // One table lookup per value, straight into the layout the network reads
  // (no uint8 copy, no second pass); samples split over the intra-op threads.
  const auto format = channels_last ? torch::MemoryFormat::ChannelsLast : torch::MemoryFormat::Contiguous;
  torch::Tensor out = torch::empty({batch, channels, size, size}, torch::TensorOptions(torch::kFloat32).memory_format(format));
  float* dst = out.data_ptr<float>();
  const float* unit = unit_bytes().data();
  at::parallel_for(0, batch, 1, [&](int64_t begin, int64_t end) {
    for (int64_t i = begin; i < end; ++i) {
      const uint8_t* src = stacks[i];
      float* sample = dst + i * per_sample;
      if (!channels_last) {
        for (int64_t k = 0; k < per_sample; ++k) sample[k] = unit[src[k]];
        continue;
      }
      for (int64_t c = 0; c < channels; ++c)
        for (int64_t p = 0; p < plane; ++p) sample[p * channels + c] = unit[src[c * plane + p]];
    }
  });
  return out;
}

torch::Tensor to_input(const uint8_t* stacks, int64_t batch, int64_t channels, int64_t size, const torch::Device& device,
                       bool channels_last) {
  std::vector<const uint8_t*> samples(batch);
  for (int64_t i = 0; i < batch; ++i) samples[i] = stacks + i * channels * size * size;
  return to_input(samples, channels, size, device, channels_last);
}

}  // namespace hns
