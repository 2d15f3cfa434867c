// Internal to renderer/gl: one factory per backend TU. Each backend TU includes
// only its own system header (GL/osmesa.h or EGL/egl.h), never GL/glcorearb.h.
#pragma once

#include <memory>

#include "renderer/gl/gl_context.h"

namespace sfsat::internal {

StatusOr<std::unique_ptr<GlContext>> CreateOsmesaContext(int width, int height);
StatusOr<std::unique_ptr<GlContext>> CreateEglContext();

}  // namespace sfsat::internal
