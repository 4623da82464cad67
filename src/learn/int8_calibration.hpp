#pragma once
// eval.precision=int8's activation ranges kept beside a checkpoint
// (CHECKPOINT.int8.json), written when a run is trained (or by `hns quantize`), so a
// run folder plays int8 without the D_heuristic it was calibrated on. A file is
// valid for one checkpoint's exact bytes (their size and FNV-1a).
#include <optional>
#include <string>

#include "int8.hpp"

namespace hns {

struct EncoderRanges {
  Int8Ranges own;
  std::optional<Int8Ranges> mates;  // PE-N/PE-H's second encoder
  std::string data;                 // the dataset they were measured on
  long samples = 0;
};

std::string int8_calibration_file(const std::string& checkpoint);
// The ranges kept for `checkpoint`; none when there is no file or it belongs to
// other bytes (a retrained checkpoint).
std::optional<EncoderRanges> read_int8_calibration(const std::string& checkpoint);
// Written atomically beside the checkpoint.
void write_int8_calibration(const std::string& checkpoint, const EncoderRanges& ranges);

}  // namespace hns
