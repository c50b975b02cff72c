// An OpenGL context with no display: Mesa's software rasteriser (OSMesa,
// llvmpipe) drawing into a buffer in memory, for `granmix render`,
// `granmix figures` and the tests on a machine with no X server and no GPU.
//
// Debian's VTK 9.1 is built for X only (no OSMesa or EGL render window), but
// it draws into any current OpenGL 3.2+ context through a
// vtkGenericOpenGLRenderWindow that does not own its context
// (offscreen_window.hpp does that). What makes it work is in
// osmesa_context.cpp: the GLX entry points that VTK's GLEW asks for are
// answered here with OSMesa's functions. Read its header comment before
// changing the link line of a program that uses this.
#pragma once

#include <string>
#include <vector>

namespace granmix::viewer {

// One OSMesa core-profile context (OpenGL 3.2 or later) and its RGBA colour
// buffer, made current on construction. One per thread at a time; the
// program's headless drawing all happens on one thread.
class OsmesaContext {
 public:
  // Throws std::runtime_error with the reason when no context can be made.
  OsmesaContext(int width, int height);
  ~OsmesaContext();
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  // New buffer size; the context stays current.
  void resize(int width, int height);
  void make_current();
  int width() const { return width_; }
  int height() const { return height_; }

  // glGetString(GL_RENDERER) and GL_VERSION, e.g. "llvmpipe (LLVM 15.0.6,
  // 256 bits)" and "4.5 (Core Profile) Mesa 22.3.6".
  std::string renderer() const;
  std::string version() const;

 private:
  void* context_ = nullptr;  // OSMesaContext
  std::vector<unsigned char> buffer_;
  int width_ = 0;
  int height_ = 0;
};

// True when the GLX entry points that GLEW resolves at run time are the ones
// defined in osmesa_context.cpp (the program was linked with them exported).
// For tests and for a clear error instead of a crash.
bool glx_shim_active();

}  // namespace granmix::viewer
