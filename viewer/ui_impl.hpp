// The live viewer's UI from the inside (ui.hpp is the outside): its state and
// its parts, shared by ui.cpp (a frame: the worker's newest frame, the
// shortcuts, the scene and plot views, the status line, captures) and
// ui_panels.cpp (the control panel, one function per section). Included by
// those two files only.
#pragma once

#include <imgui.h>

#include <vtkChartXY.h>
#include <vtkContextActor.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "charts.hpp"
#include "live_files.hpp"
#include "scene.hpp"
#include "ui.hpp"

namespace granmix::viewer {

using Clock = std::chrono::steady_clock;

// One plot in the plots view: its chart, the renderer that draws it in its
// cell of the grid, and whether it is ticked.
struct ChartSlot {
  std::string name;   // for scripted output and tests
  std::string label;  // the check box's text
  vtkChartXY* chart = nullptr;
  vtkSmartPointer<vtkRenderer> renderer;
  vtkSmartPointer<vtkContextActor> actor;
  bool visible = true;
  std::array<double, 4> viewport{};  // x0, y0, x1, y1 (VTK: y from the bottom)
};

// Where a frame's windows go, in ImGui units: the control panel on the left,
// the scene, the plots on the right, the status line along the bottom.
struct FrameLayout {
  float display_w = 0, controls_w = 0, scene_w = 0, plots_w = 0, body_h = 0, status_h = 0;
};

inline constexpr ImGuiWindowFlags kFixedWindow = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                                 ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoBringToFrontOnFocus |
                                                 ImGuiWindowFlags_NoSavedSettings;

struct Ui::Impl {
  Impl(WindowContext& window, Worker& worker, const LiveFiles& files, UiOptions options);

  WindowContext& window;
  Worker& worker;
  const LiveFiles& files;
  UiOptions options;

  // ---- the views ----
  Scene scene;
  Charts charts;
  VtkView scene_view;
  VtkView charts_view;
  vtkNew<vtkInteractorStyleTrackballCamera> style;
  std::vector<ChartSlot> slots;
  vtkNew<vtkRenderer> charts_background;  // white under the grid: a cell no plot fills is cleared
  AxisScale energy_scale = AxisScale::semilog;
  // The observables as the charts draw them, and how far into the run's
  // record they have been taken.
  ChartSeries series;
  std::shared_ptr<const RunRecord> series_record;
  std::size_t series_samples = 0, series_vacf = 0;
  std::uint64_t shown_profiles = 0;
  std::uint64_t shown_distribution = 0;
  bool charts_dirty = true;
  Clock::time_point last_charts_draw{};
  std::size_t chart_columns = 400;  // pixel width of one chart cell
  std::array<int, 2> charts_layout_for{0, 0};

  SceneOptions scene_options;
  SceneInfo scene_info;
  CameraPreset camera = CameraPreset::reset;
  std::size_t level_of_detail = 0;  // spheres drawn at most (0: all)
  std::array<int, 4> step_button{};
  bool scene_dirty = true;
  std::uint64_t shown_snapshot = 0;
  std::uint64_t shown_run = 0;
  bool fixed_color_range = false;
  float color_range[2] = {0.0f, 1.0f};
  float auto_rotate = 0.0f;  // degrees per second

  // ---- run controls ----
  float step_tau = 1.0f;
  std::int64_t seed = 1;  // 0 ... 2^63 - 1, what a config's run.seed holds
  float speed = 10.0f;
  bool flat_out = true;
  int batch = 20000;
  bool shown_flat_out = false;
  double shown_speed = -1.0;
  std::uint64_t shown_batch = 0;

  // Live parameters as edited (synced from the worker when it changes them or
  // refuses a change). Doubles, so that a typed 0.8 is sent as 0.8.
  std::vector<double> shown_restitution;
  std::vector<double> restitution;  // S x S
  bool unlike_mean = true;
  std::vector<double> shown_tangential;
  std::vector<double> tangential;  // S x S, beta
  bool tangential_unlike_mean = true;
  double plate_amplitude = 0.1, plate_frequency = 1.0;
  double shown_amplitude = -1.0, shown_frequency = -1.0;
  std::uint64_t shown_refused = 0;

  // System (restart required).
  Spec system;
  bool system_edited = false;
  std::vector<std::string> system_problems;

  // ---- files and captures ----
  std::string config_path;
  std::string save_config_path = "granmix-viewer.toml";
  std::string hdf5_path = "granmix-viewer.h5";
  std::string screenshot_path = "granmix-viewer.png";
  std::string record_dir = "granmix-frames";
  bool recording = false;
  int record_every = 1;
  int record_count = 0;
  std::uint64_t record_seen = 0;
  std::uint64_t record_last_snapshot = 0;
  std::filesystem::path pending_window_shot;
  std::vector<Message> log;  // from the worker and the UI itself

  // ---- frames ----
  float max_fps = 30.0f;
  float plots_fraction = 0.40f;
  bool show_plots = true;
  Clock::time_point frame_start{};
  Clock::time_point last_present{};
  std::vector<double> frame_times;  // seconds of work per frame
  double fps = 0.0;
  std::uint64_t frame_count = 0;

  // ui.cpp: one frame, in order.
  void wait_for_next_frame();
  void take_worker_frame();
  void start_showing_run(const Frame& f);
  void follow_worker_settings(const Frame& f);
  void take_observables(const Frame& f);
  void apply_shortcuts(const Frame& f);
  FrameLayout frame_layout() const;
  void scene_window(const Frame& f, const FrameLayout& l);
  void update_scene(const Frame& f);
  void plots_window(const Frame& f, const FrameLayout& l);
  void redraw_charts_when_due(const Frame& f, const std::array<int, 2>& pixels);
  void status_line(const Frame& f, const FrameLayout& l);
  void take_captures(const Frame& f);
  void count_frame(Clock::time_point work_started);
  // ui.cpp: the plots view's grid of charts.
  void rebuild_chart_slots();
  void layout_charts(int width, int height);
  std::vector<const vtkChartXY*> hidden_charts() const;
  // ui.cpp: shared by the parts.
  void set_camera(CameraPreset preset);
  void say(Message::Kind kind, std::string text);
  // Encodes and writes a PNG (atomically, through `files`); the log says
  // which, or why not. Returns whether it was written.
  bool write_image(const Image& image, const std::filesystem::path& file);

  // ui_panels.cpp: the control panel and its sections.
  void controls_window(const Frame& f, const FrameLayout& l);
  void run_panel(const Frame& f);
  void live_parameters_panel(const Frame& f);
  bool pair_matrix_sliders(const char* symbol, std::vector<double>& m, std::size_t S, double lo, double hi,
                           const char* tie_label, bool& tied);
  void system_panel(const Frame& f);
  bool species_table(Spec& spec);
  void files_panel(const Frame& f);
  void view_panel(const Frame& f);
  void colour_controls(const Frame& f);
  void visibility_controls();
  void plots_panel();
  void capture_panel();
  void log_panel(const Frame& f);
  bool screenshot_name_is_png(const std::string& file);
  bool make_recording_directory(const std::string& dir);
};

}  // namespace granmix::viewer
