#include "hns/policy/episode.hpp"

#include <cmath>
#include <limits>

#include "hns/policy/rollout.hpp"

namespace hns {

Episode::Episode(const SimConfig& cfg, Setting setting, uint64_t seed, int index)
    : world_(std::make_unique<World>(cfg, setting, seed)),
      team_(std::make_unique<TeamController>(*world_)),
      meter_(approach_steps(cfg.time)) {
  record_.seed = seed;
  record_.setting = setting;
  record_.index = index;
  record_.obstacles = world_->map().obstacles;
}

Episode::Episode(const SimConfig& cfg, MapLayout map, const std::vector<Pose>& seekers, const std::vector<Pose>& hiders)
    : world_(std::make_unique<World>(cfg, map, seekers, hiders)),
      team_(std::make_unique<TeamController>(*world_)),
      meter_(approach_steps(cfg.time)) {
  record_.setting = {static_cast<int>(seekers.size()), static_cast<int>(hiders.size())};
  record_.obstacles = map.obstacles;
}

// World's agents are as observed (with sim.noise, the motion capture's), as a real
// system logs them: replays then draw exactly the maps the seekers saw.
void Episode::record_state() {
  for (const Agent& a : world_->seekers())
    for (double v : {a.pose.position.x(), a.pose.position.y(), a.pose.yaw}) record_.seekers_pose.push_back(float(v));
  for (const Agent& a : world_->hiders()) {
    for (double v : {a.pose.position.x(), a.pose.position.y(), a.pose.yaw}) record_.hiders_pose.push_back(float(v));
    record_.hiders_alive.push_back(a.alive ? 1 : 0);
  }
}

void Episode::label_rollouts(std::vector<int> horizons) { record_.rollout_horizons = std::move(horizons); }

// Rows [S, K, 2] of this step: seeker by seeker, horizon by horizon.
void Episode::record_rollout() {
  const auto at = heuristic_rollout(*world_, *team_, record_.rollout_horizons);
  for (size_t s = 0; s < world_->seekers().size(); ++s)
    for (const auto& horizon : at)
      for (double v : {horizon[s].x(), horizon[s].y()}) record_.rollout.push_back(float(v));
}

void Episode::begin_decision_step() {
  if (state_recorded_) return;
  record_state();
  meter_.decision_step(snapshot_of(*world_));
  if (record_.has_rollout()) record_rollout();
  state_recorded_ = true;
}

void Episode::run_decision_step() {
  if (done()) return;
  begin_decision_step();
  constexpr float kNone = std::numeric_limits<float>::quiet_NaN();
  for (const SeekerSlot& slot : team_->slots()) {
    record_.controller.push_back(static_cast<uint8_t>(slot.kind));
    record_.waypoint.push_back(slot.waypoint ? float(slot.waypoint->x()) : kNone);
    record_.waypoint.push_back(slot.waypoint ? float(slot.waypoint->y()) : kNone);
  }
  team_->advance(*world_, world_->config().time.decision_every);
  ++decision_step_;
  state_recorded_ = false;
}

EpisodeRecord Episode::finish() {
  // Stopped between begin_decision_step and run_decision_step (guidance quit): the
  // state at T is recorded already, and that step's rollout row has no step to label.
  if (!state_recorded_) {
    record_state();
    meter_.final_state(snapshot_of(*world_));
  } else if (record_.has_rollout()) {
    record_.rollout.resize(record_.rollout.size() - world_->seekers().size() * record_.rollout_horizons.size() * 2);
  }
  state_recorded_ = true;
  record_.num_steps = decision_step_;
  record_.success = world_->all_caught();
  record_.last_capture_s = world_->last_capture_time();
  record_.motion = meter_.motion();
  return std::move(record_);
}

EpisodeRecord play(Episode& episode, Decider* decider, const std::function<bool()>& stop) {
  bool stopped = false;
  while (!episode.done()) {
    if ((stopped = stop && stop())) break;
    episode.begin_decision_step();
    if (decider) decider->decide(episode);
    episode.run_decision_step();
  }
  EpisodeRecord record = episode.finish();
  record.truncated = stopped;
  return record;
}

EpisodeRecord run_heuristic_episode(const SimConfig& cfg, Setting setting, uint64_t seed, int index) {
  Episode episode(cfg, setting, seed, index);
  return play(episode);
}

}  // namespace hns
