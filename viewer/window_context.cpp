#include "window_context.hpp"

// GLEW (through VTK) before anything that includes gl.h.
#include <vtk_glew.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkImageData.h>
#include <vtkInteractorObserver.h>
#include <vtkNew.h>
#include <vtkOpenGLFramebufferObject.h>
#include <vtkOpenGLState.h>
#include <vtkSmartPointer.h>
#include <vtkTextureObject.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace granmix::viewer {

// ---- WindowContext -------------------------------------------------------------

namespace {
void glfw_error(int code, const char* text) { std::fprintf(stderr, "granmix-viewer: GLFW error %d: %s\n", code, text); }

// Reads the framebuffer bound for reading; OpenGL's rows are bottom first.
Image read_bound_framebuffer(int width, int height) {
  Image p;
  if (width <= 0 || height <= 0) return p;
  p.width = width;
  p.height = height;
  std::vector<std::uint8_t> raw(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, raw.data());
  p.rgb.resize(raw.size());
  const std::size_t row = static_cast<std::size_t>(width) * 3;
  for (int y = 0; y < height; ++y) {
    std::memcpy(p.rgb.data() + static_cast<std::size_t>(y) * row,
                raw.data() + static_cast<std::size_t>(height - 1 - y) * row, row);
  }
  return p;
}
}  // namespace

