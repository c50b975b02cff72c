// The live viewer's window: GLFW with an OpenGL 3.3 core context, Dear ImGui
// (1.86, GLFW and OpenGL3 backends) drawing the panels, and VTK drawing the
// scene and the plots into framebuffer objects that ImGui shows as images.
//
// VTK inside ImGui (VtkView): a vtkGenericOpenGLRenderWindow that does not own
// its context is initialised from the window's current context
// (InitializeFromCurrentContext), renders into its own framebuffers with frame
// blitting off (nothing goes to the window's framebuffer), and the colour
// texture attached to its display framebuffer is what ImGui draws. The
// window's GL state is saved around every VTK render (VTK caches GL state;
// ImGui changes it between VTK renders). Mouse input over the image is
// forwarded to a vtkGenericRenderWindowInteractor, so VTK's interactor styles
// (trackball camera: orbit, pan, zoom) work unchanged. Zero-size views (a
// collapsed panel, a minimised window) are never rendered.
//
// Input is never lost to a slow frame. GLFW's callbacks (installed before
// ImGui's backend, which chains to them) queue every key and mouse-button
// event as it comes: key presses wait in order for take_key_presses(), and
// ImGui is handed the button and key transitions one per frame each, so that
// a press and a release that fall between two frames still make a click.
//
// Everything here runs on the UI thread, which owns the GL context.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "image.hpp"

struct GLFWwindow;
class vtkRenderWindow;
class vtkRenderWindowInteractor;
class vtkInteractorObserver;

namespace granmix::viewer {

class WindowContext {
 public:
  struct Options {
    int width = 1600;
    int height = 1000;
    std::string title = "granmix-viewer";
    bool vsync = true;
  };
  // Opens the window and sets up ImGui. Throws std::runtime_error (no
  // display, no OpenGL 3.3).
  explicit WindowContext(const Options& options);
  ~WindowContext();
  WindowContext(const WindowContext&) = delete;
  WindowContext& operator=(const WindowContext&) = delete;

  bool should_close() const;
  void request_close();
  // Processes input; with `wait`, sleeps up to `timeout` seconds for an event.
  void poll(bool wait, double timeout);
  // Processes input until `deadline` (returns at once if it has passed).
  void wait_until(std::chrono::steady_clock::time_point deadline);

  struct KeyPress {
    int key = 0;  // GLFW_KEY_*
    int mods = 0;
    bool repeat = false;  // held down, repeated by the system
  };
  // Key presses since the last call, in order.
  std::vector<KeyPress> take_key_presses();
  // Starts an ImGui frame. Between begin_frame and end_frame, build the UI
  // (VtkView::draw renders VTK views as it goes).
  void begin_frame();
  // Draws the ImGui frame into the window's back buffer.
  void end_frame();
  // Shows the back buffer.
  void present();
  // The back buffer as drawn by end_frame (call before present).
  Image read_back_buffer() const;

  int framebuffer_width() const;
  int framebuffer_height() const;
  // Framebuffer pixels per ImGui unit (1 except on HiDPI displays).
  float pixel_ratio() const;
  GLFWwindow* handle() const { return window_; }
  // "llvmpipe (LLVM 15.0.6, 256 bits), OpenGL 4.5 (Core Profile) Mesa 22.3.6".
  std::string gl_info() const;

 private:
  static void on_key(GLFWwindow* window, int key, int scancode, int action, int mods);
  static void on_mouse_button(GLFWwindow* window, int button, int action, int mods);
  // Hands ImGui the oldest queued transition of each button and key.
  void replay_transitions();

  struct Transition {
    int index = 0;  // mouse button or key
    bool down = false;
    double x = 0.0, y = 0.0;  // the cursor at the event (mouse buttons)
  };
  GLFWwindow* window_ = nullptr;
  std::vector<KeyPress> key_presses_;
  std::deque<Transition> button_transitions_;
  std::deque<Transition> key_transitions_;
};

// A VTK render window drawn into a texture and shown as an ImGui image.
class VtkView {
 public:
  // Needs the window's context current (it is, on the UI thread).
  VtkView();
  ~VtkView();
  VtkView(const VtkView&) = delete;
  VtkView& operator=(const VtkView&) = delete;

  // Add renderers to this window.
  vtkRenderWindow* render_window() const;
  vtkRenderWindowInteractor* interactor() const;
  // The style that receives the mouse (nullptr: the mouse does nothing).
  void set_interactor_style(vtkInteractorObserver* style);

  // Places the view at the ImGui cursor, `width` x `height` in ImGui units,
  // rendering first if it changed size or mark_dirty() was called. Mouse
  // input over it goes to the interactor. Returns true when that input may
  // have moved the camera (the caller may want to render again). A size below
  // one pixel draws nothing.
  bool draw(float width, float height);
  // The content changed: render at the next draw().
  void mark_dirty() { dirty_ = true; }
  // Render now at the current size (draw() calls this when needed).
  void render();

  // The last rendered image (read from the texture's framebuffer).
  Image read_pixels() const;
  int width() const { return width_; }
  int height() const { return height_; }
  // Where the last draw() put the image, in window framebuffer pixels, top-left
  // origin: x, y, width, height.
  std::array<int, 4> screen_rect() const { return screen_rect_; }
  double last_render_seconds() const { return last_render_seconds_; }
  std::uint64_t renders() const { return renders_; }
  // A mouse button went down over the view and is still held (a drag).
  bool dragging() const { return drag_button_ >= 0; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_ = 0, height_ = 0;
  bool dirty_ = true;
  std::array<int, 4> screen_rect_{};
  double last_render_seconds_ = 0.0;
  std::uint64_t renders_ = 0;
  // ImGui's mouse over the view, given to VTK's interactor; true when that
  // may have moved the camera.
  // (origin: the view's top left corner in ImGui units.)
  bool forward_mouse(float origin_x, float origin_y, float ratio, bool hovered);
  int drag_button_ = -1;  // the mouse button held down over the view, -1 none
};

}  // namespace granmix::viewer
