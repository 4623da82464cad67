#include "hns/render/gl_context.hpp"

#include <GL/osmesa.h>

#include <cstdlib>

namespace hns {

struct GlContext::Impl {
  OSMesaContext context = nullptr;
};

GlContext::GlContext(int width, int height) : impl_(std::make_unique<Impl>()), width_(width), height_(height) {
  // Small frames rasterise fastest on one llvmpipe thread; keep the user's choice if set.
  setenv("LP_NUM_THREADS", "0", 0);
  buffer_.assign(static_cast<size_t>(width) * height * 4, 0);
  impl_->context = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
  if (!impl_->context) throw RenderError("cannot create an OSMesa OpenGL context (is libosmesa6 installed?)");
  make_current();
}

GlContext::~GlContext() {
  if (impl_->context) OSMesaDestroyContext(impl_->context);
}

void GlContext::make_current() {
  if (!OSMesaMakeCurrent(impl_->context, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_))
    throw RenderError("cannot bind the OSMesa context to a " + std::to_string(width_) + "x" +
                      std::to_string(height_) + " buffer");
  // Row 0 of the buffer is the top of the image.
  OSMesaPixelStore(OSMESA_Y_UP, 0);
}

}  // namespace hns
