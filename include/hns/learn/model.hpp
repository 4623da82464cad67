#pragma once
// The policy networks: a ResNet-18 encoder (first convolution for 20 channels)
// and MLP heads, composed per method (learning.md "Network" and "Methods").
//
// Only the learning module includes LibTorch.
#include <torch/torch.h>

#include <string>

namespace hns {

// torch::nn::BatchNorm2d (the same parameters, buffers, names and kernel) that,
// in training mode during distributed training, normalises with the statistics
// of every rank's batch (SyncBatchNorm).
struct SyncBatchNorm2dImpl : torch::nn::Module {
  explicit SyncBatchNorm2dImpl(int64_t features);
  torch::Tensor forward(const torch::Tensor& x);
  void reset_running_stats();
  torch::Tensor weight, bias, running_mean, running_var, num_batches_tracked;
  c10::optional<double> momentum = 0.1;  // nullopt: a cumulative average
  double eps = 1e-5;
};
TORCH_MODULE(SyncBatchNorm2d);

// A convolution on an input of at most 2 x 2 pixels (ResNet-18's last stages at
// 32 x 32 and 40 x 40) as one dense matrix product: the same sums, in a GEMM instead
// of oneDNN's direct kernel, which ran such layers at a twentieth of its rate on the
// first layer (layer4 was 28% of an inference pass for 2% of its arithmetic, and
// its three 2 x 2 convolutions a third of a training step at 40 x 40).
// Two uses, each switched on by the network's owner:
// - inference (`build`): the matrix is made once, used in eval mode while the
//   weight is the one it was built from (its version counter unchanged);
// - training (`plan_training`): the matrix is gathered from the weight on every
//   forward pass and the product differentiated (SmallConvFunction in model.cpp);
//   also the eval-mode passes of a training run (validation, cached features).
// Otherwise, and on any other input size, the convolution runs as usual.
struct DenseConv {
  int64_t in_h = 0, in_w = 0, out_h = 0, out_w = 0;
  // kLong [Ho*Wo * H*W]: for each (output pixel, input pixel) the kernel tap
  // (i * kw + j) that joins them, kh * kw where none does (`gaps`).
  torch::Tensor taps;
  bool gaps = false;
  bool trainable = false;
  torch::Tensor matrix;  // inference: [H*W*C, Ho*Wo*O], rows (h, w, c), columns (oh, ow, o)
  int64_t weight_version = -1;
  // The pairs for `conv` on inputs of height x width, if that small (else none).
  void plan(const torch::nn::Conv2dImpl& conv, int64_t height, int64_t width);
  void build(const torch::nn::Conv2dImpl& conv, int64_t height, int64_t width);
  void plan_training(const torch::nn::Conv2dImpl& conv, int64_t height, int64_t width);
  bool planned() const { return taps.defined(); }
  // x is what the plan was made for: 4-d, its size, its device, no CUDA autocast.
  bool fits(const torch::Tensor& x) const;
  bool usable(const torch::nn::Conv2dImpl& conv, const torch::Tensor& x, bool training) const;
  bool trainable_for(const torch::Tensor& x) const;
  torch::Tensor apply(const torch::Tensor& x) const;  // [B, C, H, W] -> [B, O, Ho, Wo], channels-last
  // The differentiable product: [B, C, H, W] -> [B, O, Ho, Wo] (standard layout).
  torch::Tensor apply_trainable(const torch::Tensor& weight, const torch::Tensor& x) const;
};

// The side of a convolution's output on size x size inputs (its kernel, stride, padding).
int64_t conv_output_size(const torch::nn::Conv2dImpl& conv, int64_t size);

// ResNet-18 trunk: conv 7x7/2, max-pool, 4 stages of 2 basic blocks, global
// average pool: 512 features.
struct BasicBlockImpl : torch::nn::Module {
  BasicBlockImpl(int in, int out, int stride);
  torch::Tensor forward(const torch::Tensor& x);
  // Dense forms of the convolutions whose inputs are at most 2 x 2 at this input
  // size (conv_output_size gives each one's), for inference or for training;
  // returns the block's output size and counts the dense ones in `dense`.
  int64_t prepare_small_inputs(int64_t size, bool training, int& dense);
  torch::nn::Conv2d conv1{nullptr}, conv2{nullptr};
  SyncBatchNorm2d bn1{nullptr}, bn2{nullptr};
  torch::nn::Sequential downsample{nullptr};
  DenseConv dense1, dense2, dense_down;
};
TORCH_MODULE(BasicBlock);

struct EncoderImpl : torch::nn::Module {
  explicit EncoderImpl(int in_channels);
  torch::Tensor forward(const torch::Tensor& x);  // [B, C, H, W] float in [0, 1] -> [B, 512]
  // On size x size inputs: the small late convolutions as dense products
  // (DenseConv), for inference or for training. Returns how many convolutions
  // took the dense form.
  int prepare_small_inputs(int64_t size, bool training = false);
  torch::nn::Conv2d conv1{nullptr};
  SyncBatchNorm2d bn1{nullptr};
  torch::nn::Sequential layer1{nullptr}, layer2{nullptr}, layer3{nullptr}, layer4{nullptr};
};
TORCH_MODULE(Encoder);

// in -> 256 -> 128 -> out with ReLU between.
struct HeadImpl : torch::nn::Module {
  HeadImpl(int in, int out);
  torch::Tensor forward(const torch::Tensor& x);
  torch::nn::Linear fc1{nullptr}, fc2{nullptr}, fc3{nullptr};
};
TORCH_MODULE(Head);

// PE-N's head: teammate predictions 6 -> 128 and image features 512 -> 128,
// concatenated, ReLU, then 256 -> 128 -> 2.
struct PeNHeadImpl : torch::nn::Module {
  PeNHeadImpl();
  torch::Tensor forward(const torch::Tensor& features, const torch::Tensor& predictions);
  torch::nn::Linear pred{nullptr}, feat{nullptr}, fc1{nullptr}, fc2{nullptr};
};
TORCH_MODULE(PeNHead);

// The network shapes a method's stages use.
enum class NetKind {
  Single,  // encoder + head (IL, IL-Long, team, teammates, PE-T)
  PeN,     // frozen teammate net A + encoder B + PE-N head
  PeH,     // IL-Long encoder + teammate encoder (both frozen) + head 1024 -> 2
};

struct PolicyNetImpl : torch::nn::Module {
  PolicyNetImpl(NetKind kind, int in_channels, int outputs);
  // uint8-scaled input [B, C, H, W] in [0, 1] -> [B, outputs].
  torch::Tensor forward(const torch::Tensor& x);
  // What the head sees (for frozen-encoder stages): Single 512, PeN 512 + 6, PeH 1024.
  torch::Tensor features(const torch::Tensor& x);
  // PE-N: frozen network A's predictions of the teammates [B, 6] (no gradient).
  torch::Tensor mate_predictions(const torch::Tensor& x);
  // PE-N's features with A's predictions given (a stage caches them once).
  torch::Tensor features_given(const torch::Tensor& x, const torch::Tensor& predictions);
  torch::Tensor head_forward(const torch::Tensor& features);
  // The parameters trained in a head-only stage.
  std::vector<torch::Tensor> head_parameters();
  void freeze_encoders();
  // Inference on size x size inputs with the dense small convolutions (every
  // encoder); the count of dense convolutions. Training ignores them.
  int prepare_small_inputs(int64_t size);
  // Training on size x size inputs with the dense small convolutions, gathered
  // from the weights at each pass (train.small_convs = dense); the count.
  int prepare_small_training(int64_t size);
  int prepare_encoders(int64_t size, bool training);

