#pragma once
// `hns export --format robomimic`: the training samples of hns train as robomimic's
// HDF5 layout, so a PyTorch user trains from them with h5py alone.
//
//   /data                 attrs total, env_args (JSON), hns_config (YAML), target,
//                         horizon, relative_targets, frames, size
//   /data/demo_<k>        one (episode, seeker), in episode then seeker order;
//                         attrs num_samples, episode, seeker, episode_seed
//     obs/stack  uint8 [T, frames*4, size, size]   the policy input
//     obs/pose   float32 [T, 3]                    x, y, yaw of the seeker at t
//     obs/human  uint8 [T]                         1 where a human drove it
//     actions    float32 [T, 2]                    the chosen target (as hns train)
//     rewards    float32 [T]                       captures of the step (team)
//     dones      uint8 [T]                         1 at the last sample
//     obs/step   int32 [T]                         the decision step t
//   /mask/train, /mask/valid  demo names, split by episode exactly as hns train
//
// The samples are those hns train draws (train.subset, perturbed windows left
// out), so T counts kept samples and a demo may skip steps (obs/step says which).
// No torch in this header.
#include <string>
#include <vector>

#include "hns/config/config.hpp"

namespace hns {

struct RobomimicSummary {
  int demos = 0, train = 0, valid = 0;
  long samples = 0;
};

// target: "il" (train.horizon_il) or "long" (train.horizon_long). Writes OUT.partial
// and renames it when complete.
RobomimicSummary export_robomimic(const std::vector<std::string>& datasets, const std::string& out, const Config& cfg,
                                  const std::string& target);

}  // namespace hns
