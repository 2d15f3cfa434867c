#include "renderer/gl/gl_functions.h"

#include <cstdio>

namespace sfsat {

Status GlFunctions::Load(ProcLoader get_proc, void* user) {
#define SFSAT_GL_LOAD_MEMBER(type, name)                  \
  name = reinterpret_cast<type>(get_proc(#name, user));   \
  if (name == nullptr) {                                  \
    return Status::Error("OpenGL entry point '" #name     \
                         "' could not be resolved by "    \
                         "the context's GetProcAddress"); \
  }
  SFSAT_GL_FUNCTIONS(SFSAT_GL_LOAD_MEMBER)
#undef SFSAT_GL_LOAD_MEMBER
  return Status::Ok();
}

std::string GlErrorName(GLenum error) {
  switch (error) {
    case GL_NO_ERROR:
      return "GL_NO_ERROR";
    case GL_INVALID_ENUM:
      return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE:
      return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION:
      return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION:
      return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY:
      return "GL_OUT_OF_MEMORY";
    default:
      return "GL error 0x" + [&] {
        char buf[16];
        std::snprintf(buf, sizeof(buf), "%04x", static_cast<unsigned>(error));
        return std::string(buf);
      }();
  }
}

}  // namespace sfsat
