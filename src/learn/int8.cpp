#include "int8.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <optional>
#include <unordered_map>
#include <vector>

#ifdef HNS_WITH_ONEDNN
#include <dnnl.hpp>
#endif

#include "hns/learn/errors.hpp"

namespace hns {

#ifdef HNS_WITH_ONEDNN

bool int8_built() { return true; }

namespace {

namespace nn = torch::nn;
using dnnl::memory;
using tag = memory::format_tag;
using dt = memory::data_type;

// A convolution with its BatchNorm folded in, and the scales of what it reads and
// writes (a real value is scale x the stored integer).
struct QConv {
  torch::Tensor weight, bias;  // fp32 [O, C, k, k] and [O]
  int64_t stride = 1, pad = 0;
  float in_scale = 1, out_scale = 1;
};

QConv fold(const nn::Conv2dImpl& conv, const SyncBatchNorm2dImpl& bn) {
  torch::NoGradGuard no_grad;
  const torch::Tensor inv = bn.weight.detach().cpu() / torch::sqrt(bn.running_var.cpu() + bn.eps);
  QConv q;
  q.weight = (conv.weight.detach().cpu() * inv.view({-1, 1, 1, 1})).contiguous();
  q.bias = (bn.bias.detach().cpu() - bn.running_mean.cpu() * inv).contiguous();
  q.stride = (*conv.options.stride())[0];
  q.pad = ((*conv.options.kernel_size())[0] - 1) / 2;  // ResNet's: 7 -> 3, 3 -> 1, 1 -> 0
  return q;
}

// One basic block: relu(conv2(relu(conv1(x))) + shortcut), the shortcut x or down(x).
struct QBlock {
  QConv conv1, conv2;
  std::optional<QConv> down;
};

struct Trunk {
  QConv stem;  // conv 7x7/2 + BatchNorm + ReLU, then the max-pool
  std::vector<QBlock> blocks;
};

Trunk fold_trunk(EncoderImpl& e) {
  Trunk t;
  t.stem = fold(*e.conv1, *e.bn1);
  for (const auto& layer : {e.layer1, e.layer2, e.layer3, e.layer4})
    for (const auto& child : layer->children()) {
      auto* b = child->as<BasicBlock>();
      QBlock q{fold(*b->conv1, *b->bn1), fold(*b->conv2, *b->bn2), std::nullopt};
      if (b->downsample) q.down = fold(*b->downsample[0]->as<nn::Conv2d>(), *b->downsample[1]->as<SyncBatchNorm2d>());
      t.blocks.push_back(std::move(q));
    }
  return t;
}

torch::Tensor apply(const QConv& q, const torch::Tensor& x) {
  return torch::conv2d(x, q.weight, q.bias, q.stride, q.pad);
}

// Static activation ranges: the fp32 trunk (folded) on the calibration stacks, the
// largest |value| of each tensor the int8 trunk stores; u8 after a ReLU, s8 for a
// downsample shortcut (it has no ReLU).
Int8Ranges measure(const Trunk& t, const uint8_t* stacks, int64_t samples, int channels, int size) {
  torch::NoGradGuard no_grad;
  const int64_t bytes = int64_t{channels} * size * size;
  Int8Ranges r;
  r.hidden.assign(t.blocks.size(), 0);
  r.shortcut.assign(t.blocks.size(), 0);
  r.out.assign(t.blocks.size(), 0);
  auto peak = [](float& at, const torch::Tensor& x) { at = std::max(at, x.abs().max().item<float>()); };
  for (int64_t first = 0; first < samples; first += 128) {
    const int64_t n = std::min<int64_t>(128, samples - first);
    const torch::Tensor x =
        torch::from_blob(const_cast<uint8_t*>(stacks + first * bytes), {n, channels, size, size}, torch::kUInt8)
            .to(torch::kFloat32)
            .div(255.0f);
    torch::Tensor y = torch::relu(apply(t.stem, x));
    peak(r.stem, y);
    y = torch::max_pool2d(y, 3, 2, 1);
    for (size_t i = 0; i < t.blocks.size(); ++i) {
      const QBlock& b = t.blocks[i];
      const torch::Tensor h = torch::relu(apply(b.conv1, y));
      peak(r.hidden[i], h);
      torch::Tensor s = y;
      if (b.down) peak(r.shortcut[i], s = apply(*b.down, y));
      y = torch::relu(apply(b.conv2, h) + s);
      peak(r.out[i], y);
    }
  }
  return r;
}

// The scales each quantised tensor takes from its range.
void set_scales(Trunk& t, const Int8Ranges& r) {
  if (r.hidden.size() != t.blocks.size() || r.shortcut.size() != t.blocks.size() || r.out.size() != t.blocks.size())
    throw TrainError("int8: the calibration has " + std::to_string(r.hidden.size()) + " blocks, the encoder " +
                     std::to_string(t.blocks.size()));
  auto scale = [](float range, float levels) { return std::max(range, 1e-6f) / levels; };
  t.stem.in_scale = 1.0f / 255.0f;  // the maps' bytes, as to_input divides them
  t.stem.out_scale = scale(r.stem, 255);
  float in = t.stem.out_scale;  // the max-pool keeps its input's scale
  for (size_t i = 0; i < t.blocks.size(); ++i) {
    QBlock& b = t.blocks[i];
    b.conv1.in_scale = in;
    b.conv1.out_scale = scale(r.hidden[i], 255);
    if (b.down) b.down->in_scale = in, b.down->out_scale = scale(r.shortcut[i], 127);
    b.conv2.in_scale = b.conv1.out_scale;
    b.conv2.out_scale = in = scale(r.out[i], 255);
  }
}

// A convolution's integers: s8 weights per output channel, the output scales
// oneDNN applies to each accumulator, and the bias in the accumulator's units
// (oneDNN computes dst = scale * (sum + bias)).
struct QWeights {
  memory::dims dims;
  int64_t stride = 1, pad = 0;
  std::vector<int8_t> weights;  // oihw
  std::vector<float> output_scales, bias;
  // The weights reordered into the layouts primitives asked for.
  std::vector<std::pair<memory::desc, memory>> placed;
};

QWeights quantise(const QConv& q) {
  QWeights w;
  const torch::Tensor wt = q.weight;
  w.dims = {wt.size(0), wt.size(1), wt.size(2), wt.size(3)};
  w.stride = q.stride;
  w.pad = q.pad;
  const int64_t per = wt.size(1) * wt.size(2) * wt.size(3);
  const float* src = wt.data_ptr<float>();
  const float* bias = q.bias.data_ptr<float>();
  w.weights.resize(static_cast<size_t>(wt.numel()));
  for (int64_t o = 0; o < wt.size(0); ++o) {
    float range = 0;
    for (int64_t i = 0; i < per; ++i) range = std::max(range, std::fabs(src[o * per + i]));
    const float s = std::max(range, 1e-12f) / 127.0f;
    for (int64_t i = 0; i < per; ++i)
      w.weights[o * per + i] = static_cast<int8_t>(std::clamp(std::nearbyint(src[o * per + i] / s), -127.0f, 127.0f));
    w.output_scales.push_back(q.in_scale * s / q.out_scale);
    w.bias.push_back(bias[o] / (q.in_scale * s));
  }
  return w;
}

struct Step {
  dnnl::primitive op;
  std::unordered_map<int, memory> args;
};

// The primitives and activations for one batch size.
struct Plan {
  memory input, output;  // u8 nchw (the caller's stacks), u8 nhwc [n, 512, h, w]
  std::vector<Step> steps;
};

}  // namespace

struct Int8Encoder::Impl {
  dnnl::engine engine{dnnl::engine::kind::cpu, 0};
  dnnl::stream stream{engine};
  int channels = 0, size = 0;
  Trunk trunk;
  std::vector<QWeights> weights;  // stem, then per block conv1, conv2, down
  std::vector<memory> biases;
  float out_scale = 1;
  std::map<int64_t, Plan> plans;
  std::mutex mutex;

