#include "hns/learn/model.hpp"

#include <ATen/Parallel.h>
#include <ATen/autocast_mode.h>

#include <malloc.h>

#include <algorithm>
#include <array>
#include <cstring>

#include "distributed.hpp"
#include "hns/learn/errors.hpp"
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

namespace {
// The symmetric padding of a convolution (ResNet-18's are all square and explicit).
int64_t conv_padding(const nn::Conv2dImpl& conv) {
  const auto* pad = c10::get_if<torch::ExpandingArray<2>>(&conv.options.padding());
  return pad ? (**pad)[0] : 0;
}
}  // namespace

int64_t conv_output_size(const nn::Conv2dImpl& conv, int64_t size) {
  const auto& o = conv.options;
  return (size + 2 * conv_padding(conv) - o.kernel_size()->at(0)) / o.stride()->at(0) + 1;
}

void DenseConv::plan(const nn::Conv2dImpl& conv, int64_t height, int64_t width) {
  taps = torch::Tensor();
  matrix = torch::Tensor();
  trainable = false;
  if (height > 2 || width > 2 || conv.options.bias()) return;
  const int64_t kh = conv.options.kernel_size()->at(0), kw = conv.options.kernel_size()->at(1);
  const int64_t stride = conv.options.stride()->at(0), pad = conv_padding(conv);
  in_h = height, in_w = width;
  out_h = conv_output_size(conv, height), out_w = conv_output_size(conv, width);
  // Output pixel (oh, ow) meets input pixel (h, x) through tap (h - oh * stride + pad, ...)
  // when that lies inside the kernel.
  std::vector<int64_t> pairs;
  for (int64_t oh = 0; oh < out_h; ++oh)
    for (int64_t ow = 0; ow < out_w; ++ow)
      for (int64_t h = 0; h < height; ++h)
        for (int64_t x = 0; x < width; ++x) {
          const int64_t i = h - oh * stride + pad, j = x - ow * stride + pad;
          pairs.push_back(i >= 0 && i < kh && j >= 0 && j < kw ? i * kw + j : kh * kw);
        }
  gaps = std::count(pairs.begin(), pairs.end(), kh * kw) > 0;
  taps = torch::tensor(pairs, torch::kInt64).to(conv.weight.device());
}

namespace {

// [O, C, kh, kw] -> [O * Ho*Wo, H*W * C]: row (o, output pixel), column (input
// pixel, c) holds the weight of the tap joining the two pixels (0 where none does).
// The weights' channels-last layout is [O, kh, kw, C] in memory, so the view by tap
// is free and each gathered run of C values is contiguous.
torch::Tensor gather_taps(const torch::Tensor& weight, const DenseConv& d) {
  const int64_t O = weight.size(0), C = weight.size(1);
  torch::Tensor by_tap = weight.permute({0, 2, 3, 1}).reshape({O, -1, C});
  if (d.gaps) by_tap = torch::cat({by_tap, torch::zeros({O, 1, C}, by_tap.options())}, 1);
  return by_tap.index_select(1, d.taps).view({O * d.out_h * d.out_w, d.in_h * d.in_w * C});
}

using torch::autograd::AutogradContext;
using torch::autograd::variable_list;

// y = x_flat . M^T with M gathered from the weight (gather_taps), and its gradients:
// dx = dy . M, dM = dy^T . x_flat, dW = dM summed back onto the taps. Written out
// because autograd's own index_select backward, fed the transposed dM of the
// product, took 29 ms a call in a PyTorch prototype against 1 ms for this sum.
// Under CPU autocast (train.precision = bf16) both products run in bfloat16, as
// autocast runs a convolution: x and M cast once, dW summed onto the taps in fp32.
struct SmallConvFunction : torch::autograd::Function<SmallConvFunction> {
  static torch::Tensor forward(AutogradContext* ctx, const torch::Tensor& x, const torch::Tensor& weight,
                               const DenseConv* d) {
    const int64_t batch = x.size(0);
    const bool bf16 = at::autocast::is_cpu_enabled() && at::autocast::get_autocast_cpu_dtype() == at::kBFloat16;
    const auto compute = bf16 ? at::kBFloat16 : x.scalar_type();
    const torch::Tensor matrix = gather_taps(weight, *d).to(compute);
    const torch::Tensor flat = x.permute({0, 2, 3, 1}).reshape({batch, -1}).to(compute);
    ctx->save_for_backward({flat, matrix, d->taps});
    ctx->saved_data["x_sizes"] = x.sizes().vec();
    ctx->saved_data["w_sizes"] = weight.sizes().vec();
    ctx->saved_data["gaps"] = d->gaps;
    ctx->saved_data["x_type"] = static_cast<int64_t>(x.scalar_type());
    ctx->saved_data["w_type"] = static_cast<int64_t>(weight.scalar_type());
    return torch::mm(flat, matrix.t()).view({batch, weight.size(0), d->out_h, d->out_w});
  }

