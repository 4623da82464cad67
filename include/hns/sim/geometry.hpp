#pragma once
// 2D geometry of the arena: obstacle shapes, ray casts and overlap tests.
//
// The heuristics cast many short rays every physics step; casting them here,
// analytically against a handful of boxes and circles, is far cheaper than
// Box2D's broad-phase queries and gives the same answers.
#include <Eigen/Core>
#include <cmath>
#include <vector>

namespace hns {

using Vec2 = Eigen::Vector2d;

constexpr double kPi = 3.14159265358979323846;
constexpr double deg2rad(double deg) { return deg * kPi / 180.0; }
constexpr double rad2deg(double rad) { return rad * 180.0 / kPi; }

// Wraps an angle to (-pi, pi].
double wrap_angle(double a);
inline Vec2 unit(double angle) { return {std::cos(angle), std::sin(angle)}; }
inline double heading_of(const Vec2& v) { return std::atan2(v.y(), v.x()); }

// An oriented box or a circle: the pieces obstacles are made of.
struct Shape {
  enum class Kind { Box, Circle } kind = Kind::Box;
  Vec2 centre{0, 0};
  Vec2 half{0, 0};     // box half-extents in its own frame
  double angle = 0.0;  // box orientation (rad)
  double radius = 0.0; // circle radius
  double bound = 0.0;  // radius of a circle around centre that holds the shape

  static Shape box(Vec2 centre, Vec2 half, double angle);
  static Shape circle(Vec2 centre, double radius);
};

// Distance along a ray (origin, unit dir) to the shape grown by `margin`, or +inf.
double ray_hit(const Shape& s, const Vec2& origin, const Vec2& dir, double margin);

// Distance from a point to the shape's surface (0 inside).
double distance_to(const Shape& s, const Vec2& p);

// Whether an axis-aligned box (centre, half-size) overlaps the shape.
bool box_overlaps(const Shape& s, const Vec2& centre, double half);

// Whether the segment a-b passes through the shape.
bool segment_hits(const Shape& s, const Vec2& a, const Vec2& b);

// The static scene for queries: obstacle shapes and the square boundary.
struct StaticScene {
  std::vector<Shape> shapes;
  double half_size = 25.0;  // inner faces of the boundary walls at +-half_size

  // Nearest hit along a ray within max_range (obstacles grown by margin; with
  // `walls`, also the boundary faces pulled in by margin); max_range if none.
  double cast(const Vec2& origin, const Vec2& dir, double max_range, double margin, bool walls = false) const;
  // Whether a ray is free of obstacles for `range` (the heuristics' ray test:
  // boundary walls are handled by their own wall rules).
  bool clear(const Vec2& origin, double angle, double range, double margin) const {
    return cast(origin, unit(angle), range, margin) >= range;
  }
  // Line of sight between two points (obstacles only; walls never block inside).
  bool visible(const Vec2& a, const Vec2& b) const;
  // Distance to the nearest boundary wall face.
  double wall_distance(const Vec2& p) const;
};

}  // namespace hns
