#pragma once
// Learned policies as they act: a run or checkpoint loaded behind the batched
// SeekerPolicy interface the episode runner (eval/runner.hpp) plays with.
//
// No torch in this header.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hns/config/config.hpp"
#include "hns/policy/seeker_policy.hpp"

namespace hns {

// The waypoint a network output means: a world position (targets = world), an offset
// from the seeker (relative), or a direction followed direction_step metres (direction).
Vec2 waypoint_of(const Vec2& output, const Vec2& position, Targets targets, double direction_step);

class LearnedPolicy : public SeekerPolicy {
 public:
  // A run folder (its policy.pt) or a checkpoint file. Throws TrainError when the
  // checkpoint's input spec (frames, size) does not match cfg.observation.
  // cfg.eval.small_convs = dense: the encoders' convolutions on inputs of at most
  // 2 x 2 pixels run as dense matrix products (model.hpp DenseConv).
  // eval.precision = int8 quantises the encoders with the ranges kept beside the
  // checkpoint (CHECKPOINT.int8.json), else measured on the run's D_heuristic;
  // `measure_int8` measures them even where kept ones exist.
  static std::shared_ptr<LearnedPolicy> load(const std::string& run_or_checkpoint, const Config& cfg);
  static std::shared_ptr<LearnedPolicy> load(const std::string& run_or_checkpoint, const Config& cfg,
                                             bool measure_int8);
  ~LearnedPolicy() override;
  struct Impl;  // policy.cpp

  const std::string& path() const;
  const std::string& method() const;
  // The input it was trained on: stacks of channels x size x size.
  int input_channels() const;
  int input_size() const;
  // n stacks (uint8 [n, frames*4, size, size]) of seekers now at `positions`
  // -> n world positions (a policy trained on relative targets adds them back).
  std::vector<Vec2> predict(const uint8_t* stacks, const std::vector<Vec2>& positions) override;

 private:
  friend std::vector<std::string> write_int8_calibrations(const std::string& run, const Config& cfg);
  explicit LearnedPolicy(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// eval.precision=int8's calibration of every acting checkpoint of a run (its
// policy.pt and each stage's best.pt that predicts a position), measured on its
// D_heuristic (or eval.calibration) and kept beside each: the run then plays int8
// without its data, with the bytes it played before. Returns the files written
// (none in a build without oneDNN).
std::vector<std::string> write_int8_calibrations(const std::string& run, const Config& cfg);

// Loads runs for parse_team (policy/seeker_policy.hpp), with the torch threads
// cfg.train.threads names.
PolicyLoader learned_policy_loader(const Config& cfg);

}  // namespace hns
