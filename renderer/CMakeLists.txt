# Link OSMesa and EGL but never OpenGL::GL (TOOLCHAIN.md §4, pitfall 2).
sfsat_add_module(renderer DEPS sfsat_core TinyGLTF::TinyGLTF PkgConfig::OSMESA OpenGL::EGL)
