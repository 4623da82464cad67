#pragma once
// What a team of seekers observes, as a policy reads it: one scene renderer shared
// by the team, each seeker's SLAM-style map (SeekerMaps) and its frame history.
// The three always travel together (the maps draw with the renderer, the stacks
// come from the maps), so they are one object.
#include <cstdint>
#include <vector>

#include "hns/config/config.hpp"
#include "hns/render/scene_renderer.hpp"
#include "hns/render/seeker_maps.hpp"

namespace hns {

class TeamObserver {
 public:
  TeamObserver(const SimConfig& sim, const ObservationConfig& obs);
  TeamObserver(const TeamObserver&) = delete;  // the maps hold the renderer
  TeamObserver& operator=(const TeamObserver&) = delete;

  // A new episode: its obstacles, its seekers, empty memories and histories.
  void begin_episode(const std::vector<Obstacle>& obstacles, int seekers);
  // This decision step: every seeker's map, appended to its history.
  void observe(const StepState& state);

  int seekers() const { return static_cast<int>(histories_.size()); }
  size_t stack_bytes() const { return histories_.empty() ? 0 : histories_[0].stack_bytes(); }
  // Seeker s's stack at this step, uint8 [frames*4, size, size].
  void stack(int s, uint8_t* out) const { histories_[s].stack(out); }
  const SeekerMaps& maps() const { return maps_; }

 private:
  ObservationConfig obs_;
  SceneRenderer renderer_;
  SeekerMaps maps_;
  std::vector<FrameHistory> histories_;
};

// Replays a recorded episode through a team observer, the one way recorded episodes
// are observed (training samples, Grad-CAM, replays, exports, Python): calls
// visit(t, observer) for every decision step t in [0, T] after the step was observed.
template <class Visit>
void replay_observed(const EpisodeRecord& record, TeamObserver& observer, Visit&& visit) {
  observer.begin_episode(record.obstacles, record.seekers());
  for (int t = 0; t <= record.num_steps; ++t) {
    observer.observe(state_at(record, t));
    visit(t, observer);
  }
}

}  // namespace hns
