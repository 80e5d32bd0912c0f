#include "widgets/offscreen_gl.hpp"

#include <GL/osmesa.h>

#include <cstring>
#include <memory>
#include <vector>

#include "core/errors.hpp"

namespace ambstudio::widgets {

QImage render_offscreen_gl(int width, int height, const std::function<void()>& draw) {
  require(width > 0 && height > 0 && width <= 8192 && height <= 8192, "render_offscreen_gl", "size must lie in 1 … 8192");
  std::unique_ptr<osmesa_context, void (*)(OSMesaContext)> ctx(OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr),
                                                               OSMesaDestroyContext);
  if (!ctx) throw NumericalFailure("OSMesa: cannot create an off-screen OpenGL context");
  std::vector<unsigned char> buffer(size_t(width) * height * 4);
  if (!OSMesaMakeCurrent(ctx.get(), buffer.data(), GL_UNSIGNED_BYTE, width, height))
    throw NumericalFailure("OSMesa: cannot bind the off-screen buffer");
  draw();
  glFinish();
  QImage image(width, height, QImage::Format_RGBA8888);
  for (int y = 0; y < height; ++y)  // bottom-up → top-down
    std::memcpy(image.scanLine(y), buffer.data() + size_t(height - 1 - y) * width * 4, size_t(width) * 4);
  return image;
}

void* offscreen_gl_function(const char* name) { return reinterpret_cast<void*>(OSMesaGetProcAddress(name)); }

}  // namespace ambstudio::widgets