WindowContext::WindowContext(const Options& options) {
  glfwSetErrorCallback(glfw_error);
  if (!glfwInit()) throw std::runtime_error("cannot initialise GLFW (is there a display? try xvfb-run)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_SAMPLES, 0);
  glfwWindowHint(GLFW_DEPTH_BITS, 0);  // the window only shows ImGui; VTK has its own buffers
  glfwWindowHint(GLFW_STENCIL_BITS, 0);
  window_ = glfwCreateWindow(std::max(1, options.width), std::max(1, options.height), options.title.c_str(), nullptr,
                             nullptr);
  if (!window_) {
    glfwTerminate();
    throw std::runtime_error("cannot open an OpenGL 3.3 core window");
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(options.vsync ? 1 : 0);
  // Before ImGui's backend: it keeps these and calls them from its own.
  glfwSetWindowUserPointer(window_, this);
  glfwSetKeyCallback(window_, on_key);
  glfwSetMouseButtonCallback(window_, on_mouse_button);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // the layout is computed, nothing to remember
  ImGui::StyleColorsLight();
  ImGuiStyle& style = ImGui::GetStyle();
  style.WindowRounding = 0.0f;
  style.FrameRounding = 2.0f;
  style.WindowBorderSize = 1.0f;
  if (!ImGui_ImplGlfw_InitForOpenGL(window_, true) || !ImGui_ImplOpenGL3_Init("#version 330 core")) {
    throw std::runtime_error("cannot set up Dear ImGui on this OpenGL context");
  }
}

WindowContext::~WindowContext() {
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  if (window_) glfwDestroyWindow(window_);
  glfwTerminate();
}

bool WindowContext::should_close() const { return glfwWindowShouldClose(window_) != 0; }
void WindowContext::request_close() { glfwSetWindowShouldClose(window_, GLFW_TRUE); }

void WindowContext::poll(bool wait, double timeout) {
  if (wait) {
    glfwWaitEventsTimeout(timeout);
  } else {
    glfwPollEvents();
  }
}

void WindowContext::wait_until(std::chrono::steady_clock::time_point deadline) {
  for (;;) {
    const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0.0) break;
    glfwWaitEventsTimeout(left);
  }
  glfwPollEvents();
}

void WindowContext::on_key(GLFWwindow* window, int key, int, int action, int mods) {
  auto* self = static_cast<WindowContext*>(glfwGetWindowUserPointer(window));
  if (!self || key < 0) return;
  if (action == GLFW_PRESS || action == GLFW_REPEAT) self->key_presses_.push_back({key, mods, action == GLFW_REPEAT});
  if (action != GLFW_REPEAT) self->key_transitions_.push_back({key, action == GLFW_PRESS, 0.0, 0.0});
}

void WindowContext::on_mouse_button(GLFWwindow* window, int button, int action, int) {
  auto* self = static_cast<WindowContext*>(glfwGetWindowUserPointer(window));
  if (!self || button < 0 || button >= 5) return;
  Transition t{button, action == GLFW_PRESS, 0.0, 0.0};
  glfwGetCursorPos(window, &t.x, &t.y);
  self->button_transitions_.push_back(t);
}

std::vector<WindowContext::KeyPress> WindowContext::take_key_presses() {
  std::vector<KeyPress> out;
  out.swap(key_presses_);
  return out;
}

// ImGui 1.86 reads buttons and keys as states: a press and release between
// two frames would leave no trace (keys) or merge with the next (clicks).
// Each frame takes the oldest transition of each button and key from the
// queue instead, so every press is seen down for a frame and then up.
void WindowContext::replay_transitions() {
  ImGuiIO& io = ImGui::GetIO();
  const auto take_oldest_each = [](std::deque<Transition>& queue, auto&& apply) {
    std::vector<int> taken;
    for (auto it = queue.begin(); it != queue.end();) {
      if (std::find(taken.begin(), taken.end(), it->index) != taken.end()) {
        ++it;
        continue;
      }
      taken.push_back(it->index);
      apply(*it);
      it = queue.erase(it);
    }
  };
  take_oldest_each(button_transitions_, [&](const Transition& t) {
    io.MouseDown[t.index] = t.down;
    io.MousePos = ImVec2(static_cast<float>(t.x), static_cast<float>(t.y));
  });
  take_oldest_each(key_transitions_, [&](const Transition& t) {
    if (t.index < static_cast<int>(IM_ARRAYSIZE(io.KeysDown))) io.KeysDown[t.index] = t.down;
  });
}

void WindowContext::begin_frame() {
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  replay_transitions();
  ImGui::NewFrame();
}

void WindowContext::end_frame() {
  ImGui::Render();
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  const int w = framebuffer_width(), h = framebuffer_height();
  glViewport(0, 0, w, h);
  glDisable(GL_SCISSOR_TEST);
  glClearColor(0.94f, 0.94f, 0.94f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

void WindowContext::present() { glfwSwapBuffers(window_); }

Image WindowContext::read_back_buffer() const {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  return read_bound_framebuffer(framebuffer_width(), framebuffer_height());
}

int WindowContext::framebuffer_width() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return w;
}
int WindowContext::framebuffer_height() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return h;
}
float WindowContext::pixel_ratio() const {
  const ImGuiIO& io = ImGui::GetIO();
  return io.DisplayFramebufferScale.x > 0.0f ? io.DisplayFramebufferScale.x : 1.0f;
}

std::string WindowContext::gl_info() const {
  auto str = [](GLenum name) {
    const auto* s = reinterpret_cast<const char*>(glGetString(name));
    return std::string(s ? s : "?");
  };
  return str(GL_RENDERER) + ", OpenGL " + str(GL_VERSION);
}

// ---- VtkView --------------------------------------------------------------------

struct VtkView::Impl {
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkGenericRenderWindowInteractor> interactor;
  vtkNew<vtkCallbackCommand> is_current;
  bool initialised = false;

  // The texture attached to VTK's display framebuffer (0 before the first render).
  unsigned texture() const {
    vtkOpenGLFramebufferObject* fbo = window->GetDisplayFramebuffer();
    if (!fbo) return 0;
    vtkTextureObject* t = fbo->GetColorAttachmentAsTextureObject(0);
    return t ? t->GetHandle() : 0;
  }
};

VtkView::VtkView() : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  // The context is the window's and is always current on the UI thread.
  m.is_current->SetCallback([](vtkObject*, unsigned long, void*, void* call_data) {
    if (call_data) *static_cast<bool*>(call_data) = true;
  });
  m.window->AddObserver(vtkCommand::WindowIsCurrentEvent, m.is_current);
  m.window->SetMultiSamples(0);  // software GL: FXAA in the renderer instead
  m.window->SetFrameBlitModeToNoBlit();
  m.window->SetSize(16, 16);
  m.interactor->SetRenderWindow(m.window);
  m.interactor->EnableRenderOff();  // we render once per UI frame, when needed
  m.interactor->SetSize(16, 16);
}

VtkView::~VtkView() {
  if (impl_->initialised) {
    // Free VTK's GL objects while the context still exists (the window is
    // destroyed after the views).
    impl_->window->GetState()->Reset();
    impl_->window->ReleaseGraphicsResources(impl_->window);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
  }
}

vtkRenderWindow* VtkView::render_window() const { return impl_->window; }
vtkRenderWindowInteractor* VtkView::interactor() const { return impl_->interactor; }
void VtkView::set_interactor_style(vtkInteractorObserver* style) { impl_->interactor->SetInteractorStyle(style); }

