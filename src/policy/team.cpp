#include "hns/policy/team.hpp"

namespace hns {

TeamController::TeamController(const World& world) {
  for (int i = 0; i < static_cast<int>(world.seekers().size()); ++i)
    seekers_.emplace_back(i, derive_seed(world.seed(), 100 + i));
  for (int i = 0; i < static_cast<int>(world.hiders().size()); ++i) hiders_.emplace_back(i);
  slots_.assign(world.seekers().size(), {});
}

void TeamController::advance(World& world, int physics_steps) {
  for (int k = 0; k < physics_steps && !world.done(); ++k) {
    headings(world, seeker_headings_, hider_headings_);
    world.step(seeker_headings_, hider_headings_);
  }
}

void TeamController::headings(const World& world, std::vector<double>& seekers, std::vector<double>& hiders) {
  const auto& nav = world.config().navigator;
  seekers.resize(seekers_.size());
  hiders.resize(hiders_.size());
  for (size_t i = 0; i < seekers_.size(); ++i) {
    SeekerSlot& slot = slots_[i];
    const Vec2& p = world.seekers()[i].pose.position;
    // Humans and perturbations hand back on arrival; a learned seeker keeps its target.
    if (slot.waypoint && slot.kind != ControllerKind::Learned && navigator_arrived(p, *slot.waypoint, nav))
      release(static_cast<int>(i));
    if (!slot.waypoint) {
      seekers[i] = seekers_[i].heading(world);
      continue;
    }
    // A waypoint drives: only the heuristic's memory is kept current, its rays are not cast.
    seekers_[i].observe(world);
    seekers[i] = navigator_heading(world.scene(), p, *slot.waypoint, nav);
  }
  for (size_t i = 0; i < hiders_.size(); ++i) hiders[i] = hiders_[i].heading(world);
}

void TeamController::command(const World& world, int seeker, const Vec2& target, ControllerKind kind) {
  const Pose& pose = world.seekers()[seeker].pose;
  slots_[seeker].waypoint = push_out_target(pose.position, pose.yaw, target, world.config().navigator);
  slots_[seeker].kind = kind;
}

void TeamController::release(int seeker) { slots_[seeker] = SeekerSlot{}; }

void TeamController::release_all() {
  for (auto& slot : slots_) slot = SeekerSlot{};
}

}  // namespace hns
