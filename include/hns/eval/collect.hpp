#pragma once
// `hns collect`: a team's episodes into an hns dataset, crash-safe and resumable.
#include <functional>
#include <string>
#include <vector>

#include "hns/config/config.hpp"
#include "hns/policy/seeker_policy.hpp"
#include "hns/sim/rng.hpp"
#include "hns/config/setting.hpp"
#include "hns/sim/trajectory.hpp"

namespace hns {

// Episodes of different settings draw from different seed streams of one run seed.
inline uint64_t setting_run_seed(uint64_t run_seed, const Setting& s) {
  return derive_seed(run_seed, static_cast<uint64_t>(s.seekers * 100 + s.hiders));
}

// Shard `index` of `count` ("K/N", K in 0..N-1): the episodes whose position in
// the run (settings in order, then episode index) is K modulo N. Episode seeds and
// names do not change, so `hns merge` of every shard is the one-process file.
struct Shard {
  int index = 0, count = 1;
  bool contains(long position) const { return position % count == index; }
  // How many of positions 0..total-1 are in the shard.
  long size_of(long total) const { return total > index ? (total - index + count - 1) / count : 0; }
  bool whole() const { return count == 1; }
  std::string text() const { return std::to_string(index) + "/" + std::to_string(count); }
};

struct CollectSummary {
  int written = 0;   // episodes simulated and written by this call
  int skipped = 0;   // already complete in a resumed file
  int successes = 0; // among written
};

// The horizons a rollout-labelled episode stores: IL's and IL-Long's.
inline std::vector<int> rollout_horizons(const TrainConfig& t) {
  return t.horizon_il < t.horizon_long ? std::vector<int>{t.horizon_il, t.horizon_long} : std::vector<int>{t.horizon_long};
}

// One collect episode of the heuristic team, perturbed and rollout-labelled as
// cfg.collect says.
EpisodeRecord collect_episode(const Config& cfg, const Setting& setting, uint64_t seed, int index);

// The team that collects a setting's episodes (dataset aggregation: a learned one).
using TeamForSetting = std::function<TeamSpec(const Setting& setting)>;

// Collects cfg.collect.{settings, episodes, seed} into `out`: the heuristic team,
// perturbed as cfg.collect says, or `team_of`'s team (unperturbed: its own states
// are what aggregation wants), every state rollout-labelled with collect.label =
// rollout. With `resume`, keeps the complete episodes of an interrupted file made
// with the same config.
CollectSummary collect(const Config& cfg, const std::string& out, bool resume, const Shard& shard = {},
                       const TeamForSetting& team_of = {});

}  // namespace hns
