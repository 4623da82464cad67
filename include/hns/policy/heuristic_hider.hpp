#pragma once
// The heuristic hider: a strong, purely geometric escaper.
//
// Senses seekers within a radius. Treats seekers as point blockers and nearby
// boundary walls as blocked arcs on the circle of directions, runs through the
// widest free arc (aiming between its two edges in proportion to their
// distances), holds a surrounded choice for a while, slides along walls, and
// avoids obstacles and walls.
#include <algorithm>
#include <cmath>
#include <vector>

#include "hns/sim/world.hpp"

namespace hns {

// A free arc on the circle of directions, between two blockers.
struct EscapeArc {
  double start = 0.0;  // rad, direction of the blocker at its start (counter-clockwise)
  double width = 0.0;  // rad
  double start_distance = 0.0;
  double end_distance = 0.0;
  double start_wall = std::nan("");  // outward normal when that edge is a wall, else NaN
  double end_wall = std::nan("");
  // Aim inside the arc, keeping more angular clearance from the nearer edge, in
  // proportion to the edges' distances. With `slide` (the hider is at a wall)
  // and a wall at one edge: slide along that wall, away from the seeker.
  double aim(bool slide = false) const {
    const bool wall_start = !std::isnan(start_wall), wall_end = !std::isnan(end_wall);
    if (slide && wall_start != wall_end) {
      const double tangent = wall_start ? start_wall + kPi / 2 : end_wall - kPi / 2;
      const double offset = std::clamp(wrap_angle(tangent - start), 0.0, width);
      const double into = wrap_angle(tangent - start);
      if (into >= 0.0 && into <= width) return start + offset;
    }
    return start + width * end_distance / (start_distance + end_distance);
  }
};

struct Blocker {
  double angle;     // rad, from the hider
  double distance;  // m
};

// The widest free arc among point blockers (seekers) and blocked wall arcs
// [centre - half_width, centre + half_width] at `wall_edge_distance`.
// Resolution 1 degree. Requires at least one blocker.
struct WallArc {
  double centre;
  double half_width;
  double edge_distance;
};
EscapeArc widest_escape_arc(const std::vector<Blocker>& seekers, const std::vector<WallArc>& walls);

class HeuristicHider {
 public:
  explicit HeuristicHider(int index) : index_(index) {}

  // Desired heading (rad) for this physics step.
  double heading(const World& world);

 private:
  std::vector<Blocker> sensed_seekers(const World& world) const;
  std::vector<WallArc> nearby_walls(const World& world) const;
  double escape_heading(const World& world, const std::vector<Blocker>& seekers);
  double avoid_obstacles(const World& world, double desired) const;

  int index_ = 0;
  double hold_left_ = 0.0;  // s left of a held run-through-the-gap choice
  double held_heading_ = 0.0;
};

// Removes the part of a heading that points into walls closer than margin
// (slide along them; out of a corner along its diagonal).
double slide_along_walls(const Vec2& position, double heading, double half_size, double margin);

// Reflects the part of a heading that points into walls closer than margin.
double turn_away_from_walls(const Vec2& position, double heading, double half_size, double margin);

}  // namespace hns
