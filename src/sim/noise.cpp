#include "hns/sim/noise.hpp"

#include <cmath>

namespace hns {

Pose PoseSensor::measure(int i, const Pose& truth) {
  if (static_cast<size_t>(i) >= measured_.size()) {
    measured_.resize(i + 1);
    seen_.resize(i + 1, 0);
  }
  // Every agent draws the same four numbers each frame, dropped or not, so one
  // agent's dropout never shifts another's jitter.
  const bool dropped = rng_.uniform() < cfg_.pose_dropout;
  const double dx = rng_.normal() * cfg_.pose_position_std, dy = rng_.normal() * cfg_.pose_position_std;
  const double dyaw = rng_.normal() * deg2rad(cfg_.pose_yaw_std);
  if (!dropped || !seen_[i]) measured_[i] = Pose{truth.position + Vec2(dx, dy), wrap_angle(truth.yaw + dyaw)};
  seen_[i] = 1;
  return measured_[i];
}

void Actuation::new_command() {
  const double heading_std = deg2rad(cfg_.actuation_heading_std);
  for (size_t i = 0; i < speed_.size(); ++i) {
    speed_[i] = std::max(0.0, 1.0 + rng_.normal() * cfg_.actuation_speed_std);
    heading_[i] = rng_.normal() * heading_std;
  }
}

Vec2 Actuation::velocity(int i, double heading, double speed, const Vec2& current, double dt) const {
  const Vec2 command = unit(heading + heading_[i]) * (speed * speed_[i]);
  if (cfg_.actuation_lag <= 0) return command;
  const double follow = 1.0 - std::exp(-dt / cfg_.actuation_lag);
  return current + (command - current) * follow;
}

}  // namespace hns
