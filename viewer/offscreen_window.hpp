// A VTK render window with no display: an OsmesaContext (osmesa_context.hpp)
// and a vtkGenericOpenGLRenderWindow that draws into it without owning it.
// Add a Scene's renderer or a figure's renderers to window(), then render,
// read the pixels back, or write a vector file (GL2PS).
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "image.hpp"

class vtkRenderWindow;

namespace granmix::viewer {

class OffscreenWindow {
 public:
  // Throws std::runtime_error when no headless context can be made.
  OffscreenWindow(int width, int height);
  ~OffscreenWindow();
  OffscreenWindow(const OffscreenWindow&) = delete;
  OffscreenWindow& operator=(const OffscreenWindow&) = delete;

  vtkRenderWindow* window() const;
  void set_size(int width, int height);
  int width() const;
  int height() const;
  // Anti-aliasing by multisampling (0 = off, the default 4).
  void set_multisamples(int samples);

  void render();
  // Renders and reads the image back.
  Image capture();
  // Writes what the window draws as a vector file, by its extension: .pdf,
  // .svg, .eps or .ps, on a transparent page. Charts, lines and text become
  // vector paths (PDF, EPS, PS: text as glyph outlines in the window's
  // fonts; SVG: text as text); 3-D geometry is left out. Throws std::runtime_error.
  void write_vector(const std::filesystem::path& file);

  // "OSMesa llvmpipe (LLVM 15.0.6, 256 bits), OpenGL 4.5 (Core Profile) Mesa 22.3.6".
  std::string gl_info() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace granmix::viewer
