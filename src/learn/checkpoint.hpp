#pragma once
// Checkpoint files: the model's parameters plus a JSON header naming the method,
// stage, network shape and input spec, checked on load.
#include <nlohmann/json.hpp>
#include <string>

#include "hns/config/config.hpp"
#include "hns/learn/model.hpp"

namespace hns {

struct CheckpointMeta {
  std::string method, stage;
  NetKind kind = NetKind::Single;
  int outputs = 2;
  int frames = 5, size = 64, channels = 20, frame_spacing = 5;
  Targets targets = Targets::World;  // world positions, offsets from the seeker (relative), or direction
  double direction_step = 0.5;    // m, targets = direction: the waypoint's distance along it
  int epoch = 0;
  double best_val = 0.0;
  nlohmann::json to_json() const;
  static CheckpointMeta from_json(const nlohmann::json& j);
};

void save_checkpoint(const std::string& path, PolicyNet& net, const CheckpointMeta& meta);
// The checkpoint file's bytes, serialised in memory (written by the caller).
std::string checkpoint_bytes(PolicyNet& net, const CheckpointMeta& meta);
// Reads only the header.
CheckpointMeta read_checkpoint_meta(const std::string& path);
// Builds the network the header describes and loads its parameters.
PolicyNet load_checkpoint(const std::string& path, CheckpointMeta* meta_out = nullptr);

// A run folder's final policy (its policy.pt), or the checkpoint file itself.
std::string policy_file(const std::string& run_or_checkpoint);
// Throws TrainError unless the checkpoint was trained on this observation spec.
void check_input_spec(const CheckpointMeta& meta, const ObservationConfig& obs, const std::string& file);

// Copies parameters and buffers of src into dst (same structure).
void copy_parameters(torch::nn::Module& dst, const torch::nn::Module& src);

}  // namespace hns
