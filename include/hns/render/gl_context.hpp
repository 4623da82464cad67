#pragma once
// An offscreen OpenGL context through OSMesa (llvmpipe): no display, no GPU.
//
// One context per thread: make_current() binds it to the calling thread.
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

namespace hns {

struct RenderError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class GlContext {
 public:
  // Throws RenderError with one line when no context can be made.
  GlContext(int width, int height);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  void make_current();
  int width() const { return width_; }
  int height() const { return height_; }
  // The colour buffer, RGBA, row 0 at the top (+y of the arena).
  const uint8_t* pixels() const { return buffer_.data(); }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_ = 0, height_ = 0;
  std::vector<uint8_t> buffer_;
};

}  // namespace hns
