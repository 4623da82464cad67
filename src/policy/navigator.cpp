#include "hns/policy/navigator.hpp"

#include <algorithm>

namespace hns {

Vec2 push_out_target(const Vec2& position, double yaw, const Vec2& target, const NavigatorConfig& cfg) {
  const Vec2 offset = target - position;
  const double distance = offset.norm();
  if (distance >= cfg.push_out) return target;
  const Vec2 direction = distance > 1e-9 ? Vec2(offset / distance) : unit(yaw);
  return position + direction * cfg.push_out;
}

double navigator_heading(const StaticScene& scene, const Vec2& position, const Vec2& target,
                         const NavigatorConfig& cfg) {
  const double direct = heading_of(target - position);
  // Only obstacles before the target matter.
  const double range = std::min(cfg.ray_range, (target - position).norm());
  if (scene.clear(position, direct, range, cfg.ray_clearance)) return direct;
  // Nearest clear heading, alternating sides: +9, -9, +18, -18, ...
  const int steps = static_cast<int>(180.0 / cfg.ray_step);
  for (int k = 1; k <= steps; ++k) {
    for (int side : {1, -1}) {
      const double candidate = direct + side * deg2rad(k * cfg.ray_step);
      if (scene.clear(position, candidate, range, cfg.ray_clearance)) return wrap_angle(candidate);
    }
  }
  return direct;
}

}  // namespace hns
