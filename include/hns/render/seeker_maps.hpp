#pragma once
// Each seeker's SLAM-style map and the policy's frame stacks.
//
// Every decision step: the live scene is drawn once (SceneRenderer) and shared;
// each seeker copies the square around itself (or, with reveal: line_of_sight,
// only what it can see inside it) into its own memory; the rest keeps what was
// last seen there (stale hiders stay as ghosts; never-seen is black). Then every
// seeker's current disc is drawn on top, and a fourth channel marks its own disc.
#include <cstdint>
#include <vector>

#include "hns/config/config.hpp"
#include "hns/render/scene_renderer.hpp"

namespace hns {

class SeekerMaps {
 public:
  SeekerMaps(const SimConfig& sim, const ObservationConfig& obs, SceneRenderer& renderer);

  // New episode: memories black again.
  void begin_episode(const std::vector<Obstacle>& obstacles, int num_seekers);
  // Refreshes every memory from this step's state and composes the observations.
  void update(const StepState& state);

  int size() const { return size_; }
  int seekers() const { return static_cast<int>(memory_.size()); }
  // Seeker s's observation as planes, 4 x H x W (R, G, B, self mask 0/255), row 0
  // at the top: what FrameHistory stacks.
  const std::vector<uint8_t>& planes(int s) const { return planes_[s]; }
  // The same interleaved, H x W x 4 (views and the guide window; built on demand).
  const std::vector<uint8_t>& observation(int s) const;
  // Seeker s's memory alone, H x W x 3 (built on demand).
  std::vector<uint8_t> memory(int s) const;

 private:
  void refresh_square(int s, const Vec2& position);
  void refresh_line_of_sight(int s, const Vec2& position, const std::vector<uint8_t>& live);
  void compose(int s);

  SimConfig sim_;
  ObservationConfig obs_;
  SceneRenderer& renderer_;
  int size_ = 0;
  bool line_of_sight_ = false;                     // obs.reveal == line_of_sight
  std::vector<uint8_t> static_planes_;             // 3 x H x W: floor, walls, obstacles
  std::vector<std::vector<uint8_t>> memory_;       // per seeker, 3 x H x W
  std::vector<std::vector<uint8_t>> planes_;       // per seeker, 4 x H x W
  std::vector<std::vector<uint32_t>> discs_;       // per seeker, its disc's pixels this step
  std::vector<uint32_t> hider_pixels_;             // every alive hider's disc pixels this step
  mutable std::vector<std::vector<uint8_t>> interleaved_;
};

// The last frames of one seeker and the policy input stacked from them: frames
// at t - spacing*(N-1), ..., t - spacing, t, oldest first, 4 channels each;
// early in an episode the earliest frame on that grid (t mod spacing) repeats.
class FrameHistory {
 public:
  FrameHistory(int frames, int spacing, int size);
  void clear();
  // Appends the observation planes (4 x H x W, SeekerMaps::planes) of decision
  // step t = count().
  void push(const std::vector<uint8_t>& planes);
  int count() const { return count_; }
  // The stack at the newest step, uint8 [frames*4, H, W] (channels first).
  void stack(uint8_t* out) const;
  size_t stack_bytes() const { return static_cast<size_t>(frames_) * 4 * size_ * size_; }
  // The step index each stacked frame comes from, for step t.
  static std::vector<int> stack_steps(int t, int frames, int spacing);

 private:
  int frames_, spacing_, size_, capacity_;
  int count_ = 0;
  std::vector<std::vector<uint8_t>> ring_;
};

}  // namespace hns
