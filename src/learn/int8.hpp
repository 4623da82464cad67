#pragma once
// eval.precision = int8 (beyond the paper, which acts in fp32): a trained ResNet-18
// encoder's convolutions run as oneDNN u8 x s8 primitives (VNNI where the CPU has it,
// ~4x its fp32 convolutions here), quantised after training:
// - each BatchNorm folded into its convolution (eval mode: running statistics);
// - weights per output channel (s8, max |w| -> 127);
// - activations per tensor, static: u8 after a ReLU (the input maps are u8 already,
//   scale 1/255), s8 for a downsample shortcut, each range the largest value the fp32
//   network reaches on calibration samples of D_heuristic.
// The heads stay fp32 in LibTorch; they are a few hundredths of a pass.
#include <torch/torch.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "hns/learn/model.hpp"

namespace hns {

// Whether this build has oneDNN's headers (libdnnl-dev): without them int8 is refused.
bool int8_built();

// An encoder's static activation ranges: the largest |value| of each tensor the int8
// trunk stores, measured once by the fp32 trunk on calibration stacks (kept beside
// the checkpoint, so a run plays int8 without its data).
struct Int8Ranges {
  float stem = 0;
  std::vector<float> hidden, shortcut, out;  // per residual block
};

// `encoder` in eval mode on the CPU; `stacks`: uint8 [samples, channels, size, size].
Int8Ranges measure_int8_ranges(EncoderImpl& encoder, int channels, int size, const uint8_t* stacks, int64_t samples);

class Int8Encoder {
 public:
  // Quantised with ranges measured before.
  Int8Encoder(EncoderImpl& encoder, int channels, int size, const Int8Ranges& ranges);
  // `encoder` in eval mode on the CPU; `calibration`: uint8 stacks [samples,
  // channels, size, size]. Throws TrainError where the build has no oneDNN.
  Int8Encoder(EncoderImpl& encoder, int channels, int size, const uint8_t* calibration, int64_t samples);
  ~Int8Encoder();
  Int8Encoder(const Int8Encoder&) = delete;
  Int8Encoder& operator=(const Int8Encoder&) = delete;
  // n stacks uint8 [n, channels, size, size] -> float features [n, 512].
  torch::Tensor forward(const uint8_t* stacks, int64_t n);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hns
