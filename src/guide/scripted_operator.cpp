#include "hns/guide/scripted_operator.hpp"

#include <limits>

namespace hns {

ScriptedOperator::ScriptedOperator(Episode& episode, const GuideConfig& cfg) : cfg_(cfg), session_(episode) {}

ScriptedOperator::Snapshot ScriptedOperator::snapshot(const World& w) const {
  Snapshot s{w.time(), {}, {}, {}};
  for (const Agent& a : w.seekers()) s.seekers.push_back(a.pose.position);
  for (const Agent& a : w.hiders()) {
    s.hiders.push_back(a.pose.position);
    s.alive.push_back(a.alive);
  }
  return s;
}

// The newest snapshot at least reaction_delay old (the oldest one early on).
const ScriptedOperator::Snapshot& ScriptedOperator::delayed() const {
  const double now = history_.back().time;
  for (auto it = history_.rbegin(); it != history_.rend(); ++it)
    if (now - it->time >= cfg_.reaction_delay - 1e-9) return *it;
  return history_.front();
}

void ScriptedOperator::decide(Episode& episode) {
  const World& world = episode.world();
  history_.push_back(snapshot(world));
  while (history_.size() > 64) history_.pop_front();
  const Snapshot& seen = delayed();
  const double now = world.time();
  if (now - session_.last_click_time() < cfg_.min_click_interval - 1e-9) return;
  const int S = static_cast<int>(seen.seekers.size());
  if (S < 2) return;  // the play needs a second seeker

  // Hand back a guided seeker that has closed in on a hider: its heuristic chases from there.
  for (int s = 0; s < S; ++s) {
    if (!session_.human_controlled(s)) continue;
    for (size_t h = 0; h < seen.hiders.size(); ++h)
      if (seen.alive[h] && (seen.seekers[s] - seen.hiders[h]).norm() < cfg_.handback_distance) {
        session_.select(s);
        session_.hand_back();
        return;
      }
  }

  // The best cut-off: a hider being chased, and the other seeker nearest to the
  // point ahead of it on its escape line.
  const double limit = world.scene().half_size - 2 * world.config().agents.radius;  // 1.5 m in the simulation
  double best_cost = std::numeric_limits<double>::infinity();
  int best_seeker = -1;
  Vec2 best_point;
  for (size_t h = 0; h < seen.hiders.size(); ++h) {
    if (!seen.alive[h]) continue;
    int chaser = 0;
    for (int s = 1; s < S; ++s)
      if ((seen.seekers[s] - seen.hiders[h]).norm() < (seen.seekers[chaser] - seen.hiders[h]).norm()) chaser = s;
    const Vec2 away = seen.hiders[h] - seen.seekers[chaser];
    if (away.norm() > cfg_.engage_distance || away.norm() < 1e-6) continue;
    const Vec2 cut = (seen.hiders[h] + away.normalized() * cfg_.intercept_lead).cwiseMax(-limit).cwiseMin(limit);
    for (int s = 0; s < S; ++s) {
      if (s == chaser) continue;
      const double cost = (seen.seekers[s] - cut).norm();
      if (cost < best_cost) best_cost = cost, best_seeker = s, best_point = cut;
    }
  }
  if (best_seeker < 0) return;
  session_.select(best_seeker);
  session_.click(best_point);
}

}  // namespace hns
