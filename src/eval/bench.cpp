#include "hns/eval/bench.hpp"

#include <chrono>

#include "hns/policy/episode.hpp"

namespace hns {

SimBenchResult bench_sim(const SimConfig& cfg, const Setting& setting, int episodes, int seed) {
  SimBenchResult result;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < episodes; ++i) {
    Episode episode(cfg, setting, episode_seed(SeedPurpose::Bench, seed, i), i);
    while (!episode.done()) episode.step();
    result.physics_steps += episode.world().physics_steps();
    result.simulated_seconds += episode.world().time();
  }
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace hns
