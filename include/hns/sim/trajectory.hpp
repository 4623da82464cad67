#pragma once
// One recorded episode: the state at every decision step and who controlled
// each seeker. Observations are a deterministic function of this history, so
// datasets store it instead of pixels.
//
// Works with: Episode (hns/eval) which fills it, hns/data which stores it, and the
// renderer which replays it.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hns/sim/map.hpp"
#include "hns/config/setting.hpp"

namespace hns {

// How the seekers of an episode moved together, from the state at every decision
// step (CollaborationMeter, hns/policy/collaboration.hpp, measures it; all zero with
// fewer than two seekers). Evaluation reports it; datasets do not store it.
struct TeamMotion {
  int seen_steps = 0;             // decision steps with a free hider in some seeker's detection box
  double spread_sum_m = 0.0;      // the seekers' mean pairwise distance (m), summed over those steps
  int clustered_steps = 0;        // those steps with two seekers within 3 m (kClusteredM)
  int close_ins = 0;              // captures whose two nearest seekers both moved over the last 1 s
  double close_in_sum_deg = 0.0;  // the angle (deg, 0-180) between those two approaches, summed
  // The means; none where nothing was measured.
  std::optional<double> spread_m() const {
    return seen_steps ? std::optional<double>(spread_sum_m / seen_steps) : std::nullopt;
  }
  std::optional<double> close_in_deg() const {
    return close_ins ? std::optional<double>(close_in_sum_deg / close_ins) : std::nullopt;
  }
};

struct EpisodeRecord {
  uint64_t seed = 0;
  Setting setting;
  int index = 0;  // episode index within its run
  bool success = false;
  int num_steps = 0;             // T decision steps
  double last_capture_s = -1.0;  // -1 when nothing was caught
  std::vector<Obstacle> obstacles;
  // Row-major arrays; t in [0, T] for poses, [0, T) for controls.
  std::vector<float> seekers_pose;     // [T+1, S, 3] x, y, yaw
  std::vector<float> hiders_pose;      // [T+1, H, 3]
  std::vector<uint8_t> hiders_alive;   // [T+1, H]
  std::vector<uint8_t> controller;     // [T, S] 0 own, 1 human, 2 learned
  std::vector<float> waypoint;         // [T, S, 2], NaN when none
  // Rollout labels (dataset aggregation; empty when the episode has none): where the
  // heuristic team, taking over from the state at t, puts every seeker after each
  // of rollout_horizons decision steps. [T, S, K, 2] for K horizons.
  std::vector<int> rollout_horizons;
  std::vector<float> rollout;
  // Guidance sessions only.
  int interventions = 0;
  double human_seconds = 0.0;
  double wall_minutes = 0.0;
  // A person's sessions (the window and the browser page): every key and click and
  // the decision step it acted at, [n, 5] step, kind (0 key, 1 left click, 2 right
  // click), key, x, y (view pixels); `hns guide --operator replay` replays them.
  std::vector<int32_t> operator_inputs;
  // The browser page's sessions only (absent elsewhere): who guided, and the
  // session's wall-clock minutes when this episode ended (breaks excluded).
  std::string participant;
  double session_minutes = -1.0;
  // The session stopped mid-episode (q/Esc, window closed, SIGINT/SIGTERM): the steps
  // up to then are kept; success is as it stood.
  bool truncated = false;
  TeamMotion motion;  // the seekers' collaboration (evaluation's figures)

  int seekers() const { return setting.seekers; }
  int hiders() const { return setting.hiders; }
  Pose seeker_pose(int t, int s) const {
    const float* p = &seekers_pose[(static_cast<size_t>(t) * seekers() + s) * 3];
    return {Vec2(p[0], p[1]), p[2]};
  }
  Pose hider_pose(int t, int h) const {
    const float* p = &hiders_pose[(static_cast<size_t>(t) * hiders() + h) * 3];
    return {Vec2(p[0], p[1]), p[2]};
  }
  bool hider_alive(int t, int h) const { return hiders_alive[static_cast<size_t>(t) * hiders() + h] != 0; }
  uint8_t controller_at(int t, int s) const { return controller[static_cast<size_t>(t) * seekers() + s]; }
  bool has_rollout() const { return !rollout_horizons.empty(); }
  // Seeker s's rollout position k (horizon rollout_horizons[k]) from step t.
  Vec2 rollout_at(int t, int s, int k) const {
    const float* p = &rollout[((static_cast<size_t>(t) * seekers() + s) * rollout_horizons.size() + k) * 2];
    return Vec2(p[0], p[1]);
  }
};

}  // namespace hns
