#include "hns/sim/map.hpp"

#include <cmath>

namespace hns {

namespace {

// A bar of the given length and thickness, centred at `local` in the obstacle's
// frame and running along `bar_angle` in that frame.
Shape bar(const Obstacle& o, Vec2 local, double length, double thickness, double bar_angle) {
  const double c = std::cos(o.yaw), s = std::sin(o.yaw);
  const Vec2 centre = o.position + Vec2(c * local.x() - s * local.y(), s * local.x() + c * local.y());
  return Shape::box(centre, Vec2(length / 2, thickness / 2), o.yaw + bar_angle);
}

// One coordinate of an obstacle centre in [lo, hi]: on the 1 m grid's cell
// centres (public code) or continuous.
double place_coordinate(double lo, double hi, bool grid, Rng& rng) {
  if (!grid) return rng.uniform(lo, hi);
  const double first = std::ceil(lo - 0.5) + 0.5;
  const int cells = static_cast<int>(std::floor(hi - first + 1e-9)) + 1;
  if (cells <= 0) return rng.uniform(lo, hi);
  return first + rng.below(cells);
}

// An obstacle of `type` at `position`, turned by a random yaw.
Obstacle turned_obstacle(ObstacleType type, Vec2 position, Rng& rng) {
  return {type, position, rng.uniform(0.0, 2.0 * kPi)};
}

Obstacle random_obstacle(Vec2 position, Rng& rng) {
  const auto type = static_cast<ObstacleType>(rng.below(4));
  return turned_obstacle(type, position, rng);
}

bool spawn_ok(const Vec2& p, const std::vector<Pose>& placed, const SimConfig& cfg, const StaticScene& scene) {
  for (const Shape& s : scene.shapes)
    if (box_overlaps(s, p, cfg.spawn.clear_half_size)) return false;
  for (const Pose& other : placed)
    if ((other.position - p).norm() < cfg.spawn.min_separation) return false;
  return true;
}

// A point uniform over the area of the square ring.
Vec2 ring_point(const SpawnConfig& cfg, Rng& rng) {
  for (;;) {
    const Vec2 p(rng.uniform(-cfg.ring_outer, cfg.ring_outer), rng.uniform(-cfg.ring_outer, cfg.ring_outer));
    if (std::max(std::abs(p.x()), std::abs(p.y())) >= cfg.ring_inner) return p;
  }
}

}  // namespace

std::vector<Shape> obstacle_shapes(const Obstacle& o, const ObstacleConfig& cfg) {
  switch (o.type) {
    case ObstacleType::Wall:
      return {bar(o, {0, 0}, cfg.wall_length, cfg.wall_thickness, 0.0)};
    case ObstacleType::Cylinder:
      return {Shape::circle(o.position, cfg.cylinder_diameter / 2)};
    case ObstacleType::LShape: {
      // Bars along +x and +y from a shared corner; the L's bounding square is centred on position.
      const double l = cfg.l_bar_length, t = cfg.l_bar_thickness;
      const Vec2 corner(-(l - t) / 2, -(l - t) / 2);
      return {bar(o, corner + Vec2((l - t) / 2, 0), l, t, 0.0),
              bar(o, corner + Vec2(0, (l - t) / 2), l, t, kPi / 2)};
    }
    case ObstacleType::Cross:
      return {bar(o, {0, 0}, cfg.cross_bar_length, cfg.cross_bar_thickness, 0.0),
              bar(o, {0, 0}, cfg.cross_bar_length, cfg.cross_bar_thickness, kPi / 2)};
  }
  return {};
}

MapLayout make_layout(std::vector<Obstacle> obstacles, const SimConfig& cfg) {
  MapLayout layout;
  layout.obstacles = std::move(obstacles);
  layout.scene.half_size = cfg.arena.half_size;
  for (const Obstacle& o : layout.obstacles)
    for (const Shape& s : obstacle_shapes(o, cfg.obstacles)) layout.scene.shapes.push_back(s);
  return layout;
}

namespace {

// The robot arena: each listed kind once, centres uniform in the scatter square and
// at least scatter_separation apart (the last try is kept if none is).
std::vector<Obstacle> scatter_obstacles(const ObstacleConfig& oc, Rng& rng) {
  std::vector<Obstacle> obstacles;
  const std::vector<int> kinds = obstacle_kinds(oc.scatter_kinds).value_or(std::vector<int>{});
  for (int kind : kinds) {
    Vec2 p;
    for (int attempt = 0; attempt < 1000; ++attempt) {
      p = Vec2(rng.uniform(-oc.scatter_extent, oc.scatter_extent), rng.uniform(-oc.scatter_extent, oc.scatter_extent));
      bool apart = true;
      for (const Obstacle& o : obstacles) apart = apart && (o.position - p).norm() >= oc.scatter_separation;
      if (apart) break;
    }
    obstacles.push_back(turned_obstacle(static_cast<ObstacleType>(kind), p, rng));
  }
  return obstacles;
}

}  // namespace

MapLayout generate_map(const SimConfig& cfg, Rng& rng) {
  const auto& oc = cfg.obstacles;
  if (oc.layout == ObstacleLayout::Scatter) return make_layout(scatter_obstacles(oc, rng), cfg);
  const bool grid = oc.placement == ObstaclePlacement::Grid;
  std::vector<Obstacle> obstacles;
  // One obstacle per quadrant, centred at about (+-10, +-10).
  const int signs[4][2] = {{1, 1}, {-1, 1}, {-1, -1}, {1, -1}};
  for (const auto& sign : signs) {
    const double x = sign[0] * place_coordinate(oc.quadrant_min, oc.quadrant_max, grid, rng);
    const double y = sign[1] * place_coordinate(oc.quadrant_min, oc.quadrant_max, grid, rng);
    obstacles.push_back(random_obstacle({x, y}, rng));
  }
  // One near the centre.
  if (oc.centre_obstacle) {
    const double x = place_coordinate(-oc.centre_extent, oc.centre_extent, grid, rng);
    const double y = place_coordinate(-oc.centre_extent, oc.centre_extent, grid, rng);
    obstacles.push_back(random_obstacle({x, y}, rng));
  }
  return make_layout(std::move(obstacles), cfg);
}

std::vector<Pose> generate_spawns(const SimConfig& cfg, const StaticScene& scene, int count, Rng& rng) {
  std::vector<Pose> placed;
  for (int i = 0; i < count; ++i) {
    Vec2 p = ring_point(cfg.spawn, rng);
    for (int attempt = 1; attempt < cfg.spawn.max_tries && !spawn_ok(p, placed, cfg, scene); ++attempt)
      p = ring_point(cfg.spawn, rng);
    placed.push_back({p, rng.uniform(-kPi, kPi)});
  }
  return placed;
}

}  // namespace hns
