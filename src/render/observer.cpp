#include "hns/render/observer.hpp"

namespace hns {

TeamObserver::TeamObserver(const SimConfig& sim, const ObservationConfig& obs)
    : obs_(obs), renderer_(sim, obs.size), maps_(sim, obs, renderer_) {}

void TeamObserver::begin_episode(const std::vector<Obstacle>& obstacles, int seekers) {
  maps_.begin_episode(obstacles, seekers);
  if (static_cast<int>(histories_.size()) != seekers)
    histories_.assign(seekers, FrameHistory(obs_.frames, obs_.frame_spacing, obs_.size));
  for (auto& h : histories_) h.clear();
}

void TeamObserver::observe(const StepState& state) {
  maps_.update(state);
  for (size_t s = 0; s < histories_.size(); ++s) histories_[s].push(maps_.planes(static_cast<int>(s)));
}

}  // namespace hns