  memory weights_for(size_t i, const memory::desc& want) {
    QWeights& w = weights[i];
    for (const auto& [desc, mem] : w.placed)
      if (desc == want) return mem;
    memory user({w.dims, dt::s8, tag::oihw}, engine, w.weights.data());
    memory placed(want, engine);
    dnnl::reorder(user, placed).execute(stream, user, placed);
    stream.wait();
    w.placed.emplace_back(want, placed);
    return placed;
  }

  // conv i of `weights` on src into dst (a fresh nhwc tensor of out_type, or the
  // shortcut's memory, added to it with sum_scale); ReLU after.
  memory conv(Plan& p, size_t i, const memory& src, dt out_type, std::optional<memory> into, float sum_scale,
              dt sum_type, bool relu) {
    const QWeights& w = weights[i];
    const memory::dims in = src.get_desc().dims();
    const int64_t side = (in[2] + 2 * w.pad - w.dims[2]) / w.stride + 1;
    const memory::desc dst_md({in[0], w.dims[0], side, side}, out_type, tag::nhwc);
    const dnnl::convolution_forward::desc desc(dnnl::prop_kind::forward_inference, dnnl::algorithm::convolution_direct,
                                               src.get_desc(), memory::desc(w.dims, dt::s8, tag::any),
                                               memory::desc({w.dims[0]}, dt::f32, tag::x), dst_md, {w.stride, w.stride},
                                               {w.pad, w.pad}, {w.pad, w.pad});
    dnnl::primitive_attr attr;
    attr.set_output_scales(2, w.output_scales);
    dnnl::post_ops ops;
    if (into) ops.append_sum(sum_scale, 0, sum_type);
    if (relu) ops.append_eltwise(1.0f, dnnl::algorithm::eltwise_relu, 0.0f, 0.0f);
    attr.set_post_ops(ops);
    const dnnl::convolution_forward::primitive_desc pd(desc, attr, engine);
    memory dst = into ? memory(dst_md, engine, into->get_data_handle()) : memory(dst_md, engine);
    p.steps.push_back({dnnl::convolution_forward(pd),
                       {{DNNL_ARG_SRC, src},
                        {DNNL_ARG_WEIGHTS, weights_for(i, pd.weights_desc())},
                        {DNNL_ARG_BIAS, biases[i]},
                        {DNNL_ARG_DST, dst}}});
    return dst;
  }

