#include "hns/render/scene_renderer.hpp"

#include <GL/gl.h>

#include <cmath>
#include <cstring>

namespace hns {

namespace {

void colour(Rgb c) { glColor3ub(c.r, c.g, c.b); }

void draw_box(const Vec2& centre, const Vec2& half, double angle) {
  const Vec2 u = unit(angle) * half.x(), v = unit(angle + kPi / 2) * half.y();
  glBegin(GL_QUADS);
  const Vec2 corners[4] = {centre - u - v, centre + u - v, centre + u + v, centre - u + v};
  for (const Vec2& p : corners) glVertex2d(p.x(), p.y());
  glEnd();
}

void draw_disc(const Vec2& centre, double radius, int segments) {
  glBegin(GL_TRIANGLE_FAN);
  glVertex2d(centre.x(), centre.y());
  for (int k = 0; k <= segments; ++k) {
    const Vec2 p = centre + unit(2 * kPi * k / segments) * radius;
    glVertex2d(p.x(), p.y());
  }
  glEnd();
}

}  // namespace

SceneRenderer::SceneRenderer(const SimConfig& sim, int size)
    : sim_(sim), map_{size, sim.arena.half_size + sim.arena.wall_thickness}, gl_(size, size) {
  scene_.half_size = sim.arena.half_size;
  glViewport(0, 0, size, size);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glOrtho(-map_.extent, map_.extent, -map_.extent, map_.extent, -1, 1);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_DITHER);
}

void SceneRenderer::set_obstacles(const std::vector<Obstacle>& obstacles) {
  obstacles_ = obstacles;
  scene_ = make_layout(obstacles, sim_).scene;
  gl_.make_current();
  draw_static();
  glFinish();
  static_.assign(gl_.pixels(), gl_.pixels() + static_cast<size_t>(map_.size) * map_.size * 4);
}

// Walls (orange) under the floor (tan), then the obstacles (dark grey).
void SceneRenderer::draw_static() {
  glClearColor(kWallColour.r / 255.f, kWallColour.g / 255.f, kWallColour.b / 255.f, 1.f);
  glClear(GL_COLOR_BUFFER_BIT);
  const double h = sim_.arena.half_size;
  colour(kFloorColour);
  draw_box({0, 0}, {h, h}, 0.0);
  colour(kObstacleColour);
  for (const Shape& s : scene_.shapes) {
    if (s.kind == Shape::Kind::Box)
      draw_box(s.centre, s.half, s.angle);
    else
      draw_disc(s.centre, s.radius, 64);
  }
  draw_thin_geometry();
}

// On small maps a bar or the boundary wall can be thinner than the pixel grid and
// cover no pixel centre at all (at 32 x 32 a pixel is 1.59 m, the walls 0.5 m): such
// geometry is drawn again as its centre line, which GL's line rule always paints,
// so no wall or obstacle vanishes. Bars at least half a pixel thick, and walls that
// cover the outermost pixel centres (156 x 156), are drawn as they are.
void SceneRenderer::draw_thin_geometry() {
  const double px = map_.pixel();
  colour(kObstacleColour);
  glBegin(GL_LINES);
  for (const Shape& s : scene_.shapes) {
    if (s.kind != Shape::Kind::Box || 2 * std::min(s.half.x(), s.half.y()) >= px / 2) continue;
    const bool along_x = s.half.x() >= s.half.y();
    const Vec2 u = unit(s.angle + (along_x ? 0.0 : kPi / 2)) * std::max(s.half.x(), s.half.y());
    for (const Vec2& p : {Vec2(s.centre - u), Vec2(s.centre + u)}) glVertex2d(p.x(), p.y());
  }
  glEnd();
  const double h = sim_.arena.half_size;
  if (map_.extent - px / 2 >= h) return;
  // The outermost pixel centres lie on the floor: the walls' centre lines.
  const double c = h + sim_.arena.wall_thickness / 2;
  colour(kWallColour);
  glBegin(GL_LINE_LOOP);
  for (const Vec2& p : {Vec2(-c, -c), Vec2(c, -c), Vec2(c, c), Vec2(-c, c)}) glVertex2d(p.x(), p.y());
  glEnd();
}

