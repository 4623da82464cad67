#include "hns/learn/bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <thread>

#include "forward.hpp"
#include "hns/data/dataset.hpp"
#include "hns/learn/model.hpp"
#include "hns/learn/policy.hpp"
#include "hns/learn/samples.hpp"
#include "int8.hpp"
#include "autocast.hpp"
#include "stream.hpp"

namespace hns {

namespace {

// The first max_episodes episodes of a dataset.
std::vector<EpisodeRecord> first_episodes(const std::string& data, int max_episodes) {
  DatasetReader reader(data);
  std::vector<EpisodeRecord> records;
  for (size_t i = 0; i < reader.episodes().size() && static_cast<int>(i) < max_episodes; ++i)
    records.push_back(reader.read(i));
  return records;
}

}  // namespace

namespace {

// The same steps with batches drawn from a stream of the dataset's first episodes
// (rendered on its worker threads while the network trains), and a pass of the
// stream alone: its render rate.
void bench_stream(const Config& cfg, const std::string& data, int steps, int max_episodes,
                  const std::function<void(const torch::Tensor&, const torch::Tensor&)>& train_step,
                  TrainBenchResult& r) {
  using Clock = std::chrono::steady_clock;
  EpisodeCatalog catalog = catalog_episodes({data}, cfg, cfg.train.subset);
  if (static_cast<int>(catalog.episodes.size()) > max_episodes) catalog.episodes.resize(max_episodes);
  SampleStream stream(catalog, catalog.episodes, cfg, cfg.train.subset, cfg.train.buffer_samples,
                      cfg.train.stream_workers);
  const int batch = cfg.train.batch;
  auto t0 = Clock::now();
  stream.for_each_batch(1, true, batch, [&](const SampleSet& b) {
    r.stream_rendered += static_cast<long>(b.size_n());
    return true;
  });
  r.stream_render_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  t0 = Clock::now();
  for (uint64_t pass = 2; r.stream_trained < static_cast<long>(steps) * batch; ++pass)
    stream.for_each_batch(pass, true, batch, [&](const SampleSet& b) {
      torch::Tensor targets = torch::empty({static_cast<long>(b.size_n()), 2});
      for (size_t i = 0; i < b.size_n(); ++i)
        std::memcpy(targets.data_ptr<float>() + 2 * i, b.targets[i].own_long, 2 * sizeof(float));
      train_step(gather_input(b, all_of(b), torch::kCPU, true), targets);
      r.stream_trained += static_cast<long>(b.size_n());
      return r.stream_trained < static_cast<long>(steps) * batch;
    });
  r.stream_train_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

namespace {

double median_from(std::vector<double> v, size_t first) {
  if (v.size() <= first) return std::nan("");
  v.erase(v.begin(), v.begin() + static_cast<long>(first));
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<double> step_totals(const TrainBenchResult& r) {
  std::vector<double> t(r.step_seconds.size());
  for (size_t i = 0; i < t.size(); ++i) t[i] = r.fill_seconds[i] + r.step_seconds[i];
  return t;
}

}  // namespace

double TrainBenchResult::warm_step_seconds() const { return median_from(step_totals(*this), 2); }
double TrainBenchResult::warm_fill_seconds() const { return median_from(fill_seconds, 2); }
double TrainBenchResult::cold_extra_seconds() const {
  const std::vector<double> t = step_totals(*this);
  return t.size() < 3 ? std::nan("") : t[0] + t[1] - 2 * warm_step_seconds();
}

TrainBenchResult bench_train(const Config& base, const std::string& data, int size, int steps, int max_episodes,
                             bool stream, bool bf16) {
  using Clock = std::chrono::steady_clock;
  Config cfg = base;
  cfg.observation.size = size;
  set_torch_threads(cfg.train.threads);
  TrainBenchResult r;
  r.size = size;
  r.bf16 = bf16;

  // Dataset on disk -> frame stacks in memory.
  const std::vector<EpisodeRecord> records = first_episodes(data, max_episodes);
  auto t0 = Clock::now();
  const SampleSet set = samples_from_records(records, cfg, cfg.train.subset);
  r.render_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  r.samples = static_cast<long>(set.size_n());
  if (set.size_n() == 0) return r;

  // Batches -> optimizer steps of the IL-Long network, as hns train gathers them.
  torch::manual_seed(0);
  PolicyNet net(NetKind::Single, set.frames * 4, 2);
  prepare_for_training(net, torch::kCPU, size, cfg.train.small_convs == SmallConvs::Dense);  // as hns train
  torch::optim::Adam optimizer(net->parameters(), torch::optim::AdamOptions(cfg.train.lr));
  const int batch = cfg.train.batch;
  std::vector<const uint8_t*> stacks(batch);
  auto fill = [&](int step) {
    torch::Tensor targets = torch::empty({batch, 2});
    for (int i = 0; i < batch; ++i) {
      const size_t k = (static_cast<size_t>(step) * batch + i * 7919) % set.size_n();
      stacks[i] = set.stack(k);
      std::memcpy(targets.data_ptr<float>() + 2 * i, set.targets[k].own_long, 2 * sizeof(float));
    }
    return std::make_pair(to_input(stacks, set.frames * 4, size, torch::kCPU, true), targets);
  };
  // As hns train steps: the forward pass under train.precision, the loss in fp32.
  const auto train_step = [&](const torch::Tensor& x, const torch::Tensor& y) {
    torch::Tensor out;
    {
      const TrainAutocast autocast(bf16);
      out = as_fp32(net->forward(x));
    }
    const torch::Tensor loss = torch::mse_loss(out, y);
    optimizer.zero_grad();
    loss.backward();
    optimizer.step();
  };
  net->train();
  fill(0);  // warm-up allocations
  std::vector<std::pair<torch::Tensor, torch::Tensor>> batches;
  t0 = Clock::now();
  for (int step = 0; step < steps; ++step) {
    // Each step's two parts timed: batch assembly, then forward + backward + update.
    const auto s0 = Clock::now();
    batches.push_back(fill(step));
    const auto s1 = Clock::now();
    train_step(batches.back().first, batches.back().second);
    r.fill_seconds.push_back(std::chrono::duration<double>(s1 - s0).count());
    r.step_seconds.push_back(std::chrono::duration<double>(Clock::now() - s1).count());
  }
  r.train_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  r.trained = static_cast<long>(steps) * batch;
  // The network alone: the same batches again, prepared, as scripts/bench_pytorch.py
  // times PyTorch's (after its end-to-end pass, so both are warm).
  t0 = Clock::now();
  for (const auto& [x, y] : batches) train_step(x, y);
  r.network_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  if (stream) bench_stream(cfg, data, steps, max_episodes, train_step, r);

  // Inference: batched forward passes in eval mode.
  torch::NoGradGuard no_grad;
  net->eval();
  t0 = Clock::now();
  for (int step = 0; step < steps; ++step) {
    const torch::Tensor x = fill(step).first;
    const TrainAutocast autocast(bf16);
    net->forward(x);
  }
  r.infer_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  r.inferred = static_cast<long>(steps) * batch;
  return r;
}

namespace {

// Every stack of the set through the policy in batches: the targets and the seconds.
std::pair<std::vector<Vec2>, double> act_on(LearnedPolicy& policy, const SampleSet& set, int batch) {
  std::vector<Vec2> targets;
  const auto t0 = std::chrono::steady_clock::now();
  for (size_t first = 0; first < set.size_n(); first += batch) {
    const size_t n = std::min(set.size_n() - first, static_cast<size_t>(batch));
    const std::vector<Vec2> at(n, Vec2::Zero());
    const std::vector<Vec2> out = policy.predict(set.stack(first), at);
    targets.insert(targets.end(), out.begin(), out.end());
  }
  return {targets, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()};
}

}  // namespace

InferBenchResult bench_infer(const Config& base, const std::string& policy, const std::string& data, int batch,
                             int max_episodes) {
  set_torch_threads(base.train.threads);
  const SampleSet set = samples_from_records(first_episodes(data, max_episodes), base, 1.0);
  InferBenchResult r;
  r.samples = static_cast<long>(set.size_n());
  if (set.size_n() == 0) return r;
  Config fp32 = base;
  fp32.eval.precision = ActPrecision::Fp32;
  fp32.eval.small_convs = SmallConvs::Dense;
  Config bf16 = fp32, kernels = fp32;
  bf16.eval.precision = ActPrecision::Bf16;
  kernels.eval.small_convs = SmallConvs::Kernels;
  auto exact = LearnedPolicy::load(policy, fp32);
  auto direct = LearnedPolicy::load(policy, kernels);
  auto fast = LearnedPolicy::load(policy, bf16);
  // Warm-up: oneDNN builds its kernels on the first passes.
  act_on(*exact, set, batch);
  act_on(*direct, set, batch);
  act_on(*fast, set, batch);
  const auto [ref, fp32_s] = act_on(*exact, set, batch);
  const auto [plain, direct_s] = act_on(*direct, set, batch);
  const auto [got, bf16_s] = act_on(*fast, set, batch);
  if ((r.int8 = int8_built())) {
    Config int8 = fp32;
    int8.eval.precision = ActPrecision::Int8;
    auto quantised = LearnedPolicy::load(policy, int8);
    act_on(*quantised, set, batch);
    const auto [coarse, int8_s] = act_on(*quantised, set, batch);
    r.int8_per_s = r.samples / int8_s;
    for (size_t i = 0; i < ref.size(); ++i) {
      const double gap = (coarse[i] - ref[i]).norm();
      r.int8_mean_gap_m += gap / ref.size();
      r.int8_max_gap_m = std::max(r.int8_max_gap_m, gap);
    }
  }
  r.fp32_per_s = r.samples / fp32_s;
  r.fp32_direct_per_s = r.samples / direct_s;
  r.bf16_per_s = r.samples / bf16_s;
  for (size_t i = 0; i < ref.size(); ++i) {
    r.direct_max_gap_m = std::max(r.direct_max_gap_m, (plain[i] - ref[i]).norm());
    const double gap = (got[i] - ref[i]).norm();
    r.mean_gap_m += gap / ref.size();
    r.max_gap_m = std::max(r.max_gap_m, gap);
  }
  return r;
}

}  // namespace hns