  Plan build(int64_t n) {
    Plan p;
    p.input = memory({{n, channels, size, size}, dt::u8, tag::nchw}, engine, DNNL_MEMORY_NONE);
    memory x({{n, channels, size, size}, dt::u8, tag::nhwc}, engine);
    p.steps.push_back({dnnl::reorder(p.input, x), {{DNNL_ARG_FROM, p.input}, {DNNL_ARG_TO, x}}});
    memory y = conv(p, 0, x, dt::u8, std::nullopt, 0, dt::undef, true);
    // The max-pool (3/2, pad 1) on u8: the same scale out.
    const memory::dims d = y.get_desc().dims();
    const int64_t side = (d[2] + 2 - 3) / 2 + 1;
    memory pooled({{n, d[1], side, side}, dt::u8, tag::nhwc}, engine);
    const dnnl::pooling_forward::desc pool(dnnl::prop_kind::forward_inference, dnnl::algorithm::pooling_max,
                                           y.get_desc(), pooled.get_desc(), {2, 2}, {3, 3}, {1, 1}, {1, 1});
    p.steps.push_back({dnnl::pooling_forward({pool, engine}), {{DNNL_ARG_SRC, y}, {DNNL_ARG_DST, pooled}}});
    y = pooled;
    for (size_t b = 0; b < trunk.blocks.size(); ++b) {
      const size_t i = 1 + 3 * b;
      const QBlock& block = trunk.blocks[b];
      const memory h = conv(p, i, y, dt::u8, std::nullopt, 0, dt::undef, true);
      // conv2 writes into the shortcut's memory, adding it (sum post-op, in place).
      if (block.down) {
        const memory s = conv(p, i + 2, y, dt::s8, std::nullopt, 0, dt::undef, false);
        y = conv(p, i + 1, h, dt::u8, s, block.down->out_scale / block.conv2.out_scale, dt::s8, true);
      } else {
        y = conv(p, i + 1, h, dt::u8, y, block.conv1.in_scale / block.conv2.out_scale, dt::u8, true);
      }
    }
    p.output = y;
    return p;
  }

