#include "hns/sim/step_state.hpp"

namespace hns {

StepState state_at(const EpisodeRecord& r, int t) {
  StepState s;
  for (int i = 0; i < r.seekers(); ++i) s.seekers.push_back(r.seeker_pose(t, i));
  for (int i = 0; i < r.hiders(); ++i) {
    s.hiders.push_back(r.hider_pose(t, i));
    s.hider_alive.push_back(r.hider_alive(t, i) ? 1 : 0);
  }
  return s;
}

StepState state_of(const World& world) {
  // Round through float exactly as the dataset does.
  auto as_stored = [](const Pose& p) { return Pose{Vec2(float(p.position.x()), float(p.position.y())), float(p.yaw)}; };
  // World's agents are as the motion capture saw them (sim.noise).
  StepState s;
  for (const Agent& a : world.seekers()) s.seekers.push_back(as_stored(a.pose));
  for (const Agent& a : world.hiders()) {
    s.hiders.push_back(as_stored(a.pose));
    s.hider_alive.push_back(a.alive ? 1 : 0);
  }
  return s;
}

}  // namespace hns
