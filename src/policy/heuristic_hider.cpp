#include "hns/policy/heuristic_hider.hpp"

#include <array>
#include <cmath>

namespace hns {

namespace {

constexpr int kBins = 360;

int bin_of(double angle) {
  double deg = std::fmod(rad2deg(angle), 360.0);
  if (deg < 0) deg += 360.0;
  return static_cast<int>(deg) % kBins;
}

// Per 1-degree bin: free (< 0) or blocked, with the blocker's distance and, for
// walls, the wall's outward normal.
struct BinCircle {
  std::array<double, kBins> blocked_distance;
  std::array<double, kBins> wall_normal;  // NaN for a seeker
  BinCircle() {
    blocked_distance.fill(-1.0);
    wall_normal.fill(std::nan(""));
  }
  static int wrap(int bin) { return (bin % kBins + kBins) % kBins; }
  void block(int bin, double distance, double normal) {
    double& d = blocked_distance[wrap(bin)];
    if (d >= 0 && d <= distance) return;
    d = distance;
    wall_normal[wrap(bin)] = normal;
  }
  bool blocked(int bin) const { return blocked_distance[wrap(bin)] >= 0; }
  double distance(int bin) const { return blocked_distance[wrap(bin)]; }
  double normal(int bin) const { return wall_normal[wrap(bin)]; }
};

// Whether direction d moves, along `axis`, toward a boundary wall closer than margin.
bool heads_into_wall(const Vec2& position, const Vec2& d, int axis, double half_size, double margin) {
  return (half_size - position[axis] < margin && d[axis] > 0) || (half_size + position[axis] < margin && d[axis] < 0);
}

}  // namespace

EscapeArc widest_escape_arc(const std::vector<Blocker>& seekers, const std::vector<WallArc>& walls) {
  BinCircle circle;
  for (const WallArc& w : walls) {
    const int lo = static_cast<int>(std::floor(rad2deg(w.centre - w.half_width)));
    const int hi = static_cast<int>(std::ceil(rad2deg(w.centre + w.half_width)));
    for (int b = lo; b <= hi; ++b) circle.block(b, w.edge_distance, w.centre);
  }
  for (const Blocker& s : seekers) circle.block(bin_of(s.angle), s.distance, std::nan(""));

  // Walk the circle once from a blocked bin, measuring each run of free bins.
  int first = 0;
  while (first < kBins && !circle.blocked(first)) ++first;
  EscapeArc best;
  if (first == kBins) return best;
  // A single point blocker: the whole circle is one arc from it back to itself.
  int run_start = first;
  for (int k = 1; k <= kBins; ++k) {
    const int b = first + k;
    if (!circle.blocked(b)) continue;
    const int width_bins = b - run_start;  // from blocker to blocker
    if (width_bins > 1 && deg2rad(width_bins) > best.width) {
      best.start = deg2rad(run_start + 0.5);
      best.width = deg2rad(width_bins);
      best.start_distance = std::max(circle.distance(run_start), 1e-3);
      best.end_distance = std::max(circle.distance(b), 1e-3);
      best.start_wall = circle.normal(run_start);
      best.end_wall = circle.normal(b);
    }
    run_start = b;
  }
  return best;
}

double slide_along_walls(const Vec2& position, double heading, double half_size, double margin) {
  Vec2 d = unit(heading);
  bool changed = false;
  for (int axis = 0; axis < 2; ++axis) {
    if (!heads_into_wall(position, d, axis, half_size, margin)) continue;
    d[axis] = 0.0;
    changed = true;
  }
  if (!changed) return heading;
  // Cornered with nothing left: leave along the corner's diagonal.
  if (d.squaredNorm() < 1e-6) d = Vec2(-position.x(), -position.y());
  return heading_of(d);
}

double turn_away_from_walls(const Vec2& position, double heading, double half_size, double margin) {
  Vec2 d = unit(heading);
  for (int axis = 0; axis < 2; ++axis)
    if (heads_into_wall(position, d, axis, half_size, margin)) d[axis] = -d[axis];
  return heading_of(d);
}

double HeuristicHider::heading(const World& world) {
  const Agent& me = world.hiders()[index_];
  if (!me.alive) return me.pose.yaw;
  const auto& hc = world.config().hider;
  const std::vector<Blocker> seekers = sensed_seekers(world);

  double desired = me.pose.yaw;  // no seeker: keep going
  if (!seekers.empty()) {
    desired = escape_heading(world, seekers);
  } else {
    hold_left_ = 0.0;
    desired = turn_away_from_walls(me.pose.position, desired, world.scene().half_size, hc.wall_margin);
  }
  // Slide along walls, avoid obstacles, then keep clear of the walls.
  const double half = world.scene().half_size;
  desired = slide_along_walls(me.pose.position, desired, half, hc.wall_margin);
  desired = avoid_obstacles(world, desired);
  return slide_along_walls(me.pose.position, desired, half, hc.wall_margin);
}

std::vector<Blocker> HeuristicHider::sensed_seekers(const World& world) const {
  const auto& hc = world.config().hider;
  const Vec2& p = world.hiders()[index_].pose.position;
  std::vector<Blocker> sensed;
  for (const Agent& s : world.seekers()) {
    const Vec2 d = s.pose.position - p;
    const double distance = d.norm();
    if (distance > hc.sense_radius) continue;
    if (hc.occlusion && !world.scene().visible(p, s.pose.position)) continue;
    sensed.push_back({heading_of(d), distance});
  }
  return sensed;
}

// Walls within wall_sense block the arc of directions whose rays reach them
// within wall_sense.
std::vector<WallArc> HeuristicHider::nearby_walls(const World& world) const {
  const auto& hc = world.config().hider;
  const Vec2& p = world.hiders()[index_].pose.position;
  const double half = world.scene().half_size;
  std::vector<WallArc> walls;
  const double gaps[4] = {half - p.x(), half - p.y(), half + p.x(), half + p.y()};
  const double normals[4] = {0.0, kPi / 2, kPi, -kPi / 2};
  for (int i = 0; i < 4; ++i) {
    if (gaps[i] >= hc.wall_sense) continue;
    const double half_width = std::acos(std::clamp(gaps[i] / hc.wall_sense, 0.0, 1.0));
    walls.push_back({normals[i], half_width, hc.wall_sense});
  }
  return walls;
}

// Flee, run along the open side, or run through the widest gap (held while surrounded).
double HeuristicHider::escape_heading(const World& world, const std::vector<Blocker>& seekers) {
  const double dt = world.dt();
  if (hold_left_ > 0.0) {
    hold_left_ -= dt;
    return held_heading_;
  }
  const std::vector<WallArc> walls = nearby_walls(world);
  // One seeker in the open: flee straight away from it.
  if (seekers.size() == 1 && walls.empty()) return wrap_angle(seekers[0].angle + kPi);
  const EscapeArc arc = widest_escape_arc(seekers, walls);
  if (arc.width <= 0.0) return wrap_angle(seekers[0].angle + kPi);
  // At a wall (closer than wall_margin) the way out is along it.
  const Vec2& p = world.hiders()[index_].pose.position;
  const bool at_wall = world.scene().wall_distance(p) < world.config().hider.wall_margin;
  const double aim = wrap_angle(arc.aim(at_wall));
  // Surrounded (no open half-plane): commit to the gap for gap_hold seconds.
  if (arc.width < kPi) {
    hold_left_ = world.config().hider.gap_hold - dt;
    held_heading_ = aim;
  }
  return aim;
}

// Rotate the heading in avoid_step steps (alternating sides) until the rays at it
// and +-side_ray are clear for ray_range.
double HeuristicHider::avoid_obstacles(const World& world, double desired) const {
  const auto& hc = world.config().hider;
  const StaticScene& scene = world.scene();
  const Vec2& p = world.hiders()[index_].pose.position;
  const double side = deg2rad(hc.side_ray);
  auto clear = [&](double a) {
    return scene.clear(p, a, hc.ray_range, hc.ray_clearance) &&
           scene.clear(p, a - side, hc.ray_range, hc.ray_clearance) &&
           scene.clear(p, a + side, hc.ray_range, hc.ray_clearance);
  };
  if (clear(desired)) return desired;
  const int steps = static_cast<int>(180.0 / hc.avoid_step);
  for (int k = 1; k <= steps; ++k)
    for (int sign : {1, -1}) {
      const double candidate = desired + sign * deg2rad(k * hc.avoid_step);
      if (clear(candidate)) return wrap_angle(candidate);
    }
  return desired;
}

}  // namespace hns
