#pragma once
// train.precision = bf16 inside the learning module: the autocast scope of a pass.
#include <torch/torch.h>

#include <optional>
#include <string>

#include "hns/learn/errors.hpp"
#include "hns/learn/precision.hpp"

namespace hns {
// CPU autocast to bfloat16 for the scope of one forward pass, restoring the
// thread's previous state. Autocast caches the bf16 copy of each trainable weight:
// training drops the cache as the outermost scope ends (the optimiser changes the
// weights in place before the next pass); a policy that acts keeps it while it
// lives (casting 11 M weights again on every batch was a fifth of a learned team's
// evaluation; same casts, same results).
class CpuBf16Autocast {
 public:
  enum class WeightCache { Drop, Keep };
  CpuBf16Autocast(bool on, WeightCache cache);
  ~CpuBf16Autocast();
  CpuBf16Autocast(const CpuBf16Autocast&) = delete;
  CpuBf16Autocast& operator=(const CpuBf16Autocast&) = delete;

 private:
  bool on_;
  WeightCache cache_;
  bool was_enabled_ = false;
  at::ScalarType was_dtype_ = at::kBFloat16;
};

// Training's passes: the cache dropped after each.
class TrainAutocast : public CpuBf16Autocast {
 public:
  explicit TrainAutocast(bool on) : CpuBf16Autocast(on, WeightCache::Drop) {}
};

// train.precision for a run: `configured` resolved by this CPU, unless the run is
// resumed with auto and `kept` holds its first choice; bf16 needs the CPU and one
// process (TrainError otherwise).
// The result is fp32 or bf16.
TrainPrecision run_precision(TrainPrecision configured, const std::optional<std::string>& kept, bool cpu_device,
                             bool distributed);

// A network output as the loss reads it: fp32 whatever the arithmetic.
inline torch::Tensor as_fp32(const torch::Tensor& t) {
  return t.scalar_type() == torch::kFloat32 ? t : t.to(torch::kFloat32);
}

}  // namespace hns
