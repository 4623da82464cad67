#pragma once
// The waypoint navigator: how learned policies and the human move a seeker.
#include "hns/config/config.hpp"
#include "hns/sim/geometry.hpp"

namespace hns {

// A target closer than push_out is moved out to push_out along the same direction
// (along `yaw` when the target is the seeker's own position).
Vec2 push_out_target(const Vec2& position, double yaw, const Vec2& target, const NavigatorConfig& cfg);

// Heading straight at the target, or the nearest clear heading (ray_step steps over
// 360 deg) when obstacles block the direct line within ray_range.
double navigator_heading(const StaticScene& scene, const Vec2& position, const Vec2& target,
                         const NavigatorConfig& cfg);

inline bool navigator_arrived(const Vec2& position, const Vec2& target, const NavigatorConfig& cfg) {
  return (target - position).norm() <= cfg.arrive;
}

}  // namespace hns
