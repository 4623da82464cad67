#pragma once
// Orthographic top-down drawing of the arena.
//
// The static layer (floor, walls, obstacles) is rasterised through OSMesa once
// per episode; the agents' discs are painted over it every decision step with
// the same pixel-centre rule GL uses for polygons. The frames are those of
// drawing everything through GL each step, at a fraction of the cost.
//
// Works with: SeekerMaps (which keeps each seeker's memory from these frames),
// replay/export (god views), and the state at one decision step (StepState),
// taken alike from a live World or a dataset record.
#include <cstdint>
#include <vector>

#include "hns/config/config.hpp"
#include "hns/render/gl_context.hpp"
#include "hns/sim/map.hpp"
#include "hns/sim/step_state.hpp"
#include "hns/sim/trajectory.hpp"
#include "hns/sim/world.hpp"

namespace hns {

struct Rgb {
  uint8_t r, g, b;
};
// The spec's colours.
constexpr Rgb kUnseenColour{0, 0, 0}, kFloorColour{190, 153, 108}, kObstacleColour{58, 58, 58},
    kWallColour{250, 166, 41}, kSeekerColour{255, 0, 0}, kHiderColour{0, 255, 0};


// World metres <-> pixels of a square image of the arena and its walls.
struct PixelMap {
  int size = 156;
  double extent = 25.5;  // the image spans [-extent, extent] in x and y
  double pixel() const { return 2 * extent / size; }
  double column_x(int col) const { return -extent + (col + 0.5) * pixel(); }
  double row_y(int row) const { return extent - (row + 0.5) * pixel(); }
};

class SceneRenderer {
 public:
  SceneRenderer(const SimConfig& sim, int size);

  void set_obstacles(const std::vector<Obstacle>& obstacles);
  const PixelMap& pixels() const { return map_; }
  const StaticScene& scene() const { return scene_; }

  // Floor, walls, obstacles and alive hiders, no seekers: RGBA, row 0 at the top.
  const std::vector<uint8_t>& draw_live(const StepState& state);
  // Everything (a god view), seekers too: RGBA.
  const std::vector<uint8_t>& draw_all(const StepState& state);
  // The static layer of this episode (floor, walls, obstacles): RGBA.
  const std::vector<uint8_t>& static_layer() const { return static_; }
  // Appends the index (row * size + column) of every pixel of a disc of the
  // agents' radius at `centre`, by the rule the draw_* calls paint with.
  void disc_pixels(const Vec2& centre, std::vector<uint32_t>& out) const;
  // A hider's circular egocentric view: `radius` metres around hider h, world
  // axes, `size` x `size` RGB, black outside the circle (sampled from draw_all).
  std::vector<uint8_t> hider_view(const StepState& state, int h, double radius, int size);

 private:
  void draw_static();
  void draw_thin_geometry();
  // Calls paint(pixel index) for every pixel whose centre lies in the disc.
  template <class Paint>
  void for_disc_pixels(const Vec2& centre, double radius, Paint&& paint) const;
  SimConfig sim_;
  PixelMap map_;
  GlContext gl_;
  std::vector<Obstacle> obstacles_;
  StaticScene scene_;
  std::vector<uint8_t> static_, live_, all_;
};

}  // namespace hns
