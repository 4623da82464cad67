#pragma once
// What the learning module throws, and the device check every LibTorch entry point
// makes first. No torch in this header.
#include <stdexcept>
#include <string>

#include "hns/config/choices.hpp"

namespace hns {

// A request the learning module cannot carry out (bad input, a wrong checkpoint, a
// device this build lacks): the CLI prints its message as one line.
struct TrainError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws TrainError unless the device can be used (cpu, or cuda with CUDA).
void check_device(DeviceKind device);

}  // namespace hns