void VtkView::render() {
  if (width_ < 1 || height_ < 1) return;
  Impl& m = *impl_;
  const auto t0 = std::chrono::steady_clock::now();
  if (!m.initialised) {
    m.window->InitializeFromCurrentContext();
    m.window->SetIsCurrent(true);
    m.initialised = true;
  }
  // VTK caches GL state: take the current values (ImGui's), render, put them back.
  vtkOpenGLState* state = m.window->GetState();
  state->Reset();
  state->Push();
  m.window->SetSize(width_, height_);
  m.interactor->UpdateSize(width_, height_);
  m.window->Render();
  state->Pop();
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  dirty_ = false;
  ++renders_;
  last_render_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

bool VtkView::draw(float width, float height) {
  const float ratio = ImGui::GetIO().DisplayFramebufferScale.x > 0.0f ? ImGui::GetIO().DisplayFramebufferScale.x : 1.0f;
  const int w = static_cast<int>(std::floor(width * ratio));
  const int h = static_cast<int>(std::floor(height * ratio));
  if (w < 1 || h < 1) {
    screen_rect_ = {0, 0, 0, 0};
    return false;
  }
  if (w != width_ || h != height_) {
    width_ = w;
    height_ = h;
    dirty_ = true;
  }
  if (dirty_) render();

  // An invisible button takes the mouse (so dragging orbits the camera instead
  // of moving the panel); the texture is drawn under it.
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("##vtkview", ImVec2(width, height),
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                             ImGuiButtonFlags_MouseButtonMiddle);
  const bool hovered = ImGui::IsItemHovered();
  const unsigned texture = impl_->texture();
  if (texture != 0) {
    // VTK's alpha channel is not meant for compositing (the background's is 0):
    // draw the image with blending off. OpenGL textures have the bottom row
    // first: flip.
    ImDrawList* list = ImGui::GetWindowDrawList();
    list->AddCallback([](const ImDrawList*, const ImDrawCmd*) { glDisable(GL_BLEND); }, nullptr);
    list->AddImage(reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(texture)), origin,
                   ImVec2(origin.x + width, origin.y + height), ImVec2(0, 1), ImVec2(1, 0));
    list->AddCallback(ImDrawCallback_ResetRenderState, nullptr);
  }
  screen_rect_ = {static_cast<int>(std::lround(origin.x * ratio)), static_cast<int>(std::lround(origin.y * ratio)), w,
                  h};
  const bool moved = forward_mouse(origin.x, origin.y, ratio, hovered);
  if (moved) dirty_ = true;
  return moved;
}

// Mouse -> VTK interactor (VTK's y runs up from the bottom of the view): a
// press over the view starts a drag that follows the mouse until released.
bool VtkView::forward_mouse(float origin_x, float origin_y, float ratio, bool hovered) {
  vtkGenericRenderWindowInteractor* vi = impl_->interactor;
  if (!vi->GetInteractorStyle()) return false;
  const ImGuiIO& io = ImGui::GetIO();
  const int x = static_cast<int>((io.MousePos.x - origin_x) * ratio);
  const int y = static_cast<int>((io.MousePos.y - origin_y) * ratio);
  vi->SetEventInformationFlipY(x, y, io.KeyCtrl ? 1 : 0, io.KeyShift ? 1 : 0);
  bool moved = false;
  static constexpr unsigned long kPress[3] = {vtkCommand::LeftButtonPressEvent, vtkCommand::RightButtonPressEvent,
                                              vtkCommand::MiddleButtonPressEvent};
  static constexpr unsigned long kRelease[3] = {vtkCommand::LeftButtonReleaseEvent,
                                                vtkCommand::RightButtonReleaseEvent,
                                                vtkCommand::MiddleButtonReleaseEvent};
  if (hovered && drag_button_ < 0) {
    for (int b = 0; b < 3; ++b) {
      if (ImGui::IsMouseClicked(b)) {
        drag_button_ = b;
        vi->InvokeEvent(kPress[b], nullptr);
        moved = true;
        break;
      }
    }
  }
  if (drag_button_ >= 0) {
    if (io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f) {
      vi->InvokeEvent(vtkCommand::MouseMoveEvent, nullptr);
      moved = true;
    }
    if (!ImGui::IsMouseDown(drag_button_)) {
      vi->InvokeEvent(kRelease[drag_button_], nullptr);
      drag_button_ = -1;
      moved = true;
    }
  } else if (hovered && (io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f)) {
    vi->InvokeEvent(vtkCommand::MouseMoveEvent, nullptr);
  }
  if (hovered && io.MouseWheel != 0.0f) {
    vi->InvokeEvent(io.MouseWheel > 0.0f ? vtkCommand::MouseWheelForwardEvent : vtkCommand::MouseWheelBackwardEvent,
                    nullptr);
    moved = true;
  }
  return moved;
}

Image VtkView::read_pixels() const {
  Image p;
  vtkOpenGLFramebufferObject* fbo = impl_->window->GetDisplayFramebuffer();
  if (!impl_->initialised || !fbo || width_ < 1 || height_ < 1) return p;
  vtkOpenGLState* state = impl_->window->GetState();
  state->Reset();
  state->Push();
  fbo->Bind(GL_READ_FRAMEBUFFER);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  p = read_bound_framebuffer(width_, height_);
  state->Pop();
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  return p;
}

}  // namespace granmix::viewer
