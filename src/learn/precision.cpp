#include "autocast.hpp"

#include <ATen/autocast_mode.h>

namespace hns {

bool cpu_has_bf16() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512bf16") || __builtin_cpu_supports("amx-bf16");
#else
  return false;
#endif
}

TrainPrecision resolve_precision(TrainPrecision precision) {
  if (precision == TrainPrecision::Auto) return cpu_has_bf16() ? TrainPrecision::Bf16 : TrainPrecision::Fp32;
  return precision;
}

std::string bf16_emulation_warning(TrainPrecision resolved) {
  if (resolved != TrainPrecision::Bf16 || cpu_has_bf16()) return "";
  return "train.precision=bf16 on a CPU without avx512_bf16 or AMX: oneDNN emulates bf16, several times slower "
         "than fp32 (docs/speed.md; train.precision=auto picks fp32 here)";
}

TrainPrecision run_precision(TrainPrecision configured, const std::optional<std::string>& kept, bool cpu_device,
                             bool distributed) {
  // auto is bf16 only where bf16 can run: on this CPU, in one process.
  const bool automatic = configured == TrainPrecision::Auto;
  TrainPrecision precision =
      automatic && (!cpu_device || distributed) ? TrainPrecision::Fp32 : resolve_precision(configured);
  // A resumed auto run keeps its first choice (an unreadable file: fp32, as it acted).
  if (kept && automatic)
    precision = parse_choice<TrainPrecision>(kept->substr(0, kept->find('\n'))).value_or(TrainPrecision::Fp32);
  if (precision == TrainPrecision::Bf16 && !cpu_device)
    throw TrainError("train.precision=bf16 trains on the cpu (CPU autocast); use fp32 with train.device=cuda");
  if (precision == TrainPrecision::Bf16 && distributed)
    throw TrainError("train.precision=bf16: a distributed run trains in fp32 (train.precision=fp32)");
  return precision;
}

CpuBf16Autocast::CpuBf16Autocast(bool on, WeightCache cache) : on_(on), cache_(cache) {
  if (!on_) return;
  was_enabled_ = at::autocast::is_cpu_enabled();
  was_dtype_ = at::autocast::get_autocast_cpu_dtype();
  at::autocast::set_cpu_enabled(true);
  at::autocast::set_autocast_cpu_dtype(at::kBFloat16);
  if (cache_ == WeightCache::Drop) at::autocast::increment_nesting();
}

CpuBf16Autocast::~CpuBf16Autocast() {
  if (!on_) return;
  if (cache_ == WeightCache::Drop && at::autocast::decrement_nesting() == 0) at::autocast::clear_cache();
  at::autocast::set_cpu_enabled(was_enabled_);
  at::autocast::set_autocast_cpu_dtype(was_dtype_);
}

}  // namespace hns