  static variable_list backward(AutogradContext* ctx, variable_list grads) {
    const variable_list saved = ctx->get_saved_variables();
    const torch::Tensor &flat = saved[0], &matrix = saved[1], &taps = saved[2];
    const std::vector<int64_t> xs = ctx->saved_data["x_sizes"].toIntVector(), ws = ctx->saved_data["w_sizes"].toIntVector();
    const bool gaps = ctx->saved_data["gaps"].toBool();
    const auto x_type = static_cast<at::ScalarType>(ctx->saved_data["x_type"].toInt());
    const auto w_type = static_cast<at::ScalarType>(ctx->saved_data["w_type"].toInt());
    const int64_t batch = xs[0], C = xs[1], O = ws[0], kernel_taps = ws[2] * ws[3];
    const torch::Tensor dy = grads[0].reshape({batch, -1}).to(matrix.scalar_type());  // columns (o, output pixel)
    torch::Tensor dx, dw;
    if (ctx->needs_input_grad(0))
      dx = torch::mm(dy, matrix).view({batch, xs[2], xs[3], C}).permute({0, 3, 1, 2}).to(x_type);
    if (ctx->needs_input_grad(1)) {
      const torch::Tensor dm = torch::mm(dy.t(), flat).view({O, -1, C}).to(w_type);
      torch::Tensor by_tap = torch::zeros({O, kernel_taps + (gaps ? 1 : 0), C}, dm.options()).index_add_(1, taps, dm);
      if (gaps) by_tap = by_tap.narrow(1, 0, kernel_taps);
      dw = by_tap.reshape({O, ws[2], ws[3], C}).permute({0, 3, 1, 2});  // channels-last strides, as the weight
    }
    return {dx, dw, torch::Tensor()};
  }
};

}  // namespace

void DenseConv::build(const nn::Conv2dImpl& conv, int64_t height, int64_t width) {
  plan(conv, height, width);
  if (!planned()) return;
  torch::NoGradGuard no_grad;
  // The gathered [O, Ho*Wo, H*W, C] as [H*W * C, Ho*Wo * O]: every entry a single
  // weight or 0, so the same matrix, bit for bit, as summing each tap into zeros.
  const int64_t O = conv.weight.size(0), C = conv.weight.size(1);
  matrix = gather_taps(conv.weight.detach(), *this)
               .view({O, out_h * out_w, in_h * in_w, C})
               .permute({2, 3, 1, 0})
               .reshape({in_h * in_w * C, out_h * out_w * O})
               .contiguous();
  weight_version = static_cast<int64_t>(conv.weight._version());
}

void DenseConv::plan_training(const nn::Conv2dImpl& conv, int64_t height, int64_t width) {
  plan(conv, height, width);
  trainable = planned();
}

bool DenseConv::fits(const torch::Tensor& x) const {
  return planned() && x.dim() == 4 && x.size(2) == in_h && x.size(3) == in_w && x.device() == taps.device() &&
         !at::autocast::is_enabled();
}

// The prebuilt fp32 matrix of inference; an autocast pass (eval.precision = bf16)
// takes oneDNN's kernels, as it did before training could run in bf16.
bool DenseConv::usable(const nn::Conv2dImpl& conv, const torch::Tensor& x, bool training) const {
  return matrix.defined() && !training && fits(x) && !at::autocast::is_cpu_enabled() &&
         x.scalar_type() == torch::kFloat32 && static_cast<int64_t>(conv.weight._version()) == weight_version;
}

// Training's gathered matrix, also under CPU autocast (train.precision = bf16).
bool DenseConv::trainable_for(const torch::Tensor& x) const {
  const auto t = x.scalar_type();
  return trainable && fits(x) && (t == torch::kFloat32 || t == torch::kFloat64 || t == torch::kBFloat16);
}

