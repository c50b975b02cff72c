// The live viewer's panels (Dear ImGui 1.86) around the shared Scene and
// Charts: the controls on the left, the 3-D scene in the middle, the live
// plots on the right, a status line at the bottom. One Ui per window, on the
// UI thread. It reads the worker's newest frame every UI frame (never
// waiting), sends the user's commands to it, and redraws the VTK views only
// when what they show changed.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "live_files.hpp"
#include "scene.hpp"
#include "window_context.hpp"
#include "worker.hpp"

namespace granmix::viewer {

struct UiOptions {
  std::string config_path;  // shown in the config panel ("" for the built-in default)
  CameraPreset camera = CameraPreset::reset;
  ColorMode color = ColorMode::species;
  double orbit_degrees_per_second = 0.0;  // auto-orbit of the camera
  // At most this many UI frames a second (the panel changes it): the window
  // leaves the rest of the machine to the engine.
  double max_fps = 30.0;
};

// Where things are on screen (window framebuffer pixels, top-left origin),
// for the scripted mode's checks.
struct UiLayout {
  std::array<int, 4> scene{};  // x, y, w, h
  struct Plot {
    std::string name;
    std::array<int, 4> chart{};      // the whole chart
    std::array<int, 4> plot_area{};  // inside the axes
  };
  std::vector<Plot> plots;
  std::array<int, 4> step_button{};  // the Run panel's Step button
};

class Ui {
 public:
  // `files` does what the panels read and write (configs, HDF5, PNGs).
  Ui(WindowContext& window, Worker& worker, const LiveFiles& files, UiOptions options);
  ~Ui();
  Ui(const Ui&) = delete;
  Ui& operator=(const Ui&) = delete;

  // One UI frame: input, the newest worker frame, the panels, the VTK views,
  // pending captures, present. Returns false when the window should close.
  bool run_frame();

  // Asks for a PNG of the whole window after the next frame is drawn.
  void request_window_screenshot(const std::filesystem::path& file);
  void set_camera(CameraPreset preset);
  // The last camera preset chosen (button, key or set_camera).
  CameraPreset camera() const;

  // The newest frame from the worker, as the UI shows it.
  const Frame& frame() const;
  UiLayout layout() const;
  // Seconds per UI frame, each frame so far (begin to present).
  const std::vector<double>& frame_times() const;
  double frames_per_second() const;
  std::uint64_t frames() const;
  std::uint64_t scene_renders() const;
  double last_scene_render_seconds() const;
  std::uint64_t chart_renders() const;
  double last_chart_render_seconds() const;
  // Errors and notices so far (from the worker and the UI itself).
  const std::vector<Message>& log() const;

  struct Impl;  // ui_impl.hpp

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace granmix::viewer
