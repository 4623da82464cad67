#pragma once
// `hns train`: every stage of a method, with checkpoints, metrics and resume.
//
// Stages per method (learning.md "Methods"):
//   il          il
//   il-long     il-long
//   il-ft       il, ft                    (ft: frozen encoder, head on D_human 0.5/0.5)
//   il-long-ft  il-long, ft
//   pe-t        team, pe-t-head, [ft]      (team: 8 outputs; pe-t-head: new head on its frozen encoder)
//   pe-n        mates, pe-n, [ft]          (mates: 6 outputs = network A; pe-n: B with A's predictions)
//   pe-h        il-long, mates, pe-h-head, [ft]
// No torch in this header: the CLI builds without LibTorch includes.
#include <optional>
#include <string>
#include <vector>

#include "hns/config/config.hpp"
#include "hns/learn/errors.hpp"

namespace hns {

// Data-parallel training over c10d (Gloo): world_size processes, each with the
// whole network and its part of every batch; rank 0 writes the run folder.
struct DistSpec {
  int world_size = 1;
  int rank = 0;
  std::string master_addr = "127.0.0.1";
  int master_port = 29500;
  double timeout_s = 120;  // for the rendezvous and every collective
  bool external_store = false;  // the launcher hosts the store (torchrun's static rendezvous)
  bool active() const { return world_size > 1; }
  bool writer() const { return rank == 0; }
};

struct TrainRequest {
  Config cfg;
  std::vector<std::string> overrides;   // stored in overrides.yaml
  std::vector<std::string> heuristic;   // D_heuristic files
  std::vector<std::string> human;       // D_human file(s)
  std::string out;                      // run folder
  std::vector<std::string> from;        // reuse finished stages of these runs (first match wins)
  bool resume = false;
  bool no_finetune = false;             // a PE method's D_heuristic stages only, said explicitly
  DistSpec dist;
};

// The stage names of a method (with or without fine-tuning data).
std::vector<std::string> method_stages(Method method, bool with_human);

// Throws TrainError when the request cannot make the method's result (a fine-tuning
// method without D_human, ...); train() checks it too, before writing anything.
void check_train_request(const TrainRequest& request);

// Runs every stage; returns the path of the final policy checkpoint.
std::string train(const TrainRequest& request);

// The learning rate at step `step` of a stage's `total` (train.lr_schedule:
// constant, or cosine from train.lr to 0).
// `base` is the stage's rate (fine-tuning: train.finetune_lr where set), train.lr when negative.
double scheduled_lr(const TrainConfig& t, long step, long total, double base = -1);

// A checkpoint's header (method, stage, network, input spec, epoch, best
// validation loss) as one line of JSON; throws TrainError for a file that is not one.
std::string checkpoint_summary(const std::string& path);

}  // namespace hns
