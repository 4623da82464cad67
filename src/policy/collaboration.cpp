#include "hns/policy/collaboration.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "hns/policy/heuristic_seeker.hpp"

namespace hns {

TeamSnapshot snapshot_of(const World& world) {
  TeamSnapshot s;
  for (const Agent& a : world.seekers()) s.seekers.push_back(a.pose.position);
  for (const Agent& a : world.hiders()) {
    s.hiders.push_back(a.pose.position);
    s.free.push_back(a.alive);
  }
  // Seen: what some heuristic seeker in this place would chase.
  for (size_t i = 0; i < s.seekers.size() && !s.hider_seen; ++i)
    s.hider_seen = detected_hider(world, static_cast<int>(i)).has_value();
  return s;
}

double mean_pair_distance(const std::vector<Vec2>& points) {
  double sum = 0.0;
  int pairs = 0;
  for (size_t i = 0; i < points.size(); ++i)
    for (size_t j = i + 1; j < points.size(); ++j, ++pairs) sum += (points[i] - points[j]).norm();
  return pairs ? sum / pairs : 0.0;
}

bool any_pair_within(const std::vector<Vec2>& points, double distance) {
  for (size_t i = 0; i < points.size(); ++i)
    for (size_t j = i + 1; j < points.size(); ++j)
      if ((points[i] - points[j]).norm() <= distance) return true;
  return false;
}

std::optional<double> angle_between_deg(const Vec2& a, const Vec2& b) {
  // A seeker that stood still for the whole span has no direction to compare.
  constexpr double kStill = 1e-6;  // m
  if (a.norm() < kStill || b.norm() < kStill) return std::nullopt;
  const double cosine = std::clamp(a.dot(b) / (a.norm() * b.norm()), -1.0, 1.0);
  return rad2deg(std::acos(cosine));
}

int approach_steps(const TimeConfig& time) {
  const double decision_s = static_cast<double>(time.decision_every) / time.physics_hz;
  return std::max(1, static_cast<int>(std::lround(kApproachSeconds / decision_s)));
}

void CollaborationMeter::decision_step(const TeamSnapshot& state) {
  advance(state);
  measure_spread(state);
}

void CollaborationMeter::final_state(const TeamSnapshot& state) { advance(state); }

// Every state: its positions into the history, then the captures since the last one.
void CollaborationMeter::advance(const TeamSnapshot& state) {
  remember(state);
  note_captures(state);
  free_ = state.free;
}

// The last approach_steps_ + 1 positions: the span of an approach.
void CollaborationMeter::remember(const TeamSnapshot& state) {
  history_.push_back(state.seekers);
  while (static_cast<int>(history_.size()) > approach_steps_ + 1) history_.pop_front();
}

// A hider free at the previous state and caught at this one was caught in between.
void CollaborationMeter::note_captures(const TeamSnapshot& state) {
  if (state.seekers.size() < 2 || free_.size() != state.free.size()) return;
  for (size_t h = 0; h < state.free.size(); ++h)
    if (free_[h] && !state.free[h]) close_in(state.hiders[h]);
}

// The angle between the approaches of the two seekers nearest the caught hider (ties:
// the lower index), each over the history kept (shorter in an episode's first second).
void CollaborationMeter::close_in(const Vec2& caught_at) {
  const std::vector<Vec2>& now = history_.back();
  std::vector<size_t> order(now.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return (now[a] - caught_at).squaredNorm() < (now[b] - caught_at).squaredNorm();
  });
  const std::vector<Vec2>& then = history_.front();
  const std::optional<double> angle = angle_between_deg(now[order[0]] - then[order[0]], now[order[1]] - then[order[1]]);
  if (!angle) return;
  ++motion_.close_ins;
  motion_.close_in_sum_deg += *angle;
}

// While a hider is seen: how far apart the seekers are, and whether two are together.
void CollaborationMeter::measure_spread(const TeamSnapshot& state) {
  if (state.seekers.size() < 2 || !state.hider_seen) return;
  ++motion_.seen_steps;
  motion_.spread_sum_m += mean_pair_distance(state.seekers);
  motion_.clustered_steps += any_pair_within(state.seekers, kClusteredM) ? 1 : 0;
}

}  // namespace hns