  NetKind kind;
  int outputs;
  Encoder encoder{nullptr}, mates_encoder{nullptr};
  Head head{nullptr}, mates_head{nullptr};
  PeNHead pen_head{nullptr};
};
TORCH_MODULE(PolicyNet);

// Every 4-d parameter (the convolutions' weights) in channels-last layout, the
// one oneDNN's CPU convolutions run fastest on (~1.2x training, ~1.1x inference
// at 40 x 40 here, with channels-last inputs); values unchanged.
void to_channels_last(torch::nn::Module& module);

// A network about to train on `device` at size x size, as `hns train` and `hns bench
// train` both set it up: on the CPU channels-last weights and, with
// dense_small_convs (train.small_convs = dense), the dense small convolutions (CPU
// only: on a GPU index_add_'s atomics would make the weight gradient's sums, and so
// the trained bytes, vary from run to run).
void prepare_for_training(PolicyNet& net, const torch::Device& device, int64_t size, bool dense_small_convs);

// Intra-op threads: n, or all cores for 0 (Debian's LibTorch starts with one).
void set_torch_threads(int n);

// uint8 stacks [B, C, H, W] -> float in [0, 1] (v / 255) on the device; on the CPU
// in one pass, optionally channels-last (the layout oneDNN's convolutions prefer).
torch::Tensor to_input(const uint8_t* stacks, int64_t batch, int64_t channels, int64_t size, const torch::Device& device,
                       bool channels_last = false);
// The same for stacks scattered in memory (one pointer per sample, each C*H*W bytes).
torch::Tensor to_input(const std::vector<const uint8_t*>& stacks, int64_t channels, int64_t size,
                       const torch::Device& device, bool channels_last = false);

}  // namespace hns
