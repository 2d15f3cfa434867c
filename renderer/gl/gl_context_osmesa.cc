// OSMesa backend: an OpenGL 4.5 core context rendering into a client buffer we
// never read (all drawing goes to FBOs). Includes GL/osmesa.h, so it must not
// include gl_functions.h (GL/glcorearb.h).
#include <GL/osmesa.h>

#include <vector>

#include "renderer/gl/gl_context_backends.h"

namespace sfsat::internal {
namespace {

class OsmesaContext final : public GlContext {
 public:
  static StatusOr<std::unique_ptr<GlContext>> Create(int width, int height) {
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           24,
                           OSMESA_STENCIL_BITS,
                           8,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           4,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           5,
                           0};
    OSMesaContext ctx = OSMesaCreateContextAttribs(attribs, nullptr);
    if (ctx == nullptr) {
      return Status::Error(
          "GL backend osmesa: OSMesaCreateContextAttribs failed for a 4.5 core profile");
    }
    std::unique_ptr<OsmesaContext> context(new OsmesaContext(ctx, width, height));
    if (!OSMesaMakeCurrent(ctx, context->buffer_.data(), GL_UNSIGNED_BYTE, width, height)) {
      return Status::Error("GL backend osmesa: OSMesaMakeCurrent failed");
    }
    SFSAT_RETURN_IF_ERROR(context->Initialize(&OsmesaContext::Proc, nullptr));
    return std::unique_ptr<GlContext>(std::move(context));
  }

  ~OsmesaContext() override { OSMesaDestroyContext(ctx_); }

  void MakeCurrent() override {
    OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_);
  }
  GlBackend backend() const override { return GlBackend::kOsmesa; }

 private:
  OsmesaContext(OSMesaContext ctx, int width, int height)
      : ctx_(ctx),
        width_(width),
        height_(height),
        buffer_(static_cast<size_t>(width) * height * 4) {}

  static void* Proc(const char* name, void* /*user*/) {
    return reinterpret_cast<void*>(OSMesaGetProcAddress(name));
  }

  OSMesaContext ctx_;
  int width_;
  int height_;
  std::vector<unsigned char> buffer_;  // OSMesaMakeCurrent needs a client buffer
};

}  // namespace

StatusOr<std::unique_ptr<GlContext>> CreateOsmesaContext(int width, int height) {
  return OsmesaContext::Create(width, height);
}

}  // namespace sfsat::internal
