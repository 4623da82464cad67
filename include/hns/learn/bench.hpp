#pragma once
// `hns bench train`: policy-network training and inference samples/s, end to end
// from a dataset on disk (frames drawn, stacked, batched) to optimizer steps.
#include <string>
#include <vector>

#include "hns/config/config.hpp"

namespace hns {

struct TrainBenchResult {
  int size = 0;
  bool bf16 = false;           // train.precision = bf16: the steps under CPU autocast
  long samples = 0;            // samples rendered into the cache
  double render_seconds = 0;   // dataset -> frame stacks
  long trained = 0;            // samples through optimizer steps
  double train_seconds = 0;    // batching + forward + backward + step
  double network_seconds = 0;  // the same steps again on prepared batches
  long inferred = 0;
  double infer_seconds = 0;
  double render_per_s() const { return samples / render_seconds; }
  double train_per_s() const { return trained / train_seconds; }
  double network_per_s() const { return trained / network_seconds; }
  double infer_per_s() const { return inferred / infer_seconds; }
  // --samples stream: the same steps on batches from a stream of the dataset
  // (rendered by its worker threads meanwhile), and one pass of the stream alone.
  long stream_trained = 0, stream_rendered = 0;
  double stream_train_seconds = 0, stream_render_seconds = 0;
  double stream_train_per_s() const { return stream_trained / stream_train_seconds; }
  double stream_render_per_s() const { return stream_rendered / stream_render_seconds; }
  // Every trained sample also had to be drawn once.
  double end_to_end_per_s() const { return trained / (train_seconds + trained / render_per_s()); }
  // The end-to-end pass step by step: batch assembly (fill) and the optimizer step.
  // A step is "warm" from the third on: the first two build oneDNN's primitives,
  // Adam's state and the first buffers (page faults).
  std::vector<double> fill_seconds, step_seconds;
  double warm_step_seconds() const;  // median of the warm steps' fill + step
  double warm_fill_seconds() const;  // median of the warm steps' fill
  double cold_extra_seconds() const;  // what the first two steps took beyond two warm ones
  long batch() const { return step_seconds.empty() ? 0 : trained / static_cast<long>(step_seconds.size()); }
  double warm_per_s() const { return batch() / warm_step_seconds(); }
};

TrainBenchResult bench_train(const Config& cfg, const std::string& data, int size, int steps, int max_episodes,
                             bool stream = false, bool bf16 = false);

// `hns bench infer`: a trained policy acting on a dataset's frame stacks, in fp32,
// bf16 and int8 (eval.precision), and how far from fp32's each puts its targets.
struct InferBenchResult {
  long samples = 0;           // stacks fed to each precision, batch by batch
  double fp32_per_s = 0, bf16_per_s = 0;
  double mean_gap_m = 0, max_gap_m = 0;  // |target_bf16 - target_fp32|
  // fp32 (small_convs = dense) against fp32 with eval.small_convs = kernels, and
  // the largest |target - target_fp32| between the two.
  double fp32_direct_per_s = 0, direct_max_gap_m = 0;
  // int8 (calibrated on the run's D_heuristic, or eval.calibration): rate and
  // |target_int8 - target_fp32|; measured only where the build has oneDNN.
  bool int8 = false;
  double int8_per_s = 0, int8_mean_gap_m = 0, int8_max_gap_m = 0;
};

InferBenchResult bench_infer(const Config& cfg, const std::string& policy, const std::string& data, int batch,
                             int max_episodes);

}  // namespace hns