  Plan& plan(int64_t n) {
    auto it = plans.find(n);
    if (it != plans.end()) return it->second;
    // Batch sizes vary as episodes end: a bounded set of plans (weights are shared).
    if (plans.size() >= 32) plans.clear();
    return plans.emplace(n, build(n)).first->second;
  }
};

Int8Ranges measure_int8_ranges(EncoderImpl& encoder, int channels, int size, const uint8_t* stacks, int64_t samples) {
  if (samples < 1) throw TrainError("int8: no calibration samples");
  return measure(fold_trunk(encoder), stacks, samples, channels, size);
}

Int8Encoder::Int8Encoder(EncoderImpl& encoder, int channels, int size, const uint8_t* calibration, int64_t samples)
    : Int8Encoder(encoder, channels, size, measure_int8_ranges(encoder, channels, size, calibration, samples)) {}

Int8Encoder::Int8Encoder(EncoderImpl& encoder, int channels, int size, const Int8Ranges& ranges)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.channels = channels;
  m.size = size;
  m.trunk = fold_trunk(encoder);
  set_scales(m.trunk, ranges);
  m.weights.push_back(quantise(m.trunk.stem));
  for (const QBlock& b : m.trunk.blocks) {
    m.weights.push_back(quantise(b.conv1));
    m.weights.push_back(quantise(b.conv2));
    m.weights.push_back(b.down ? quantise(*b.down) : QWeights{});
  }
  for (QWeights& w : m.weights) {
    if (w.bias.empty()) {  // a block without a downsample: no third convolution
      m.biases.emplace_back();
      continue;
    }
    memory bias({{static_cast<int64_t>(w.bias.size())}, dt::f32, tag::x}, m.engine);
    std::copy(w.bias.begin(), w.bias.end(), static_cast<float*>(bias.get_data_handle()));
    m.biases.push_back(bias);
  }
  m.out_scale = m.trunk.blocks.back().conv2.out_scale;
}

Int8Encoder::~Int8Encoder() = default;

torch::Tensor Int8Encoder::forward(const uint8_t* stacks, int64_t n) {
  Impl& m = *impl_;
  std::lock_guard<std::mutex> lock(m.mutex);
  torch::Tensor features = torch::empty({n, 512}, torch::kFloat32);
  const int64_t bytes = int64_t{m.channels} * m.size * m.size;
  // Batches of at most 128: plans for larger ones would hold more memory for no speed.
  for (int64_t first = 0; first < n; first += 128) {
    const int64_t count = std::min<int64_t>(128, n - first);
    Plan& p = m.plan(count);
    p.input.set_data_handle(const_cast<uint8_t*>(stacks + first * bytes));
    for (Step& s : p.steps) s.op.execute(m.stream, s.args);
    m.stream.wait();
    // The global average pool, in fp32.
    const memory::dims d = p.output.get_desc().dims();
    const int64_t pixels = d[2] * d[3], c = d[1];
    const auto* q = static_cast<const uint8_t*>(p.output.get_data_handle());
    float* out = features.data_ptr<float>() + first * c;
    const float scale = m.out_scale / static_cast<float>(pixels);
    for (int64_t i = 0; i < count; ++i)
      for (int64_t k = 0; k < c; ++k) {
        int32_t sum = 0;
        for (int64_t px = 0; px < pixels; ++px) sum += q[(i * pixels + px) * c + k];
        out[i * c + k] = scale * static_cast<float>(sum);
      }
  }
  return features;
}

#else  // no oneDNN in this build

bool int8_built() { return false; }

struct Int8Encoder::Impl {};

Int8Ranges measure_int8_ranges(EncoderImpl&, int, int, const uint8_t*, int64_t) {
  throw TrainError("eval.precision=int8: this build has no oneDNN (install libdnnl-dev and rebuild)");
}
Int8Encoder::Int8Encoder(EncoderImpl&, int, int, const uint8_t*, int64_t) {
  throw TrainError("eval.precision=int8: this build has no oneDNN (install libdnnl-dev and rebuild)");
}
Int8Encoder::Int8Encoder(EncoderImpl&, int, int, const Int8Ranges&) {
  throw TrainError("eval.precision=int8: this build has no oneDNN (install libdnnl-dev and rebuild)");
}
Int8Encoder::~Int8Encoder() = default;
torch::Tensor Int8Encoder::forward(const uint8_t*, int64_t) { return {}; }

#endif

}  // namespace hns
