#pragma once
// How the seekers of one episode collaborate, measured from the world state at every
// decision step (5 Hz). Episode feeds a CollaborationMeter; the record carries its
// TeamMotion (hns/sim/trajectory.hpp); evaluation reports it per episode, per seed
// and per game. Every team kind is measured alike: it reads the world, not the deciders.
//
// - spread: the seekers' mean pairwise distance while a hider is seen (a free hider in
//   some seeker's detection box: detected_hider, the heuristic seeker's own test);
// - clustered: those steps with two seekers within kClusteredM of each other;
// - close-in: at each capture, the angle between the approaches (displacements over the
//   last kApproachSeconds) of the two seekers nearest the caught hider: near 180 deg
//   they close in from opposite sides (a pincer), near 0 deg as one pack.
#include <deque>
#include <optional>
#include <vector>

#include "hns/sim/trajectory.hpp"
#include "hns/sim/world.hpp"

namespace hns {

inline constexpr double kClusteredM = 3.0;       // m, two seekers this close are one cluster
inline constexpr double kApproachSeconds = 1.0;  // s, the span of an approach direction

// One state as the meter reads it: the agents as the world's deciders see them.
struct TeamSnapshot {
  std::vector<Vec2> seekers, hiders;
  std::vector<bool> free;   // per hider: not caught yet
  bool hider_seen = false;  // a free hider inside some seeker's detection box
};
TeamSnapshot snapshot_of(const World& world);

// The mean distance (m) over all pairs of points (0 for fewer than two).
double mean_pair_distance(const std::vector<Vec2>& points);
// Whether some pair of points lies within `distance` (m) of each other.
bool any_pair_within(const std::vector<Vec2>& points, double distance);
// The angle (deg, 0-180) between two displacements; none if either is (nearly) zero.
std::optional<double> angle_between_deg(const Vec2& a, const Vec2& b);
// Decision steps in kApproachSeconds at the config's rates (5 at 50 Hz, every 10 steps).
int approach_steps(const TimeConfig& time);

class CollaborationMeter {
 public:
  explicit CollaborationMeter(int approach_steps) : approach_steps_(approach_steps) {}
  // The state at the start of a decision step: the captures since the last state, then
  // the spread if a hider is seen.
  void decision_step(const TeamSnapshot& state);
  // The episode's last state, after its last decision step: its captures only.
  void final_state(const TeamSnapshot& state);
  const TeamMotion& motion() const { return motion_; }

 private:
  void advance(const TeamSnapshot& state);
  void remember(const TeamSnapshot& state);
  void note_captures(const TeamSnapshot& state);
  void close_in(const Vec2& caught_at);
  void measure_spread(const TeamSnapshot& state);

  int approach_steps_;
  std::deque<std::vector<Vec2>> history_;  // the seekers' positions, oldest first, approach_steps_ + 1 states
  std::vector<bool> free_;                 // the hiders free at the previous state
  TeamMotion motion_;
};

}  // namespace hns
