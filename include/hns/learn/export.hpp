#pragma once
// `hns export --format robomimic`: the training samples of hns train as robomimic's
// HDF5 layout, so a PyTorch user trains from them with h5py alone.
//
//   /data                 attrs total, env_args (JSON), hns_config (YAML), target,
//                         targets, action_scale, actions_clipped, horizon,
//                         relative_targets, frames, size
//   /data/demo_<k>        one (episode, seeker), in episode then seeker order;
//                         attrs num_samples, episode, seeker, episode_seed
//     obs/frame_<f>       uint8 [T, size, size, 3]  frame f of the stack (0 oldest),
//                                                  a robomimic rgb key (H, W, C)
//     obs/frame_<f>_self  uint8 [T, size, size, 1]  its own-disc mask (255 on the disc)
//     obs/pose   float32 [T, 3]                    x, y, yaw of the seeker at t
//     next_obs/  frame_<f>, frame_<f>_self, pose   the same at t + 1
//     human      uint8 [T]                         1 where a human drove it
//     step       int32 [T]                         the decision step t
//     actions    float32 [T, 2]                    the target (as hns train) / action_scale,
//                                                  in [-1, 1] (robomimic's convention)
//     rewards    float32 [T]                       captures of the step (team)
//     dones      uint8 [T]                         1 at the last sample
//   /mask/train, /mask/valid  demo names, split by episode exactly as hns train
//
// The policy's input is the channels of frames 0..F-1, each frame's 3 colours
// then its mask: stack[4f + c] = frame_<f>[..., c], stack[4f + 3] = frame_<f>_self.
// The samples are those hns train draws (train.subset, perturbed windows left
// out), so T counts kept samples and a demo may skip steps (step says which).
// No torch in this header.
#include <string>
#include <vector>

#include "hns/config/config.hpp"

namespace hns {

struct RobomimicOptions {
  std::string target = "long";  // il (train.horizon_il) or long (train.horizon_long)
  bool metres = false;          // actions in metres, unscaled (action_scale 1)
};

struct RobomimicSummary {
  int demos = 0, train = 0, valid = 0;
  long samples = 0, clipped = 0;
  double action_scale = 1.0;
};

// Writes OUT.partial and renames it when complete.
RobomimicSummary export_robomimic(const std::vector<std::string>& datasets, const std::string& out, const Config& cfg,
                                  const RobomimicOptions& options);

}  // namespace hns
