#pragma once
// `hns bench sim`: physics steps per second of heuristic teams on one core.
#include <string>

#include "hns/config/config.hpp"

namespace hns {

struct SimBenchResult {
  long physics_steps = 0;
  double wall_seconds = 0.0;
  double simulated_seconds = 0.0;
  double steps_per_second() const { return physics_steps / wall_seconds; }
  double realtime_factor() const { return simulated_seconds / wall_seconds; }
};

// Runs `episodes` heuristic episodes of `setting` on the calling thread.
SimBenchResult bench_sim(const SimConfig& cfg, const Setting& setting, int episodes, int seed);

}  // namespace hns
