#pragma once
// Training's arithmetic (train.precision): fp32, or bf16 mixed precision on the CPU
// (convolutions and matrix products in bfloat16 through LibTorch's CPU autocast;
// master weights, Adam's state, BatchNorm's statistics and the loss in fp32).
// No LibTorch here: the CLI asks it too.
#include <string>

#include "hns/config/choices.hpp"

namespace hns {

// Whether this CPU computes bf16 dot products in hardware (avx512_bf16 or AMX):
// elsewhere oneDNN emulates bf16, slower than fp32.
bool cpu_has_bf16();

// fp32 or bf16 for train.precision: auto is bf16 where the CPU has bf16 hardware.
TrainPrecision resolve_precision(TrainPrecision precision);

// The one line said when bf16 is asked for on a CPU that would emulate it (empty
// where the CPU has the hardware, or for fp32).
std::string bf16_emulation_warning(TrainPrecision resolved);

}  // namespace hns
