#include "hns/learn/bench.hpp"

#include <chrono>
#include <thread>

#include "hns/data/dataset.hpp"
#include "hns/learn/model.hpp"
#include "hns/learn/samples.hpp"

namespace hns {

TrainBenchResult bench_train(const Config& base, const std::string& data, int size, int steps, int max_episodes) {
  using Clock = std::chrono::steady_clock;
  Config cfg = base;
  cfg.observation.size = size;
  set_torch_threads(cfg.train.threads);
  TrainBenchResult r;
  r.size = size;

  // Dataset on disk -> frame stacks in memory.
  DatasetReader reader(data);
  std::vector<EpisodeRecord> records;
  for (size_t i = 0; i < reader.episodes().size() && static_cast<int>(i) < max_episodes; ++i) records.push_back(reader.read(i));
  auto t0 = Clock::now();
  const SampleSet set = samples_from_records(records, cfg, cfg.train.subset);
  r.render_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  r.samples = static_cast<long>(set.size_n());
  if (set.size_n() == 0) return r;

  // Batches -> optimizer steps of the IL-Long network.
  torch::manual_seed(0);
  PolicyNet net(NetKind::Single, set.frames * 4, 2);
  torch::optim::Adam optimizer(net->parameters(), torch::optim::AdamOptions(cfg.train.lr));
  const int batch = cfg.train.batch;
  std::vector<uint8_t> buffer(static_cast<size_t>(batch) * set.stack_bytes);
  torch::Tensor targets = torch::empty({batch, 2});
  auto fill = [&](int step) {
    for (int i = 0; i < batch; ++i) {
      const size_t k = (static_cast<size_t>(step) * batch + i * 7919) % set.size_n();
      std::memcpy(buffer.data() + i * set.stack_bytes, set.stack(k), set.stack_bytes);
      targets[i][0] = set.targets[k].own_long[0];
      targets[i][1] = set.targets[k].own_long[1];
    }
    return to_input(buffer.data(), batch, set.frames * 4, size, torch::kCPU);
  };
  net->train();
  fill(0);  // warm-up allocations
  t0 = Clock::now();
  for (int step = 0; step < steps; ++step) {
    const torch::Tensor loss = torch::mse_loss(net->forward(fill(step)), targets);
    optimizer.zero_grad();
    loss.backward();
    optimizer.step();
  }
  r.train_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  r.trained = static_cast<long>(steps) * batch;

  // Inference: batched forward passes in eval mode.
  torch::NoGradGuard no_grad;
  net->eval();
  t0 = Clock::now();
  for (int step = 0; step < steps; ++step) net->forward(fill(step));
  r.infer_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  r.inferred = static_cast<long>(steps) * batch;
  return r;
}

}  // namespace hns
