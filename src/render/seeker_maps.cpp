#include "hns/render/seeker_maps.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace hns {

SeekerMaps::SeekerMaps(const SimConfig& sim, const ObservationConfig& obs, SceneRenderer& renderer)
    : sim_(sim),
      obs_(obs),
      renderer_(renderer),
      size_(renderer.pixels().size),
      line_of_sight_(obs.reveal == Reveal::LineOfSight) {}

namespace {

// channels interleaved values (H x W x channels) <-> channels planes of `plane`
// values each; `stride` is the interleaved pixel's width (RGBA read as RGB: 4).
void to_planes(const uint8_t* interleaved, int channels, int stride, size_t plane, uint8_t* planes) {
  for (int c = 0; c < channels; ++c)
    for (size_t p = 0; p < plane; ++p) planes[c * plane + p] = interleaved[p * stride + c];
}

std::vector<uint8_t> interleaved(const uint8_t* planes, int channels, size_t plane) {
  std::vector<uint8_t> out(plane * channels);
  for (int c = 0; c < channels; ++c)
    for (size_t p = 0; p < plane; ++p) out[p * channels + c] = planes[c * plane + p];
  return out;
}

}  // namespace

void SeekerMaps::begin_episode(const std::vector<Obstacle>& obstacles, int num_seekers) {
  renderer_.set_obstacles(obstacles);
  const size_t pixels = static_cast<size_t>(size_) * size_;
  // The static layer once per episode, as planes: a refresh is then row copies.
  static_planes_.resize(pixels * 3);
  to_planes(renderer_.static_layer().data(), 3, 4, pixels, static_planes_.data());
  memory_.assign(num_seekers, std::vector<uint8_t>(pixels * 3, 0));
  planes_.assign(num_seekers, std::vector<uint8_t>(pixels * 4, 0));
  discs_.assign(num_seekers, {});
  interleaved_.assign(num_seekers, {});
}

void SeekerMaps::update(const StepState& state) {
  for (int s = 0; s < seekers(); ++s) {
    discs_[s].clear();
    renderer_.disc_pixels(state.seekers[s].position, discs_[s]);
  }
  if (line_of_sight_) {
    const std::vector<uint8_t>& live = renderer_.draw_live(state);
    for (int s = 0; s < seekers(); ++s) refresh_line_of_sight(s, state.seekers[s].position, live);
  } else {
    hider_pixels_.clear();
    for (size_t h = 0; h < state.hiders.size(); ++h)
      if (state.hider_alive[h]) renderer_.disc_pixels(state.hiders[h].position, hider_pixels_);
    for (int s = 0; s < seekers(); ++s) refresh_square(s, state.seekers[s].position);
  }
  for (int s = 0; s < seekers(); ++s) compose(s);
}

namespace {

// The pixels whose centres lie in the square of half-size `half` around `position`.
struct PixelRect {
  int col0, col1, row0, row1;
  bool contains(int row, int col) const { return row >= row0 && row <= row1 && col >= col0 && col <= col1; }
};

PixelRect square_around(const PixelMap& pm, const Vec2& position, double half) {
  const double px = pm.pixel();
  return {std::max(0, int(std::ceil((position.x() - half + pm.extent) / px - 0.5))),
          std::min(pm.size - 1, int(std::floor((position.x() + half + pm.extent) / px - 0.5))),
          std::max(0, int(std::ceil((pm.extent - (position.y() + half)) / px - 0.5))),
          std::min(pm.size - 1, int(std::floor((pm.extent - (position.y() - half)) / px - 0.5)))};
}

}  // namespace

// The square around the seeker takes the live scene: the static layer's rows,
// then the alive hiders' discs inside it (the live frame, without building it).
void SeekerMaps::refresh_square(int s, const Vec2& position) {
  const PixelRect r = square_around(renderer_.pixels(), position, obs_.view_half);
  if (r.col1 < r.col0) return;
  const size_t plane = static_cast<size_t>(size_) * size_, width = static_cast<size_t>(r.col1 - r.col0 + 1);
  std::vector<uint8_t>& mem = memory_[s];
  for (int c = 0; c < 3; ++c)
    for (int row = r.row0; row <= r.row1; ++row) {
      const size_t at = c * plane + static_cast<size_t>(row) * size_ + r.col0;
      std::memcpy(&mem[at], &static_planes_[at], width);
    }
  for (uint32_t p : hider_pixels_) {
    if (!r.contains(static_cast<int>(p / size_), static_cast<int>(p % size_))) continue;
    mem[p] = kHiderColour.r, mem[plane + p] = kHiderColour.g, mem[2 * plane + p] = kHiderColour.b;
  }
}

// Line of sight: the pixels of the square that the sight line reaches (or whose
// surface it reaches) unblocked take the live frame.
void SeekerMaps::refresh_line_of_sight(int s, const Vec2& position, const std::vector<uint8_t>& live) {
  const PixelMap& pm = renderer_.pixels();
  const PixelRect r = square_around(pm, position, obs_.view_half);
  const double px = pm.pixel();
  const size_t plane = static_cast<size_t>(size_) * size_;
  const StaticScene& scene = renderer_.scene();
  std::vector<uint8_t>& mem = memory_[s];
  for (int row = r.row0; row <= r.row1; ++row) {
    for (int col = r.col0; col <= r.col1; ++col) {
      const Vec2 target(pm.column_x(col), pm.row_y(row));
      const Vec2 d = target - position;
      const double len = d.norm();
      if (len > px && scene.cast(position, d / len, len, 0.0) < len - px) continue;
      const size_t p = static_cast<size_t>(row) * size_ + col;
      for (int c = 0; c < 3; ++c) mem[c * plane + p] = live[p * 4 + c];
    }
  }
}

// Memory, then the seekers' discs (red; only its own without teammates) on top,
// then the self mask.
void SeekerMaps::compose(int s) {
  const size_t plane = static_cast<size_t>(size_) * size_;
  std::vector<uint8_t>& out = planes_[s];
  std::memcpy(out.data(), memory_[s].data(), plane * 3);
  std::memset(out.data() + 3 * plane, 0, plane);
  for (int j = 0; j < seekers(); ++j) {
    if (j != s && !obs_.teammates) continue;
    for (uint32_t p : discs_[j])
      out[p] = kSeekerColour.r, out[plane + p] = kSeekerColour.g, out[2 * plane + p] = kSeekerColour.b;
  }
  for (uint32_t p : discs_[s]) out[3 * plane + p] = 255;
  interleaved_[s].clear();
}

const std::vector<uint8_t>& SeekerMaps::observation(int s) const {
  if (interleaved_[s].empty()) interleaved_[s] = interleaved(planes_[s].data(), 4, static_cast<size_t>(size_) * size_);
  return interleaved_[s];
}

std::vector<uint8_t> SeekerMaps::memory(int s) const {
  return interleaved(memory_[s].data(), 3, static_cast<size_t>(size_) * size_);
}

FrameHistory::FrameHistory(int frames, int spacing, int size)
    : frames_(frames), spacing_(spacing), size_(size), capacity_((frames - 1) * spacing + 1) {
  ring_.assign(capacity_, {});
}

void FrameHistory::clear() { count_ = 0; }

// Frames are kept planar (4 x H x W), so a push is one copy and a stack is
// `frames` block copies.
void FrameHistory::push(const std::vector<uint8_t>& planes) {
  std::vector<uint8_t>& slot = ring_[count_ % capacity_];
  slot.assign(planes.begin(), planes.end());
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