template <class Paint>
void SceneRenderer::for_disc_pixels(const Vec2& c, double radius, Paint&& paint) const {
  const double px = map_.pixel();
  const int col0 = std::max(0, int(std::ceil((c.x() - radius + map_.extent) / px - 0.5)));
  const int col1 = std::min(map_.size - 1, int(std::floor((c.x() + radius + map_.extent) / px - 0.5)));
  const int row0 = std::max(0, int(std::ceil((map_.extent - (c.y() + radius)) / px - 0.5)));
  const int row1 = std::min(map_.size - 1, int(std::floor((map_.extent - (c.y() - radius)) / px - 0.5)));
  bool painted = false;
  for (int row = row0; row <= row1; ++row) {
    const double dy = map_.row_y(row) - c.y();
    for (int col = col0; col <= col1; ++col) {
      const double dx = map_.column_x(col) - c.x();
      if (dx * dx + dy * dy > radius * radius) continue;
      paint(static_cast<size_t>(row) * map_.size + col);
      painted = true;
    }
  }
  // On small maps (radius under ~0.7 px) a disc may cover no pixel centre: it
  // still paints the pixel it stands in, so no agent ever vanishes.
  if (painted) return;
  const int col = int(std::floor((c.x() + map_.extent) / px)), row = int(std::floor((map_.extent - c.y()) / px));
  if (col >= 0 && col < map_.size && row >= 0 && row < map_.size) paint(static_cast<size_t>(row) * map_.size + col);
}

void SceneRenderer::disc_pixels(const Vec2& centre, std::vector<uint32_t>& out) const {
  for_disc_pixels(centre, sim_.agents.radius, [&](size_t p) { out.push_back(static_cast<uint32_t>(p)); });
}

const std::vector<uint8_t>& SceneRenderer::draw_live(const StepState& state) {
  live_ = static_;
  for (size_t i = 0; i < state.hiders.size(); ++i) {
    if (!state.hider_alive[i]) continue;
    for_disc_pixels(state.hiders[i].position, sim_.agents.radius, [&](size_t p) {
      live_[p * 4] = kHiderColour.r, live_[p * 4 + 1] = kHiderColour.g, live_[p * 4 + 2] = kHiderColour.b;
    });
  }
  return live_;
}

const std::vector<uint8_t>& SceneRenderer::draw_all(const StepState& state) {
  all_ = draw_live(state);
  for (const Pose& s : state.seekers)
    for_disc_pixels(s.position, sim_.agents.radius, [&](size_t p) {
      all_[p * 4] = kSeekerColour.r, all_[p * 4 + 1] = kSeekerColour.g, all_[p * 4 + 2] = kSeekerColour.b;
    });
  return all_;
}

std::vector<uint8_t> SceneRenderer::hider_view(const StepState& state, int h, double radius, int size) {
  const std::vector<uint8_t>& all = draw_all(state);
  const Vec2 centre = state.hiders[h].position;
  std::vector<uint8_t> view(static_cast<size_t>(size) * size * 3, 0);
  for (int row = 0; row < size; ++row)
    for (int col = 0; col < size; ++col) {
      const Vec2 offset((col + 0.5) / size * 2 - 1, 1 - (row + 0.5) / size * 2);
      if (offset.squaredNorm() > 1.0) continue;
      const Vec2 p = centre + offset * radius;
      const int src_col = int((p.x() + map_.extent) / map_.pixel()), src_row = int((map_.extent - p.y()) / map_.pixel());
      if (src_col < 0 || src_row < 0 || src_col >= map_.size || src_row >= map_.size) continue;
      std::memcpy(&view[(static_cast<size_t>(row) * size + col) * 3], &all[(static_cast<size_t>(src_row) * map_.size + src_col) * 4], 3);
    }
  return view;
}

}  // namespace hns