torch::Tensor DenseConv::apply(const torch::Tensor& x) const {
  const int64_t batch = x.size(0);
  // A channels-last input is already [B, H, W, C] in memory: the permute is a view.
  const torch::Tensor flat = x.permute({0, 2, 3, 1}).reshape({batch, -1});
  return torch::mm(flat, matrix).view({batch, out_h, out_w, -1}).permute({0, 3, 1, 2});
}

torch::Tensor DenseConv::apply_trainable(const torch::Tensor& weight, const torch::Tensor& x) const {
  return SmallConvFunction::apply(x, weight, this);
}

namespace {
torch::Tensor convolve(nn::Conv2dImpl& conv, const DenseConv& dense, const torch::Tensor& x, bool training) {
  if (dense.usable(conv, x, training)) return dense.apply(x);
  if (dense.trainable_for(x)) return dense.apply_trainable(conv.weight, x);
  return conv.forward(x);
}
}  // namespace

torch::Tensor BasicBlockImpl::forward(const torch::Tensor& x) {
  const bool training = is_training();
  torch::Tensor y = torch::relu(bn1(convolve(*conv1, dense1, x, training)));
  y = bn2(convolve(*conv2, dense2, y, training));
  torch::Tensor shortcut = x;
  if (downsample)
    shortcut = downsample[1]->as<SyncBatchNorm2d>()->forward(
        convolve(*downsample[0]->as<nn::Conv2d>(), dense_down, x, training));
  return torch::relu(y + shortcut);
}

int64_t BasicBlockImpl::prepare_small_inputs(int64_t size, bool training, int& dense) {
  const int64_t out = conv_output_size(*conv1, size);
  auto prepare = [&](DenseConv& d, const nn::Conv2dImpl& conv, int64_t in) {
    training ? d.plan_training(conv, in, in) : d.build(conv, in, in);
    dense += d.planned();
  };
  prepare(dense1, *conv1, size);
  prepare(dense2, *conv2, out);
  if (downsample) prepare(dense_down, *downsample[0]->as<nn::Conv2d>(), size);
  return out;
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

int EncoderImpl::prepare_small_inputs(int64_t size, bool training) {
  // conv1, then the max-pool (3/2, pad 1) before the stages.
  int64_t h = (conv_output_size(*conv1, size) + 2 - 3) / 2 + 1;
  int dense = 0;
  for (const auto& layer : {layer1, layer2, layer3, layer4})
    for (const auto& block : layer->children()) h = block->as<BasicBlock>()->prepare_small_inputs(h, training, dense);
  return dense;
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
    case NetKind::PeN:
      return features_given(x, mate_predictions(x));
    case NetKind::PeH:
      return torch::cat({encoder(x), mates_encoder(x)}, 1);
  }
  return {};
}

torch::Tensor PolicyNetImpl::mate_predictions(const torch::Tensor& x) {
  // Network A is frozen: its predictions are inputs, not something to train.
  torch::NoGradGuard no_grad;
  return mates_head(mates_encoder(x));
}

torch::Tensor PolicyNetImpl::features_given(const torch::Tensor& x, const torch::Tensor& predictions) {
  return torch::cat({encoder(x), predictions}, 1);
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

int PolicyNetImpl::prepare_small_inputs(int64_t size) { return prepare_encoders(size, false); }

int PolicyNetImpl::prepare_small_training(int64_t size) { return prepare_encoders(size, true); }

int PolicyNetImpl::prepare_encoders(int64_t size, bool training) {
  return encoder->prepare_small_inputs(size, training) +
         (mates_encoder ? mates_encoder->prepare_small_inputs(size, training) : 0);
}

void prepare_for_training(PolicyNet& net, const torch::Device& device, int64_t size, bool dense_small_convs) {
  if (!device.is_cpu()) return;
  to_channels_last(*net);
  if (dense_small_convs) net->prepare_small_training(size);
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

void check_device(DeviceKind device) {
  if (device == DeviceKind::Cuda && !torch::cuda::is_available())
    throw TrainError("--device cuda: this LibTorch has no CUDA (build with -DTorch_DIR=<a CUDA LibTorch>)");
}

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
