#include "hns/sim/geometry.hpp"

#include <algorithm>
#include <limits>

namespace hns {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// Point in a box's own frame.
Vec2 to_local(const Shape& s, const Vec2& p) {
  const double c = std::cos(s.angle), sn = std::sin(s.angle);
  const Vec2 d = p - s.centre;
  return {c * d.x() + sn * d.y(), -sn * d.x() + c * d.y()};
}
Vec2 dir_to_local(const Shape& s, const Vec2& d) {
  const double c = std::cos(s.angle), sn = std::sin(s.angle);
  return {c * d.x() + sn * d.y(), -sn * d.x() + c * d.y()};
}

// Slab test of a ray against an axis-aligned box centred at the origin.
double ray_aabb(const Vec2& o, const Vec2& d, const Vec2& half) {
  double t_near = -kInf, t_far = kInf;
  for (int axis = 0; axis < 2; ++axis) {
    if (std::abs(d[axis]) < 1e-12) {
      if (std::abs(o[axis]) > half[axis]) return kInf;
      continue;
    }
    double t1 = (-half[axis] - o[axis]) / d[axis];
    double t2 = (half[axis] - o[axis]) / d[axis];
    if (t1 > t2) std::swap(t1, t2);
    t_near = std::max(t_near, t1);
    t_far = std::min(t_far, t2);
  }
  if (t_near > t_far || t_far < 0) return kInf;
  return std::max(t_near, 0.0);
}

double ray_circle(const Vec2& o, const Vec2& d, const Vec2& c, double r) {
  const Vec2 m = o - c;
  const double b = m.dot(d);
  const double cc = m.squaredNorm() - r * r;
  if (cc <= 0) return 0.0;  // starts inside
  if (b > 0) return kInf;
  const double disc = b * b - cc;
  if (disc < 0) return kInf;
  return -b - std::sqrt(disc);
}
}  // namespace

double wrap_angle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0) a += 2.0 * kPi;
  return a - kPi;
}

Shape Shape::box(Vec2 centre, Vec2 half, double angle) {
  Shape s;
  s.kind = Kind::Box;
  s.centre = centre;
  s.half = half;
  s.angle = angle;
  s.bound = half.norm();
  return s;
}

Shape Shape::circle(Vec2 centre, double radius) {
  Shape s;
  s.kind = Kind::Circle;
  s.centre = centre;
  s.radius = radius;
  s.bound = radius;
  return s;
}

double ray_hit(const Shape& s, const Vec2& origin, const Vec2& dir, double margin) {
  if (s.kind == Shape::Kind::Circle) return ray_circle(origin, dir, s.centre, s.radius + margin);
  return ray_aabb(to_local(s, origin), dir_to_local(s, dir), s.half + Vec2(margin, margin));
}

double distance_to(const Shape& s, const Vec2& p) {
  if (s.kind == Shape::Kind::Circle) return std::max(0.0, (p - s.centre).norm() - s.radius);
  const Vec2 q = to_local(s, p).cwiseAbs() - s.half;
  return q.cwiseMax(0.0).norm();
}

bool box_overlaps(const Shape& s, const Vec2& centre, double half) {
  if (s.kind == Shape::Kind::Circle) {
    const Vec2 d = (s.centre - centre).cwiseAbs() - Vec2(half, half);
    return d.cwiseMax(0.0).norm() <= s.radius;
  }
  // Separating-axis test between the square (axes x, y) and the oriented box.
  const double c = std::cos(s.angle), sn = std::sin(s.angle);
  const Vec2 axes[4] = {{1, 0}, {0, 1}, {c, sn}, {-sn, c}};
  const Vec2 u = axes[2], v = axes[3];
  const Vec2 d = s.centre - centre;
  for (const Vec2& axis : axes) {
    const double r_square = half * (std::abs(axis.x()) + std::abs(axis.y()));
    const double r_box = s.half.x() * std::abs(axis.dot(u)) + s.half.y() * std::abs(axis.dot(v));
    if (std::abs(d.dot(axis)) > r_square + r_box) return false;
  }
  return true;
}

bool segment_hits(const Shape& s, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len = ab.norm();
  if (len < 1e-12) return distance_to(s, a) <= 0.0;
  return ray_hit(s, a, ab / len, 0.0) <= len;
}

double StaticScene::cast(const Vec2& origin, const Vec2& dir, double max_range, double margin, bool walls) const {
  double best = max_range;
  // Boundary walls: the inner faces, pulled in by margin.
  const double face = half_size - margin;
  for (int axis = 0; axis < 2 && walls; ++axis) {
    if (dir[axis] > 1e-12) best = std::min(best, std::max(0.0, (face - origin[axis]) / dir[axis]));
    if (dir[axis] < -1e-12) best = std::min(best, std::max(0.0, (-face - origin[axis]) / dir[axis]));
  }
  for (const Shape& s : shapes) {
    // Cheap reject: the shape's bounding circle lies beyond the ray's reach.
    const Vec2 to_c = s.centre - origin;
    const double reach = s.bound + margin;
    const double along = to_c.dot(dir);
    if (along < -reach || along > best + reach) continue;
    if (to_c.squaredNorm() - along * along > reach * reach) continue;
    best = std::min(best, ray_hit(s, origin, dir, margin));
  }
  return best;
}

bool StaticScene::visible(const Vec2& a, const Vec2& b) const {
  for (const Shape& s : shapes)
    if (segment_hits(s, a, b)) return false;
  return true;
}

double StaticScene::wall_distance(const Vec2& p) const {
  return half_size - std::max(std::abs(p.x()), std::abs(p.y()));
}

}  // namespace hns
