#pragma once
// The heuristic seeker: the non-collaborative baseline of the paper.
//
// Chase the nearest detected hider; go to where a lost hider was last seen;
// otherwise explore by following the boundary walls. Avoids obstacles with a ray
// fan, reflects off walls, and turns back on bumping another seeker.
#include <optional>

#include "hns/sim/world.hpp"

namespace hns {

class HeuristicSeeker {
 public:
  HeuristicSeeker(int index, uint64_t seed);

  // Desired heading (rad) for this physics step; updates the seeker's memory.
  double heading(const World& world);
  // Updates the memory only (last-seen hider, bump state), as heading() does:
  // for steps when a waypoint drives the seeker and its own steering is unused.
  void observe(const World& world) { remember(world); }

  const std::optional<Vec2>& last_seen() const { return last_seen_; }
  int explore_direction() const { return explore_direction_; }

 private:
  std::optional<Vec2> target(const World& world);
  // The memory updates of one step; returns the goal (a hider or its last-seen spot).
  std::optional<Vec2> remember(const World& world);
  double explore_heading(const World& world);
  double avoid_obstacles(const World& world, double desired, double range) const;

  int index_ = 0;
  int explore_direction_ = 1;  // +1 counter-clockwise along the walls, -1 clockwise
  bool was_bumping_ = false;
  std::optional<Vec2> last_seen_;
};

// The nearest free hider inside seeker `seeker`'s axis-aligned detection box (and in
// sight, with seeker.occlusion): what a heuristic seeker chases, and what "a hider is
// seen" means to the collaboration measures (collaboration.hpp).
std::optional<Vec2> detected_hider(const World& world, int seeker);

// The square loop inset from the walls that exploring seekers follow: heading
// toward the point `lookahead` metres along it from the nearest loop point.
double wall_loop_heading(const Vec2& position, double loop_half, double lookahead, int direction);

}  // namespace hns
