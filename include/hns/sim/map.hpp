#pragma once
// The immutable layout of one episode: obstacles and spawn points.
//
// Works with: World (which builds Box2D bodies from it), the renderer (which
// draws `scene.shapes`) and the dataset (which stores `obstacles`).
#include <cstdint>
#include <vector>

#include "hns/config/config.hpp"
#include "hns/sim/geometry.hpp"
#include "hns/sim/rng.hpp"
#include "hns/config/setting.hpp"

namespace hns {

// The four obstacle types of the spec; values are stored in datasets.
enum class ObstacleType : uint8_t { Wall = 0, Cylinder = 1, LShape = 2, Cross = 3 };

struct Obstacle {
  ObstacleType type = ObstacleType::Wall;
  Vec2 position{0, 0};
  double yaw = 0.0;  // rad
};

struct Pose {
  Vec2 position{0, 0};
  double yaw = 0.0;
};

struct MapLayout {
  std::vector<Obstacle> obstacles;
  StaticScene scene;  // the obstacles' shapes and the boundary, for queries
};

// The boxes and circles an obstacle is made of, in world coordinates.
std::vector<Shape> obstacle_shapes(const Obstacle& o, const ObstacleConfig& cfg);

// A layout from the given obstacles (for hand-made test scenes).
MapLayout make_layout(std::vector<Obstacle> obstacles, const SimConfig& cfg);

// Five random obstacles: one per quadrant, one near the centre.
MapLayout generate_map(const SimConfig& cfg, Rng& rng);

// Spawn poses for seekers then hiders in the square ring, each 1x1-box free of
// obstacles and min_separation from every agent placed before it.
std::vector<Pose> generate_spawns(const SimConfig& cfg, const StaticScene& scene, int count, Rng& rng);

}  // namespace hns
