#include "hns/learn/policy.hpp"

#include <ATen/autocast_mode.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "autocast.hpp"
#include "checkpoint.hpp"
#include "hns/data/dataset.hpp"
#include "hns/learn/errors.hpp"
#include "hns/learn/precision.hpp"
#include "hns/learn/samples.hpp"
#include "hns/util/files.hpp"
#include "int8.hpp"
#include "int8_calibration.hpp"

namespace hns {

struct LearnedPolicy::Impl {
  std::string path;
  CheckpointMeta meta;
  PolicyNet net{nullptr};
  torch::Device device{torch::kCPU};
  bool bf16 = false;
  // eval.precision = int8: the encoders quantised (the heads act in fp32).
  std::unique_ptr<Int8Encoder> int8, int8_mates;
  EncoderRanges ranges;  // what int8 was quantised with
};

namespace fs = std::filesystem;

namespace {

// The D_heuristic int8 calibrates on: eval.calibration, else the first heuristic
// dataset a stage of the policy's run trained on (its stages' inputs.txt).
std::string calibration_data(const Config& cfg, const std::string& where) {
  if (!cfg.eval.calibration.empty()) return cfg.eval.calibration;
  // The policy's run: a run folder (its policy.pt), or a checkpoint in its stages/<stage>/.
  const std::optional<std::string> run_folder = run_folder_of(where);
  if (const fs::path run = run_folder.value_or(""); run_folder && fs::is_directory(run / "stages")) {
    std::vector<fs::path> stages;
    for (const auto& e : fs::directory_iterator(run / "stages")) stages.push_back(e.path());
    std::sort(stages.begin(), stages.end());
    for (const fs::path& stage : stages) {
      std::ifstream in(stage / "inputs.txt");
      // Lines "kind path bytes".
      for (std::string line; std::getline(in, line);) {
        const size_t last = line.rfind(' ');
        if (line.rfind("heuristic ", 0) != 0 || last <= 10) continue;
        const std::string data = line.substr(10, last - 10);
        if (!fs::exists(data))
          throw TrainError(where + ": eval.precision=int8 calibrates on " + data + " (" +
                           (stage / "inputs.txt").string() + "), which is missing: set eval.calibration=DATASET (or keep the calibration in the run with hns quantize "
                           "before moving it)");
        return data;
      }
    }
  }
  throw TrainError(where +
                   ": eval.precision=int8 needs calibration data and no stage of its run names a "
                   "D_heuristic: set eval.calibration=DATASET");
}

// About eval.calibration_samples samples of episodes spread over the dataset (its
// settings in turn), drawn as training draws them.
SampleSet calibration_set(const std::string& data, const Config& cfg) {
  const DatasetReader reader(data);
  const size_t count = reader.episodes().size(), picks = std::min<size_t>(count, 16);
  std::vector<EpisodeRecord> records;
  long total = 0;
  for (size_t j = 0; j < picks; ++j) {
    records.push_back(reader.read(j * count / picks));
    total += count_samples(records.back(), cfg, 1.0);
  }
  const double subset = std::min(1.0, cfg.eval.calibration_samples / static_cast<double>(std::max(1L, total)));
  SampleSet set = samples_from_records(records, cfg, subset);
  if (set.size_n() == 0) throw TrainError(data + ": no samples to calibrate eval.precision=int8 on");
  return set;
}

// The ranges measured on the calibration set (eval.calibration, else the run's D_heuristic).
EncoderRanges measure_ranges(PolicyNetImpl& net, const Config& cfg, const std::string& where, int channels, int size) {
  EncoderRanges r;
  r.data = calibration_data(cfg, where);
  const SampleSet set = calibration_set(r.data, cfg);
  const auto n = static_cast<int64_t>(set.size_n());
  r.samples = n;
  r.own = measure_int8_ranges(*net.encoder, channels, size, set.stacks.data(), n);
  if (net.mates_encoder) r.mates = measure_int8_ranges(*net.mates_encoder, channels, size, set.stacks.data(), n);
  return r;
}

// The encoders quantised with the ranges kept beside the checkpoint, or (none kept,
// `measure`, or eval.calibration named) measured now.
void quantise_encoders(LearnedPolicy::Impl& p, const Config& cfg, const std::string& file, bool measure) {
  std::optional<EncoderRanges> kept;
  if (!measure && cfg.eval.calibration.empty()) kept = read_int8_calibration(file);
  p.ranges = kept ? *kept : measure_ranges(*p.net, cfg, p.path, p.meta.channels, p.meta.size);
  p.int8 = std::make_unique<Int8Encoder>(*p.net->encoder, p.meta.channels, p.meta.size, p.ranges.own);
  if (p.net->mates_encoder && p.ranges.mates)
    p.int8_mates = std::make_unique<Int8Encoder>(*p.net->mates_encoder, p.meta.channels, p.meta.size, *p.ranges.mates);
  else if (p.net->mates_encoder)
    throw TrainError(int8_calibration_file(file) + ": no ranges for the second encoder");
}

}  // namespace

LearnedPolicy::LearnedPolicy(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
// Autocast's cache would otherwise keep this policy's bf16 weights for the life
// of the thread (a Python session loading policy after policy); the policies
// still in use cast theirs again on their next batch.
LearnedPolicy::~LearnedPolicy() {
  if (impl_ && impl_->bf16) at::autocast::clear_cache();
}
const std::string& LearnedPolicy::path() const { return impl_->path; }
const std::string& LearnedPolicy::method() const { return impl_->meta.method; }

std::shared_ptr<LearnedPolicy> LearnedPolicy::load(const std::string& where, const Config& cfg) {
  return load(where, cfg, false);
}

std::shared_ptr<LearnedPolicy> LearnedPolicy::load(const std::string& where, const Config& cfg, bool measure_int8) {
  const std::string file = policy_file(where);
  check_device(cfg.train.device);
  auto impl = std::make_unique<Impl>();
  impl->path = where;
  impl->net = load_checkpoint(file, &impl->meta);
  const auto& m = impl->meta;
  check_input_spec(m, cfg.observation, file);
  if (m.outputs != 2)
    throw TrainError(file + ": stage '" + m.stage + "' predicts " + std::to_string(m.outputs) +
                     " values, not a position: use the run's policy.pt");
  impl->device = torch::Device(cfg.train.device == DeviceKind::Cuda ? torch::kCUDA : torch::kCPU);
  impl->bf16 = cfg.eval.precision == ActPrecision::Bf16;
  if (impl->bf16 && impl->device.is_cuda())
    throw TrainError("eval.precision=bf16 runs on the cpu only; use fp32 with train.device=cuda");
  const bool int8 = cfg.eval.precision == ActPrecision::Int8;
  if (int8 && impl->device.is_cuda())
    throw TrainError("eval.precision=int8 runs on the cpu only; use fp32 with train.device=cuda");
  if (int8 && !int8_built())
    throw TrainError("eval.precision=int8: this build has no oneDNN (install libdnnl-dev and rebuild)");
  // Without avx512_bf16 (or AMX) oneDNN emulates bf16: 23x slower than fp32 on an
  // AVX2-only EPYC (hns bench infer). Said once; the choice stays the user's (results differ).
  static bool warned = false;
  if (impl->bf16 && !warned && !cpu_has_bf16()) {
    warned = true;
    std::fprintf(stderr,
                 "hns: warning: eval.precision=bf16 on a CPU without avx512_bf16 is emulated and much slower "
                 "than fp32 (hns bench infer measures both)\n");
  }
  impl->net->to(impl->device);
  // Weights in the layout of the channels-last inputs predict() builds.
  if (impl->device.is_cpu()) to_channels_last(*impl->net);
  impl->net->eval();
  if (cfg.eval.small_convs == SmallConvs::Dense) impl->net->prepare_small_inputs(m.size);
  if (int8) quantise_encoders(*impl, cfg, file, measure_int8);
  return std::shared_ptr<LearnedPolicy>(new LearnedPolicy(std::move(impl)));
}

std::vector<std::string> write_int8_calibrations(const std::string& run, const Config& cfg) {
  std::vector<std::string> written;
  if (!int8_built()) return written;
  std::vector<std::string> checkpoints;
  if (fs::exists(fs::path(run) / "policy.pt")) checkpoints.push_back((fs::path(run) / "policy.pt").string());
  if (fs::is_directory(fs::path(run) / "stages")) {
    std::vector<std::string> stages;
    for (const auto& e : fs::directory_iterator(fs::path(run) / "stages"))
      if (fs::exists(e.path() / "best.pt")) stages.push_back((e.path() / "best.pt").string());
    std::sort(stages.begin(), stages.end());
    checkpoints.insert(checkpoints.end(), stages.begin(), stages.end());
  }
  Config int8 = cfg;
  int8.eval.precision = ActPrecision::Int8;
  int8.train.device = DeviceKind::Cpu;
  for (const std::string& file : checkpoints) {
    CheckpointMeta meta;
    load_checkpoint(file, &meta);
    if (meta.outputs != 2) continue;  // a team or teammate stage: it never acts
    const auto policy = LearnedPolicy::load(file, int8, true);
    write_int8_calibration(file, policy->impl_->ranges);
    written.push_back(int8_calibration_file(file));
  }
  return written;
}

Vec2 waypoint_of(const Vec2& output, const Vec2& position, Targets targets, double direction_step) {
  if (targets == Targets::Relative) return position + output;
  if (targets != Targets::Direction) return output;
  // A direction is followed direction_step along it (the paper's robots: 0.5 m).
  const double n = output.norm();
  return n > 1e-6 ? Vec2(position + output * (direction_step / n)) : position;
}

int LearnedPolicy::input_channels() const { return impl_->meta.channels; }
int LearnedPolicy::input_size() const { return impl_->meta.size; }

std::vector<Vec2> LearnedPolicy::predict(const uint8_t* stacks, const std::vector<Vec2>& positions) {
  torch::InferenceMode inference;
  const auto& m = impl_->meta;
  const int n = static_cast<int>(positions.size());
  // Channels-last input: oneDNN's convolutions ran ~1.2x faster on it (fp32, 32 x 32, batch 128).
  torch::Tensor out;
  PolicyNetImpl& net = *impl_->net;
  if (impl_->int8) {
    // The quantised encoders' features, then the fp32 heads as forward() composes them.
    torch::Tensor features = impl_->int8->forward(stacks, n);
    if (net.kind == NetKind::PeN)
      features = torch::cat({features, net.mates_head(impl_->int8_mates->forward(stacks, n))}, 1);
    if (net.kind == NetKind::PeH) features = torch::cat({features, impl_->int8_mates->forward(stacks, n)}, 1);
    out = net.head_forward(features);
  } else {
    const torch::Tensor input = to_input(stacks, n, m.channels, m.size, impl_->device, true);
    const CpuBf16Autocast autocast(impl_->bf16, CpuBf16Autocast::WeightCache::Keep);
    out = net.forward(input);
  }
  out = out.to(torch::kCPU, torch::kFloat32).contiguous();
  std::vector<Vec2> targets(n);
  const float* p = out.data_ptr<float>();
  for (int i = 0; i < n; ++i)
    targets[i] = waypoint_of(Vec2(p[2 * i], p[2 * i + 1]), positions[i], m.targets, m.direction_step);
  return targets;
}

PolicyLoader learned_policy_loader(const Config& cfg) {
  return [cfg](const std::string& run) -> std::shared_ptr<SeekerPolicy> {
    set_torch_threads(cfg.train.threads);
    return LearnedPolicy::load(run, cfg);
  };
}

}  // namespace hns
