#pragma once
// `hns collect`: heuristic-team episodes into an hns dataset, crash-safe and resumable.
#include <string>

#include "hns/config/config.hpp"
#include "hns/sim/rng.hpp"
#include "hns/sim/setting.hpp"

namespace hns {

// Episodes of different settings draw from different seed streams of one run seed.
inline uint64_t setting_run_seed(uint64_t run_seed, const Setting& s) {
  return derive_seed(run_seed, static_cast<uint64_t>(s.seekers * 100 + s.hiders));
}

struct CollectSummary {
  int written = 0;   // episodes simulated and written by this call
  int skipped = 0;   // already complete in a resumed file
  int successes = 0; // among written
};

// Collects cfg.collect.{settings, episodes, seed} into `out`. With `resume`, keeps
// the complete episodes of an interrupted file made with the same config.
CollectSummary collect(const Config& cfg, const std::string& out, bool resume);

}  // namespace hns
