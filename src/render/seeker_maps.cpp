#include "hns/render/seeker_maps.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace hns {

SeekerMaps::SeekerMaps(const SimConfig& sim, const ObservationConfig& obs, SceneRenderer& renderer)
    : sim_(sim), obs_(obs), renderer_(renderer), size_(renderer.pixels().size) {}

void SeekerMaps::begin_episode(const std::vector<Obstacle>& obstacles, int num_seekers) {
  renderer_.set_obstacles(obstacles);
  const size_t pixels = static_cast<size_t>(size_) * size_;
  memory_.assign(num_seekers, std::vector<uint8_t>(pixels * 3, 0));
  observation_.assign(num_seekers, std::vector<uint8_t>(pixels * 4, 0));
}

void SeekerMaps::update(const StepState& state) {
  const std::vector<uint8_t>& live = renderer_.draw_live(state);
  for (int s = 0; s < seekers(); ++s) refresh(s, state.seekers[s].position, live);
  const std::vector<uint8_t>& bits = renderer_.draw_seeker_bits(state);
  for (int s = 0; s < seekers(); ++s) compose(s, bits);
}

// Copies the pixels whose centres lie in the square around the seeker (and, in
// line-of-sight mode, are not hidden behind an obstacle) from the live frame.
void SeekerMaps::refresh(int s, const Vec2& position, const std::vector<uint8_t>& live) {
  const PixelMap& pm = renderer_.pixels();
  const double px = pm.pixel(), half = obs_.view_half;
  const int col0 = std::max(0, int(std::ceil((position.x() - half + pm.extent) / px - 0.5)));
  const int col1 = std::min(size_ - 1, int(std::floor((position.x() + half + pm.extent) / px - 0.5)));
  const int row0 = std::max(0, int(std::ceil((pm.extent - (position.y() + half)) / px - 0.5)));
  const int row1 = std::min(size_ - 1, int(std::floor((pm.extent - (position.y() - half)) / px - 0.5)));
  const bool line_of_sight = obs_.reveal == "line_of_sight";
  const StaticScene& scene = renderer_.scene();
  std::vector<uint8_t>& mem = memory_[s];
  for (int row = row0; row <= row1; ++row) {
    for (int col = col0; col <= col1; ++col) {
      if (line_of_sight) {
        // Visible if the sight line reaches the pixel (or its surface) unblocked.
        const Vec2 target(pm.column_x(col), pm.row_y(row));
        const Vec2 d = target - position;
        const double len = d.norm();
        if (len > px && scene.cast(position, d / len, len, 0.0) < len - px) continue;
      }
      const size_t p = static_cast<size_t>(row) * size_ + col;
      std::memcpy(&mem[p * 3], &live[p * 4], 3);
    }
  }
}

// Memory, then every seeker's disc (red) on top, then the self mask.
void SeekerMaps::compose(int s, const std::vector<uint8_t>& bits) {
  const size_t pixels = static_cast<size_t>(size_) * size_;
  const uint8_t self = static_cast<uint8_t>(1u << s);
  const uint8_t shown = obs_.teammates ? 0xFF : self;
  const std::vector<uint8_t>& mem = memory_[s];
  std::vector<uint8_t>& out = observation_[s];
  for (size_t p = 0; p < pixels; ++p) {
    const uint8_t b = bits[p];
    uint8_t* o = &out[p * 4];
    if (b & shown) {
      o[0] = kSeekerColour.r, o[1] = kSeekerColour.g, o[2] = kSeekerColour.b;
    } else {
      o[0] = mem[p * 3], o[1] = mem[p * 3 + 1], o[2] = mem[p * 3 + 2];
    }
    o[3] = (b & self) ? 255 : 0;
  }
}

FrameHistory::FrameHistory(int frames, int spacing, int size)
    : frames_(frames), spacing_(spacing), size_(size), capacity_((frames - 1) * spacing + 1) {
  ring_.assign(capacity_, {});
}

void FrameHistory::clear() { count_ = 0; }

// Frames are kept planar (4 x H x W), so a stack is five block copies.
void FrameHistory::push(const std::vector<uint8_t>& observation_hwc) {
  const size_t plane = static_cast<size_t>(size_) * size_;
  std::vector<uint8_t>& slot = ring_[count_ % capacity_];
  slot.resize(plane * 4);
  for (int c = 0; c < 4; ++c) {
    uint8_t* dst = slot.data() + c * plane;
    const uint8_t* src = observation_hwc.data() + c;
    for (size_t p = 0; p < plane; ++p) dst[p] = src[p * 4];
  }
  ++count_;
}

std::vector<int> FrameHistory::stack_steps(int t, int frames, int spacing) {
  std::vector<int> steps(frames);
  for (int i = 0; i < frames; ++i) steps[i] = std::max(t - spacing * (frames - 1 - i), t % spacing);
  return steps;
}

void FrameHistory::stack(uint8_t* out) const {
  const int t = count_ - 1;
  const size_t frame_bytes = static_cast<size_t>(size_) * size_ * 4;
  const std::vector<int> steps = stack_steps(t, frames_, spacing_);
  for (int i = 0; i < frames_; ++i) std::memcpy(out + i * frame_bytes, ring_[steps[i] % capacity_].data(), frame_bytes);
}

}  // namespace hns
