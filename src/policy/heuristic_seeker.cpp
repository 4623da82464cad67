#include "hns/policy/heuristic_seeker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hns {

namespace {

// Arc-length position of a point on the square loop of half-size L, counter-clockwise
// from (-L, -L).
double loop_coordinate(const Vec2& q, double L) {
  if (q.y() <= -L + 1e-9) return q.x() + L;
  if (q.x() >= L - 1e-9) return 2 * L + (q.y() + L);
  if (q.y() >= L - 1e-9) return 4 * L + (L - q.x());
  return 6 * L + (L - q.y());
}

Vec2 loop_point(double s, double L) {
  const double perimeter = 8 * L;
  s = std::fmod(s, perimeter);
  if (s < 0) s += perimeter;
  if (s < 2 * L) return {s - L, -L};
  if (s < 4 * L) return {L, s - 3 * L};
  if (s < 6 * L) return {5 * L - s, L};
  return {-L, 7 * L - s};
}

// Nearest point of the square loop (its boundary, not its inside).
Vec2 nearest_on_loop(const Vec2& p, double L) {
  Vec2 q = p.cwiseMax(-L).cwiseMin(L);
  if (std::abs(q.x()) >= std::abs(q.y()))
    q.x() = q.x() >= 0 ? L : -L;
  else
    q.y() = q.y() >= 0 ? L : -L;
  return q;
}

}  // namespace

double wall_loop_heading(const Vec2& position, double loop_half, double lookahead, int direction) {
  const Vec2 q = nearest_on_loop(position, loop_half);
  const Vec2 ahead = loop_point(loop_coordinate(q, loop_half) + direction * lookahead, loop_half);
  return heading_of(ahead - position);
}

HeuristicSeeker::HeuristicSeeker(int index, uint64_t seed) : index_(index) {
  Rng rng(seed);
  explore_direction_ = rng.below(2) == 0 ? 1 : -1;
}

std::optional<Vec2> HeuristicSeeker::remember(const World& world) {
  const std::optional<Vec2> goal = target(world);
  // Seekers exploring that bump into each other turn back (once per bump).
  const bool bumping = world.seeker_contacts(index_).seeker;
  if (!goal && bumping && !was_bumping_) explore_direction_ = -explore_direction_;
  was_bumping_ = bumping;
  return goal;
}

double HeuristicSeeker::heading(const World& world) {
  const Agent& me = world.seekers()[index_];
  const Contacts& contacts = world.seeker_contacts(index_);
  const std::optional<Vec2> goal = remember(world);

  double desired = goal ? heading_of(*goal - me.pose.position) : explore_heading(world);
  // On hitting a wall, reflect the part of the heading that points into it.
  if (contacts.wall) {
    Vec2 d = unit(desired);
    const double into = d.dot(contacts.wall_normal);
    if (into < 0) desired = heading_of(d - 2 * into * contacts.wall_normal);
  }
  const auto& sc = world.config().seeker;
  const double range = goal ? std::min(sc.ray_range, (*goal - me.pose.position).norm()) : sc.ray_range;
  return avoid_obstacles(world, desired, range);
}

// The nearest alive hider inside the detection box (and in sight, with occlusion).
std::optional<Vec2> detected_hider(const World& world, int seeker) {
  const auto& sc = world.config().seeker;
  const Vec2& p = world.seekers()[seeker].pose.position;
  std::optional<Vec2> best;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (const Agent& h : world.hiders()) {
    if (!h.alive) continue;
    const Vec2 d = h.pose.position - p;
    if (std::abs(d.x()) > sc.detect_half_size || std::abs(d.y()) > sc.detect_half_size) continue;
    if (sc.occlusion && !world.scene().visible(p, h.pose.position)) continue;
    if (d.squaredNorm() < best_d2) {
      best_d2 = d.squaredNorm();
      best = h.pose.position;
    }
  }
  return best;
}

// Chase what is seen; else go where it was last seen, forgetting it on arrival or
// near a wall.
std::optional<Vec2> HeuristicSeeker::target(const World& world) {
  const auto& sc = world.config().seeker;
  if (auto seen = detected_hider(world, index_)) {
    last_seen_ = seen;
    return seen;
  }
  if (!last_seen_) return std::nullopt;
  const Vec2& p = world.seekers()[index_].pose.position;
  if ((*last_seen_ - p).norm() <= sc.last_seen_arrive || world.scene().wall_distance(*last_seen_) <= sc.wall_forget)
    last_seen_.reset();
  return last_seen_;
}

double HeuristicSeeker::explore_heading(const World& world) {
  const auto& sc = world.config().seeker;
  const double loop_half = std::max(0.5, world.scene().half_size - sc.explore_inset);
  return wall_loop_heading(world.seekers()[index_].pose.position, loop_half, sc.explore_lookahead,
                           explore_direction_);
}

// Keep the heading if clear; else the first clear offset 0, +-10, ..., +-50 whose
// side rays are clear too; else turn away by blocked_turn.
double HeuristicSeeker::avoid_obstacles(const World& world, double desired, double range) const {
  const auto& sc = world.config().seeker;
  const StaticScene& scene = world.scene();
  const Vec2& p = world.seekers()[index_].pose.position;
  if (scene.clear(p, desired, range, sc.ray_clearance)) return desired;
  const double side = deg2rad(sc.side_ray);
  auto clear_with_sides = [&](double a) {
    return scene.clear(p, a, range, sc.ray_clearance) && scene.clear(p, a - side, range, sc.ray_clearance) &&
           scene.clear(p, a + side, range, sc.ray_clearance);
  };
  const int steps = static_cast<int>(std::floor(sc.avoid_max / sc.avoid_step + 1e-9));
  for (int k = 0; k <= steps; ++k) {
    for (int sign : {1, -1}) {
      const double candidate = desired + sign * deg2rad(k * sc.avoid_step);
      if (clear_with_sides(candidate)) return wrap_angle(candidate);
      if (k == 0) break;
    }
  }
  return wrap_angle(world.seekers()[index_].pose.yaw + deg2rad(sc.blocked_turn));
}

}  // namespace hns
