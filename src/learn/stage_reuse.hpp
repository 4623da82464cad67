#pragma once
// A finished stage of another run (train --from) is reused where it was trained the
// same way on the same files: its config (but for the keys that do not shape it) and
// its datasets (stages/NAME/inputs.txt) must match.
#include <optional>
#include <string>

#include "hns/learn/train.hpp"
#include "methods.hpp"

namespace hns {

// The datasets a stage learned from, one "kind path bytes" line each.
std::string stage_inputs(const TrainRequest& r, StageId stage);

// The stage folder of the first --from run that finished this stage like this run would.
std::optional<std::string> finished_elsewhere(const TrainRequest& r, StageId stage);

}  // namespace hns
