#include "ui.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_stdlib.h>

#include <vtkChartXY.h>
#include <vtkContextActor.h>
#include <vtkContextScene.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include "charts.hpp"
#include "style.hpp"

namespace granmix::viewer {

namespace {

using Clock = std::chrono::steady_clock;

// Shortest wall time between two redraws of the plots while the run goes on:
// they change little from one engine frame to the next.
constexpr double kChartsInterval = 0.25;
// Spheres drawn while the camera moves (Mesa's software renderer draws about
// 10^6 a second on one core).
constexpr std::size_t kParticlesWhileMoving = 100000;

double seconds_between(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

std::string format(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

std::string si(double x) {
  char buf[32];
  if (x >= 1e9) std::snprintf(buf, sizeof buf, "%.2fG", x / 1e9);
  else if (x >= 1e6) std::snprintf(buf, sizeof buf, "%.2fM", x / 1e6);
  else if (x >= 1e3) std::snprintf(buf, sizeof buf, "%.1fk", x / 1e3);
  else std::snprintf(buf, sizeof buf, "%.0f", x);
  return buf;
}

ImVec4 rgb(const style::Rgb& c) { return ImVec4(c[0] / 255.0f, c[1] / 255.0f, c[2] / 255.0f, 1.0f); }

void help(const char* text) {
  ImGui::SameLine();
  ImGui::TextDisabled("(?)");
  if (ImGui::IsItemHovered()) {
    ImGui::BeginTooltip();
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 30.0f);
    ImGui::TextUnformatted(text);
    ImGui::PopTextWrapPos();
    ImGui::EndTooltip();
  }
}

const char* kColorModes[] = {"species", "speed |v|", "height z", "kinetic energy m v^2/2"};
const char* kCameraNames[] = {"Front", "Side", "Top", "Reset"};

struct ChartSlot {
  std::string name;   // for scripted output and tests
  std::string label;  // the check box's text
  vtkChartXY* chart = nullptr;
  vtkSmartPointer<vtkRenderer> renderer;
  vtkSmartPointer<vtkContextActor> actor;
  bool visible = true;
  std::array<double, 4> viewport{};  // x0, y0, x1, y1 (VTK: y from the bottom)
};

// The last item's rectangle in framebuffer pixels: x, y, w, h.
std::array<int, 4> item_rect(float pixel_ratio) {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  const auto px = [pixel_ratio](float v) { return static_cast<int>(std::lround(v * pixel_ratio)); };
  return {px(a.x), px(a.y), px(b.x - a.x), px(b.y - a.y)};
}

// An error or warning in the panel, wrapped to the panel's width.
void error_text(const std::string& text) {
  ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.8f, 0.1f, 0.1f, 1.0f));
  ImGui::TextWrapped("%s", text.c_str());
  ImGui::PopStyleColor();
}

// A slider over a double (ImGui's float sliders would send 0.800000011920929).
bool slider(const char* label, double& value, double lo, double hi, const char* format,
            ImGuiSliderFlags flags = 0) {
  return ImGui::SliderScalar(label, ImGuiDataType_Double, &value, &lo, &hi, format, flags);
}

// Is every unlike pair's restitution the mean of its two like values (the paper's rule)?
bool unlike_pairs_are_mean(const std::vector<double>& e, std::size_t species) {
  for (std::size_t a = 0; a < species; ++a)
    for (std::size_t b = a + 1; b < species; ++b)
      if (std::abs(e[a * species + b] - 0.5 * (e[a * species + a] + e[b * species + b])) > 1e-12) return false;
  return true;
}

}  // namespace

struct Ui::Impl {
  UiOptions options;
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

  // Run controls.
  float step_tau = 1.0f;
  std::int64_t seed = 1;  // 0 ... 2^63 - 1, what a config's run.seed holds
  float speed = 10.0f;
  bool flat_out = true;
  int batch = 20000;
  bool shown_flat_out = false;
  double shown_speed = -1.0;
  std::uint64_t shown_batch = 0;
  std::uint64_t record_seen = 0;

  // Live parameters as edited (synced from the worker when it changes them or
  // refuses a change). Doubles, so that a typed 0.8 is sent as 0.8.
  std::vector<double> shown_restitution;
  std::vector<double> restitution;  // S x S
  bool unlike_mean = true;
  double plate_amplitude = 0.1, plate_frequency = 1.0;
  double shown_amplitude = -1.0, shown_frequency = -1.0;
  std::uint64_t shown_refused = 0;

  // System (restart required).
  Spec system;
  bool system_edited = false;
  std::vector<std::string> system_problems;

  // Files.
  std::string config_path;
  std::string save_config_path = "granmix-viewer.toml";
  std::string hdf5_path = "granmix-viewer.h5";
  std::string screenshot_path = "granmix-viewer.png";
  std::string record_dir = "granmix-frames";
  bool recording = false;
  int record_every = 1;
  int record_count = 0;
  std::uint64_t record_last_snapshot = 0;
  std::filesystem::path pending_window_shot;

  std::chrono::steady_clock::time_point last_present{};
  Clock::time_point frame_start{};
  float max_fps = 30.0f;

  // Layout.
  float plots_fraction = 0.40f;
  bool show_plots = true;

  Impl(UiOptions o) : options(std::move(o)) {
    scene_options.color = options.color;
    auto_rotate = static_cast<float>(options.orbit_degrees_per_second);
    max_fps = static_cast<float>(options.max_fps);
    config_path = options.config_path;
    scene_view.render_window()->AddRenderer(scene.renderer());
    scene_view.set_interactor_style(style);
    style->SetDefaultRenderer(scene.renderer());
    scene.set_camera(options.camera);
    camera = options.camera;
    charts_background->SetBackground(1.0, 1.0, 1.0);
    charts_background->SetViewport(0.0, 0.0, 1.0, 1.0);
    charts_background->InteractiveOff();
    charts_view.render_window()->AddRenderer(charts_background);  // first, so the plots draw over it
    rebuild_chart_slots();
  }

  void rebuild_chart_slots() {
    struct Wanted {
      std::string name, label;
      vtkChartXY* chart;
    };
    std::vector<Wanted> wanted;
    auto want = [&](std::string name, std::string label, vtkChartXY* chart) {
      if (chart) wanted.push_back({std::move(name), std::move(label), chart});
    };
    want("energy", "kinetic energy", charts.energy());
    want("temperature_ratio", "T_A / T_B", charts.temperature_ratio());
    for (std::size_t a = 0; a < charts.vacf_count(); ++a) {
      const std::string species =
          a < scene_info.species_names.size() ? scene_info.species_names[a] : "species " + std::to_string(a);
      want("vacf_" + std::to_string(a), "VACF " + species, charts.vacf(a));
    }
    want("temperature_profile", "T(z) profile", charts.profiles());
    want("density_profile", "n(z) profile", charts.density());
    bool same = wanted.size() == slots.size();
    for (std::size_t k = 0; same && k < wanted.size(); ++k)
      same = slots[k].chart == wanted[k].chart && slots[k].label == wanted[k].label;
    if (same) return;
    std::vector<ChartSlot> old = std::move(slots);
    slots.clear();
    vtkRenderWindow* win = charts_view.render_window();
    for (ChartSlot& s : old) {
      win->RemoveRenderer(s.renderer);
      // Take the chart out of its old scene first: a scene being destroyed
      // clears its items' scene pointer, which would leave a chart that was
      // already added to its new scene with none (a crash in Paint).
      s.actor->GetScene()->ClearItems();
    }
    for (const Wanted& w : wanted) {
      ChartSlot s;
      s.name = w.name;
      s.label = w.label;
      s.chart = w.chart;
      for (const ChartSlot& o : old)
        if (o.name == w.name) s.visible = o.visible;
      s.renderer = vtkSmartPointer<vtkRenderer>::New();
      s.renderer->SetBackground(1.0, 1.0, 1.0);
      s.actor = vtkSmartPointer<vtkContextActor>::New();
      s.actor->GetScene()->AddItem(w.chart);
      s.renderer->AddActor(s.actor);
      s.renderer->InteractiveOff();
      win->AddRenderer(s.renderer);
      slots.push_back(std::move(s));
    }
    charts_layout_for = {0, 0};
    charts_dirty = true;
  }

  // Visible charts on a grid whose cells are closest to 3:2.
  void layout_charts(int width, int height) {
    if (width < 1 || height < 1) return;
    std::vector<ChartSlot*> shown;
    for (ChartSlot& s : slots) {
      s.renderer->SetDraw(s.visible);
      if (s.visible) shown.push_back(&s);
    }
    const int n = static_cast<int>(shown.size());
    if (n == 0) return;
    int best_cols = 1;
    double best = 1e30;
    for (int cols = 1; cols <= std::min(n, 3); ++cols) {
      const int rows = (n + cols - 1) / cols;
      const double aspect = (static_cast<double>(width) / cols) / (static_cast<double>(height) / rows);
      const double score = std::abs(std::log(aspect / 1.5));
      if (score < best) {
        best = score;
        best_cols = cols;
      }
    }
    const int cols = best_cols, rows = (n + cols - 1) / cols;
    for (int k = 0; k < n; ++k) {
      const int r = k / cols, c = k % cols;
      ChartSlot& s = *shown[static_cast<std::size_t>(k)];
      s.viewport = {static_cast<double>(c) / cols, 1.0 - static_cast<double>(r + 1) / rows,
                    static_cast<double>(c + 1) / cols, 1.0 - static_cast<double>(r) / rows};
      s.renderer->SetViewport(s.viewport[0], s.viewport[1], s.viewport[2], s.viewport[3]);
    }
    const double cell_height = static_cast<double>(height) / rows;
    charts.set_font_scale(std::clamp(cell_height / 450.0, 0.55, 1.6));
    chart_columns = static_cast<std::size_t>(std::max(50, width / cols));
    charts_dirty = true;
  }

  // Takes what the newest frame adds to the charts' data: the samples and
  // VACF values after those already taken (all of them for a new run).
  void take_observables(const Frame& f) {
    if (!f.record) return;
    if (f.record != series_record) {
      series_record = f.record;
      series.reset(scene_info.species_names, f.record->waiting_times, f.record->sample_interval);
      series_samples = series_vacf = 0;
      shown_profiles = 0;
      charts_dirty = true;
    }
    const RunRecord& r = *f.record;
    std::vector<double> energy(r.species);
    for (; series_samples < f.samples; ++series_samples) {
      for (std::size_t a = 0; a < r.species; ++a) energy[a] = r.kinetic_energy[series_samples * r.species + a];
      series.add_sample(r.tau[series_samples], r.temperature_ratio[series_samples], energy);
      charts_dirty = true;
    }
    for (; series_vacf < f.vacf_values; ++series_vacf) {
      const RunRecord::VacfValue& v = r.vacf[series_vacf];
      series.set_vacf(v.waiting_time, v.lag, v.species, v.raw);
      charts_dirty = true;
    }
    if (f.profiles_seq != shown_profiles) {
      series.set_profiles(f.profiles);
      shown_profiles = f.profiles_seq;
      charts_dirty = true;
    }
  }
};

Ui::Ui(WindowContext& window, Worker& worker, const LiveFiles& files, UiOptions options)
    : window_(window), worker_(worker), files_(files), impl_(std::make_unique<Impl>(std::move(options))) {}

Ui::~Ui() = default;

void Ui::request_window_screenshot(const std::filesystem::path& file) { impl_->pending_window_shot = file; }
// The same rule as --screenshot: a PNG, named so.
bool Ui::screenshot_name_is_png(const std::string& file) {
  if (names_a_png(file)) return true;
  log_.push_back({Message::Kind::error, "screenshot: the file name must end in .png (got '" + file + "')"});
  return false;
}

// A recording's folder is made when it starts (a typed screenshot path is not:
// its directory must exist, as for --screenshot).
bool Ui::make_recording_directory(const std::string& dir) {
  if (dir.empty()) {
    log_.push_back({Message::Kind::error, "record frames: no frames dir given"});
    return false;
  }
  try {
    files_.make_directory(dir);
  } catch (const std::exception& e) {
    log_.push_back({Message::Kind::error, std::string("record frames: ") + e.what()});
    return false;
  }
  return true;
}

void Ui::set_camera(CameraPreset preset) {
  impl_->scene.set_camera(preset);
  impl_->camera = preset;
  impl_->scene_view.mark_dirty();
}
CameraPreset Ui::camera() const { return impl_->camera; }
std::uint64_t Ui::scene_renders() const { return impl_->scene_view.renders(); }
double Ui::last_scene_render_seconds() const { return impl_->scene_view.last_render_seconds(); }
std::uint64_t Ui::chart_renders() const { return impl_->charts_view.renders(); }
double Ui::last_chart_render_seconds() const { return impl_->charts_view.last_render_seconds(); }

UiLayout Ui::layout() const {
  UiLayout l;
  l.scene = impl_->scene_view.screen_rect();
  l.step_button = impl_->step_button;
  const auto view = impl_->charts_view.screen_rect();
  const int w = view[2], h = view[3];
  for (const ChartSlot& s : impl_->slots) {
    if (!s.visible || w < 1) continue;
    UiLayout::Plot p;
    p.name = s.name;
    const int x0 = static_cast<int>(std::lround(s.viewport[0] * w));
    const int x1 = static_cast<int>(std::lround(s.viewport[2] * w));
    const int y0 = static_cast<int>(std::lround(s.viewport[1] * h));  // from the bottom
    const int y1 = static_cast<int>(std::lround(s.viewport[3] * h));
    p.chart = {view[0] + x0, view[1] + (h - y1), x1 - x0, y1 - y0};
    const int* a = s.chart->GetPoint1();  // the plot area's corners, in the chart's renderer
    const int* b = s.chart->GetPoint2();
    p.plot_area = {view[0] + x0 + a[0], view[1] + (h - y0 - b[1]), b[0] - a[0], b[1] - a[1]};
    l.plots.push_back(p);
  }
  return l;
}

bool Ui::run_frame() {
  Impl& m = *impl_;
  const bool busy = frame().status.state == RunState::playing || frame().status.state == RunState::stepping ||
                    m.recording || m.auto_rotate != 0.0f || !m.pending_window_shot.empty();
  // No more than max_fps frames a second; input that comes meanwhile is
  // queued by the window and taken in this frame. Idle, wait for input.
  window_.wait_until(m.frame_start + std::chrono::duration_cast<Clock::duration>(
                                         std::chrono::duration<double>(1.0 / std::max(1.0f, m.max_fps))));
  if (!busy) window_.poll(true, 0.05);
  m.frame_start = Clock::now();
  if (window_.should_close()) return false;
  const auto t0 = Clock::now();  // the frame's work, without the wait for input

  // ---- the newest frame from the worker ---------------------------------
  worker_.update();
  for (Message& msg : worker_.take_messages()) log_.push_back(std::move(msg));
  const Frame& f = worker_.frame();
  const Spec& spec = f.spec;
  const std::size_t S = f.has_simulation ? spec.system.species.size() : 0;
  if (f.has_simulation && f.status.run_id != m.shown_run) {
    m.shown_run = f.status.run_id;
    m.scene_info = SceneInfo{};
    for (const SpeciesSpec& sp : spec.system.species) {
      m.scene_info.species_names.push_back(sp.name);
      m.scene_info.masses.push_back(sp.mass);
      m.scene_info.diameters.push_back(sp.diameter);
    }
    m.scene_options.species_visible.resize(S, true);
    if (!m.system_edited) m.system = spec;
    m.seed = static_cast<std::int64_t>(spec.run.seed);
  }
  if (f.has_simulation && f.snapshot_seq != m.shown_snapshot) {
    m.shown_snapshot = f.snapshot_seq;
    m.scene_dirty = true;
  }
  if (f.has_simulation) m.take_observables(f);
  // A refused change puts the controls back to the values in force.
  const bool refused = f.status.refused != m.shown_refused;
  m.shown_refused = f.status.refused;
  if (refused || f.status.restitution != m.shown_restitution) {
    m.shown_restitution = f.status.restitution;
    m.restitution = m.shown_restitution;
    if (m.restitution.size() == S * S) m.unlike_mean = unlike_pairs_are_mean(m.restitution, S);
  }
  if (refused || f.status.plate_amplitude != m.shown_amplitude || f.status.plate_frequency != m.shown_frequency) {
    m.shown_amplitude = f.status.plate_amplitude;
    m.shown_frequency = f.status.plate_frequency;
    m.plate_amplitude = m.shown_amplitude;
    m.plate_frequency = m.shown_frequency;
  }
  // Controls follow the worker when its settings change (not while dragging).
  if (f.status.flat_out != m.shown_flat_out || f.status.tau_per_second != m.shown_speed ||
      f.status.batch_events != m.shown_batch) {
    m.shown_flat_out = f.status.flat_out;
    m.shown_speed = f.status.tau_per_second;
    m.shown_batch = f.status.batch_events;
    if (!ImGui::IsAnyItemActive()) {
      m.flat_out = m.shown_flat_out;
      m.speed = static_cast<float>(m.shown_speed);
      m.batch = static_cast<int>(std::min<std::uint64_t>(m.shown_batch, 1u << 30));
    }
  }

  window_.begin_frame();
  ImGuiIO& io = ImGui::GetIO();

  // Keyboard shortcuts, each key press in the order typed (the window queues
  // them: a tap shorter than a frame counts), when no text field has the keyboard.
  bool will_play = f.status.state != RunState::playing;  // what Space sends next
  for (const WindowContext::KeyPress& k : window_.take_key_presses()) {
    if (io.WantCaptureKeyboard) continue;
    if (k.key == GLFW_KEY_PERIOD) worker_.send(Step{m.step_tau});  // repeats while held
    if (k.repeat) continue;
    if (k.key == GLFW_KEY_SPACE) {
      worker_.send(will_play ? Command{Play{}} : Command{Pause{}});
      will_play = !will_play;
    }
    if (k.key == GLFW_KEY_1) set_camera(CameraPreset::front);
    if (k.key == GLFW_KEY_2) set_camera(CameraPreset::side);
    if (k.key == GLFW_KEY_3) set_camera(CameraPreset::top);
    if (k.key == GLFW_KEY_R) set_camera(CameraPreset::reset);
  }

  const ImVec2 display = io.DisplaySize;
  const float status_h = ImGui::GetFrameHeight() + 2.0f * ImGui::GetStyle().WindowPadding.y;
  const float controls_w = std::clamp(display.x * 0.24f, 300.0f, 420.0f);
  const float body_h = std::max(0.0f, display.y - status_h);
  const float rest_w = std::max(0.0f, display.x - controls_w);
  const float plots_w = m.show_plots ? std::floor(rest_w * m.plots_fraction) : 0.0f;
  const float scene_w = rest_w - plots_w;
  const ImGuiWindowFlags fixed = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                 ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoSavedSettings;

  // ---- controls -----------------------------------------------------------
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImVec2(controls_w, body_h));
  ImGui::Begin("granmix-viewer", nullptr, fixed);
  // Widgets take a share of the panel's width (scroll bar included), so that
  // the labels to their right keep room.
  ImGui::PushItemWidth(std::floor(ImGui::GetContentRegionAvail().x * 0.58f));
  const bool have = f.has_simulation;

  if (ImGui::CollapsingHeader("Run", ImGuiTreeNodeFlags_DefaultOpen)) {
    const bool playing = f.status.state == RunState::playing;
    if (ImGui::Button(playing ? "Pause" : "Play", ImVec2(70, 0))) {
      worker_.send(playing ? Command{Pause{}} : Command{Play{}});
    }
    ImGui::SameLine();
    if (ImGui::Button("Step")) worker_.send(Step{m.step_tau});
    m.step_button = item_rect(window_.pixel_ratio());
    ImGui::SameLine();
    ImGui::SetNextItemWidth(70);
    ImGui::InputFloat("##steptau", &m.step_tau, 0.0f, 0.0f, "%.3g");
    m.step_tau = std::max(m.step_tau, 0.0f);
    ImGui::SameLine();
    ImGui::TextUnformatted("tau");
    help("Play/Pause (Space) runs or stops the engine. Step (.) advances the simulated time by this much, then "
         "pauses; 0 steps one batch of events.");
    if (ImGui::Checkbox("Flat out", &m.flat_out)) worker_.send(SetSpeed{m.speed, m.flat_out});
    help("As fast as the engine can. Off: the simulated time follows the speed below (it never runs ahead; an "
         "engine slower than asked runs flat out).");
    ImGui::BeginDisabled(m.flat_out);
    if (ImGui::SliderFloat("tau / s", &m.speed, 0.01f, 1000.0f, "%.3g",
                           ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp))
      worker_.send(SetSpeed{m.speed, m.flat_out});
    ImGui::EndDisabled();
    if (ImGui::SliderInt("batch", &m.batch, 1000, 10000000, "%d events",
                         ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp))
      worker_.send(SetBatch{static_cast<std::uint64_t>(std::max(1, m.batch))});
    help("Events the engine runs between two looks at the controls and two published frames. Longer batches run a "
         "little faster; the UI never waits for them, but commands take effect only between batches.");
    ImGui::SetNextItemWidth(110);
    ImGui::InputScalar("seed", ImGuiDataType_S64, &m.seed);
    m.seed = std::max<std::int64_t>(m.seed, 0);
    ImGui::SameLine();
    if (ImGui::Button("New")) m.seed = std::random_device{}() % 1000000u;
    ImGui::SameLine();
    ImGui::BeginDisabled(!have);
    if (ImGui::Button("Restart")) worker_.send(RestartSeed{static_cast<std::uint64_t>(m.seed)});
    ImGui::EndDisabled();
    help("Restart the run from tau = -relax_time with this seed, keeping the current parameters.");
  }

  if (ImGui::CollapsingHeader("Live parameters", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::TextWrapped("Applied between event batches while the run goes on, and recorded in the run's log.");
    ImGui::BeginDisabled(!have || m.restitution.size() != S * S);
    bool send_e = false;
    if (m.restitution.size() == S * S) {
      for (std::size_t a = 0; a < S; ++a) {
        const std::string label = "e " + m.scene_info.species_names[a] + m.scene_info.species_names[a];
        slider(label.c_str(), m.restitution[a * S + a], 0.05, 1.0, "%.3f");
        send_e |= ImGui::IsItemDeactivatedAfterEdit();
      }
      if (S > 1) {
        if (ImGui::Checkbox("unlike pairs = mean (paper)", &m.unlike_mean)) send_e = m.unlike_mean;
        for (std::size_t a = 0; a < S; ++a) {
          for (std::size_t b = a + 1; b < S; ++b) {
            double& e = m.restitution[a * S + b];
            if (m.unlike_mean) e = 0.5 * (m.restitution[a * S + a] + m.restitution[b * S + b]);
            const std::string label = "e " + m.scene_info.species_names[a] + m.scene_info.species_names[b];
            ImGui::BeginDisabled(m.unlike_mean);
            slider(label.c_str(), e, 0.05, 1.0, "%.3f");
            send_e |= ImGui::IsItemDeactivatedAfterEdit();
            ImGui::EndDisabled();
            m.restitution[b * S + a] = e;
          }
        }
      }
    }
    if (send_e) worker_.send(SetRestitution{m.restitution});
    ImGui::EndDisabled();
    const bool vibrated = have && spec.system.boundary == Boundary::vibrated;
    ImGui::BeginDisabled(!vibrated);
    const double max_amp = std::max(f.status.max_plate_amplitude, 0.01);
    slider("amplitude A", m.plate_amplitude, 0.0, max_amp, "%.3f");
    bool send_plate = ImGui::IsItemDeactivatedAfterEdit();
    slider("frequency f", m.plate_frequency, 0.05, 20.0, "%.3f", ImGuiSliderFlags_Logarithmic);
    send_plate |= ImGui::IsItemDeactivatedAfterEdit();
    if (send_plate) worker_.send(SetPlate{m.plate_amplitude, m.plate_frequency});
    help("The plate z_b = A sin(2 pi f tau). A change takes effect at the plate's next upward zero crossing (at "
         "once during the relaxation), so the plate never jumps into a particle.");
    ImGui::EndDisabled();
  }

  if (ImGui::CollapsingHeader("System (restart required)")) {
    ImGui::TextColored(ImVec4(0.65f, 0.25f, 0.0f, 1.0f), "Changing these restarts the run from the beginning.");
    Spec& sys = m.system;
    bool edited = false;
    // Signed, so that a typed 0 or -5 reaches validate() and is listed, not made 1.
    std::int64_t n = static_cast<std::int64_t>(sys.system.particles);
    const std::int64_t n_step = 1000, n_fast = 10000;
    edited |= ImGui::InputScalar("particles N", ImGuiDataType_S64, &n, &n_step, &n_fast);
    sys.system.particles = static_cast<std::size_t>(std::max<std::int64_t>(0, n));
    edited |= ImGui::InputDouble("density n", &sys.system.number_density, 0.0, 0.0, "%.4g");
    float aspect[3] = {static_cast<float>(sys.system.box_aspect[0]), static_cast<float>(sys.system.box_aspect[1]),
                       static_cast<float>(sys.system.box_aspect[2])};
    if (ImGui::InputFloat3("box Lx:Ly:Lz", aspect, "%.3g")) {
      edited = true;
      for (int d = 0; d < 3; ++d) sys.system.box_aspect[static_cast<std::size_t>(d)] = aspect[d];
    }
    int boundary = sys.system.boundary == Boundary::vibrated ? 0 : 1;
    if (ImGui::Combo("boundary", &boundary, "vibrated\0periodic\0")) {
      edited = true;
      sys.system.boundary = boundary == 0 ? Boundary::vibrated : Boundary::periodic;
    }
    edited |= ImGui::InputDouble("gravity g", &sys.system.gravity, 0.0, 0.0, "%.4g");
    if (ImGui::BeginTable("species", 4, ImGuiTableFlags_SizingStretchSame)) {
      ImGui::TableSetupColumn("species");
      ImGui::TableSetupColumn("mass");
      ImGui::TableSetupColumn("diameter");
      ImGui::TableSetupColumn("fraction");
      ImGui::TableHeadersRow();
      for (std::size_t a = 0; a < sys.system.species.size(); ++a) {
        SpeciesSpec& sp = sys.system.species[a];
        ImGui::PushID(static_cast<int>(a));
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::ColorButton("##c", rgb(style::species(a)), ImGuiColorEditFlags_NoTooltip, ImVec2(12, 12));
        ImGui::SameLine();
        ImGui::TextUnformatted(sp.name.c_str());
        ImGui::TableNextColumn();
        ImGui::SetNextItemWidth(-1);
        edited |= ImGui::InputDouble("##m", &sp.mass, 0.0, 0.0, "%.4g");
        ImGui::TableNextColumn();
        ImGui::SetNextItemWidth(-1);
        edited |= ImGui::InputDouble("##d", &sp.diameter, 0.0, 0.0, "%.4g");
        ImGui::TableNextColumn();
        ImGui::SetNextItemWidth(-1);
        edited |= ImGui::InputDouble("##x", &sp.fraction, 0.0, 0.0, "%.4g");
        ImGui::PopID();
      }
      ImGui::EndTable();
    }
    edited |= ImGui::InputDouble("relax_time", &sys.run.relax_time, 0.0, 0.0, "%.4g");
    edited |= ImGui::InputDouble("time", &sys.run.time, 0.0, 0.0, "%.4g");
    edited |= ImGui::InputDouble("sample_interval", &sys.run.sample_interval, 0.0, 0.0, "%.4g");
    if (edited) m.system_edited = true;
    // The values steered in the running spec carry over, as for Restart with
    // a seed; the spec checked is the one that would be sent.
    Spec restart = sys;
    restart.system.restitution = spec.system.restitution.size() == S * S && sys.system.species.size() == S
                                     ? spec.system.restitution
                                     : sys.system.restitution;
    restart.system.base.amplitude = spec.system.base.amplitude;
    restart.system.base.frequency = spec.system.base.frequency;
    if (edited) m.system_problems = validate(restart);
    for (const std::string& p : m.system_problems) error_text(p);
    ImGui::BeginDisabled(!m.system_problems.empty());
    if (ImGui::Button("Restart with these values")) {
      m.system_problems = validate(restart);  // the plate may have been steered since the last edit
      if (m.system_problems.empty()) {
        worker_.send(Restart{restart, files_.config_text(restart, "# edited in granmix-viewer"), f.config_source});
        m.system_edited = false;
      }
    }
    ImGui::EndDisabled();
    ImGui::SameLine();
    if (ImGui::Button("Revert")) {
      m.system = spec;
      m.system_edited = false;
      m.system_problems.clear();
    }
  }

  if (ImGui::CollapsingHeader("Files")) {
    ImGui::InputText("config", &m.config_path);
    if (ImGui::Button("Open config (restarts)")) {
      try {
        LiveFiles::Config c = files_.load_config(m.config_path);
        worker_.send(Restart{c.spec, c.text, m.config_path});
        m.system = c.spec;
        m.system_edited = false;
      } catch (const std::exception& e) {
        log_.push_back({Message::Kind::error, e.what()});
      }
    }
    ImGui::Separator();
    ImGui::InputText("##saveconfig", &m.save_config_path);
    ImGui::SameLine();
    ImGui::BeginDisabled(!have);
    if (ImGui::Button("Save config")) {
      try {  // under a temporary name, then renamed: never half a config
        files_.write_file(m.save_config_path,
                          files_.config_text(spec, "# saved by granmix-viewer at tau = " +
                                                       format("%.6g", f.status.tau) + " (current parameters)"));
        log_.push_back({Message::Kind::info, "saved " + m.save_config_path});
      } catch (const std::exception& e) {
        log_.push_back({Message::Kind::error, e.what()});
      }
    }
    ImGui::EndDisabled();
    help("The current spec as TOML, steered values included; granmix run and this viewer read it back.");
    ImGui::InputText("##hdf5", &m.hdf5_path);
    ImGui::SameLine();
    ImGui::BeginDisabled(!have);
    if (ImGui::Button("Write HDF5")) worker_.send(SaveHdf5{m.hdf5_path});
    ImGui::EndDisabled();
    help("The current state (particles at this tau) and every observable so far, in granmix run's format "
         "(completed = 0 when the run has not finished). Written by the engine thread between batches.");
  }

  if (ImGui::CollapsingHeader("View", ImGuiTreeNodeFlags_DefaultOpen)) {
    for (int k = 0; k < 4; ++k) {
      if (k) ImGui::SameLine();
      if (ImGui::Button(kCameraNames[k])) set_camera(static_cast<CameraPreset>(k));
    }
    help("Front (1), side (2), top (3): parallel projections along y, x, z. Reset (R): perspective three-quarter "
         "view. Mouse on the scene: left drag orbits, middle drag (or Shift + left) pans, right drag or wheel "
         "zooms, Ctrl + left rolls.");
    ImGui::SliderFloat("auto-orbit deg/s", &m.auto_rotate, -45.0f, 45.0f, "%.0f");
    ImGui::SliderFloat("max frames/s", &m.max_fps, 1.0f, 120.0f, "%.0f", ImGuiSliderFlags_AlwaysClamp);
    help("The window draws at most this many frames a second and leaves the rest of the machine to the engine "
         "(the status line shows the engine's rate beside the rate it has alone). The 3-D scene is redrawn only for "
         "new particles or a camera move, the plots a few times a second.");
    int mode = static_cast<int>(m.scene_options.color);
    if (ImGui::Combo("colour", &mode, kColorModes, 4)) {
      m.scene_options.color = static_cast<ColorMode>(mode);
      m.scene_dirty = true;
    }
    if (m.scene_options.color != ColorMode::species) {
      if (ImGui::Checkbox("fixed range", &m.fixed_color_range)) {
        if (m.fixed_color_range && have) {
          const auto r = auto_color_range(f.snapshot, m.scene_info, m.scene_options.color);
          m.color_range[0] = static_cast<float>(r[0]);
          m.color_range[1] = static_cast<float>(r[1]);
        }
        m.scene_dirty = true;
      }
      help("Off: the colour bar spans each frame's range (speed, energy: 0 to the 99th percentile; height: the "
           "box). On: fixed, so colours mean the same in every frame.");
      if (m.fixed_color_range) {
        m.scene_dirty |= ImGui::InputFloat2("min, max", m.color_range, "%.4g");
        if (!(m.color_range[1] > m.color_range[0]))
          error_text("min must be below max: each frame's own range is used");
      }
    }
    m.scene_options.color_min = m.fixed_color_range ? m.color_range[0] : 0.0;
    m.scene_options.color_max = m.fixed_color_range ? m.color_range[1] : 0.0;
    ImGui::TextUnformatted("show:");
    for (std::size_t a = 0; a < S && a < m.scene_options.species_visible.size(); ++a) {
      ImGui::SameLine();
      ImGui::ColorButton(("##sc" + std::to_string(a)).c_str(), rgb(style::species(a)), ImGuiColorEditFlags_NoTooltip,
                         ImVec2(12, 12));
      ImGui::SameLine();
      bool v = m.scene_options.species_visible[a];
      if (ImGui::Checkbox(m.scene_info.species_names[a].c_str(), &v)) {
        m.scene_options.species_visible[a] = v;
        m.scene_dirty = true;
      }
    }
    m.scene_dirty |= ImGui::Checkbox("slab", &m.scene_options.slab);
    help("Draw only the particles in a slab across the box: pick its axis, centre and width (fractions of the box "
         "edge). Looking along the slab's axis shows the inside of a large box.");
    if (m.scene_options.slab) {
      ImGui::SameLine();
      m.scene_dirty |= ImGui::RadioButton("x", &m.scene_options.slab_axis, 0);
      ImGui::SameLine();
      m.scene_dirty |= ImGui::RadioButton("y", &m.scene_options.slab_axis, 1);
      ImGui::SameLine();
      m.scene_dirty |= ImGui::RadioButton("z", &m.scene_options.slab_axis, 2);
      float c = static_cast<float>(m.scene_options.slab_center), w = static_cast<float>(m.scene_options.slab_width);
      if (ImGui::SliderFloat("centre", &c, 0.0f, 1.0f, "%.3f")) m.scene_dirty = true;
      if (ImGui::SliderFloat("width", &w, 0.005f, 1.0f, "%.3f", ImGuiSliderFlags_Logarithmic)) m.scene_dirty = true;
      m.scene_options.slab_center = c;
      m.scene_options.slab_width = w;
    }
    float scale = static_cast<float>(m.scene_options.sphere_scale);
    if (ImGui::SliderFloat("sphere size", &scale, 0.1f, 3.0f, "%.2f x")) {
      m.scene_options.sphere_scale = scale;
      m.scene_dirty = true;
    }
  }

  if (ImGui::CollapsingHeader("Plots", ImGuiTreeNodeFlags_DefaultOpen)) {
    int scale = static_cast<int>(m.energy_scale);
    ImGui::TextUnformatted("energy axes:");
    bool changed = false;
    ImGui::SameLine();
    changed |= ImGui::RadioButton("linear", &scale, 0);
    ImGui::SameLine();
    changed |= ImGui::RadioButton("semi-log", &scale, 1);
    ImGui::SameLine();
    changed |= ImGui::RadioButton("log-log", &scale, 2);
    if (changed) {
      m.energy_scale = static_cast<AxisScale>(scale);
      m.charts.set_energy_scale(m.energy_scale);
      m.charts_dirty = true;
    }
    ImGui::Checkbox("show plots", &m.show_plots);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(-1);
    ImGui::SliderFloat("##plotsw", &m.plots_fraction, 0.2f, 0.75f, "width %.2f");
    for (ChartSlot& s : m.slots) {
      if (ImGui::Checkbox(s.label.c_str(), &s.visible)) m.charts_layout_for = {0, 0};
    }
  }

  if (ImGui::CollapsingHeader("Capture")) {
    ImGui::InputText("##shot", &m.screenshot_path);
    if (ImGui::Button("Screenshot window") && screenshot_name_is_png(m.screenshot_path))
      m.pending_window_shot = m.screenshot_path;
    ImGui::SameLine();
    if (ImGui::Button("Screenshot scene") && screenshot_name_is_png(m.screenshot_path)) {
      try {
        files_.write_file(m.screenshot_path, encode_png(m.scene_view.read_pixels(), 0.0, m.screenshot_path));
        log_.push_back({Message::Kind::info, "wrote " + m.screenshot_path});
      } catch (const std::exception& e) {
        log_.push_back({Message::Kind::error, e.what()});
      }
    }
    ImGui::InputText("frames dir", &m.record_dir);
    ImGui::SliderInt("every", &m.record_every, 1, 30, "%d frames");
    if (ImGui::Button(m.recording ? "Stop recording" : "Record frames")) {
      if (m.recording) {
        m.recording = false;
        log_.push_back({Message::Kind::info, std::to_string(m.record_count) + " frames in " + m.record_dir});
      } else if (make_recording_directory(m.record_dir)) {
        m.recording = true;
        m.record_count = 0;
      }
    }
    help("Writes the scene as dir/frame_00000.png, ... for every new engine frame shown (thinned by 'every'); "
         "e.g. ffmpeg -i frame_%05d.png movie.mp4.");
    if (m.recording) {
      ImGui::SameLine();
      ImGui::Text("%d written", m.record_count);
    }
  }

  if (ImGui::CollapsingHeader("Log", ImGuiTreeNodeFlags_DefaultOpen)) {
    const std::size_t first = log_.size() > 8 ? log_.size() - 8 : 0;
    for (std::size_t k = first; k < log_.size(); ++k) {
      const Message& msg = log_[k];
      ImGui::PushTextWrapPos(0.0f);
      if (msg.kind == Message::Kind::error) error_text(msg.text);
      else ImGui::TextUnformatted(msg.text.c_str());
      ImGui::PopTextWrapPos();
    }
    if (!f.parameter_log.empty() && ImGui::TreeNode("parameter log", "parameter log (%zu)", f.parameter_log.size())) {
      for (const auto& c : f.parameter_log) ImGui::Text("tau %.4g: %s", c.tau, c.what.c_str());
      ImGui::TreePop();
    }
  }
  ImGui::PopItemWidth();
  ImGui::End();

  // ---- scene ----------------------------------------------------------------
  if (m.auto_rotate != 0.0f) {
    m.scene.orbit(m.auto_rotate * std::min(io.DeltaTime, 0.1f));
    m.scene_view.mark_dirty();
  }
  // While the camera moves (a drag on the scene, or the auto-orbit when no
  // frames are recorded), an even sample of the particles.
  const bool camera_moving = m.scene_view.dragging() || (m.auto_rotate != 0.0f && !m.recording);
  const std::size_t detail = camera_moving ? kParticlesWhileMoving : 0;
  if (detail != m.level_of_detail) {
    m.scene.set_level_of_detail(detail);
    m.level_of_detail = detail;
    m.scene_view.mark_dirty();
  }
  if (m.scene_dirty && have) {
    m.scene.update(f.snapshot, m.scene_info, m.scene_options);
    std::ostringstream caption;
    caption << style::greek("tau") << " = " << format("%.2f", f.status.tau) << "  (" << phase_name(f.status.phase)
            << ")   N = " << spec.system.particles;
    if (m.scene.drawn_particles() != spec.system.particles) caption << ", " << m.scene.drawn_particles() << " drawn";
    m.scene.set_caption(caption.str());
    m.scene_view.mark_dirty();
    m.scene_dirty = false;
  }
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  ImGui::SetNextWindowPos(ImVec2(controls_w, 0));
  ImGui::SetNextWindowSize(ImVec2(scene_w, body_h));
  ImGui::Begin("Scene", nullptr, fixed | ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar);
  {
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    m.scene_view.draw(avail.x, avail.y);
  }
  ImGui::End();

  // ---- plots ----------------------------------------------------------------
  if (m.show_plots && plots_w >= 1.0f) {
    ImGui::SetNextWindowPos(ImVec2(controls_w + scene_w, 0));
    ImGui::SetNextWindowSize(ImVec2(plots_w, body_h));
    ImGui::Begin("Plots", nullptr, fixed | ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar);
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const float ratio = window_.pixel_ratio();
    const std::array<int, 2> px{static_cast<int>(avail.x * ratio), static_cast<int>(avail.y * ratio)};
    if (px != m.charts_layout_for) {
      m.layout_charts(px[0], px[1]);
      m.charts_layout_for = px;
    }
    // While the run goes on, a few times a second; at once otherwise.
    const bool running = f.status.state == RunState::playing || f.status.state == RunState::stepping;
    const auto now = Clock::now();
    if (m.charts_dirty && (!running || seconds_between(m.last_charts_draw, now) >= kChartsInterval)) {
      m.charts.update(m.series, m.chart_columns);
      m.rebuild_chart_slots();  // update() may add VACF charts for more species
      if (m.charts_layout_for != px) {
        m.layout_charts(px[0], px[1]);
        m.charts_layout_for = px;
        m.charts.update(m.series, m.chart_columns);
      }
      m.charts_view.mark_dirty();
      m.charts_dirty = false;
      m.last_charts_draw = now;
    }
    const bool any_shown = std::any_of(m.slots.begin(), m.slots.end(), [](const ChartSlot& s) { return s.visible; });
    if (any_shown) m.charts_view.draw(avail.x, avail.y);
    else ImGui::TextUnformatted("No plot is ticked (Plots panel).");
    ImGui::End();
  }
  ImGui::PopStyleVar();

  // ---- status line ------------------------------------------------------------
  ImGui::SetNextWindowPos(ImVec2(0, body_h));
  ImGui::SetNextWindowSize(ImVec2(display.x, status_h));
  ImGui::Begin("status", nullptr, fixed | ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar);
  {
    const WorkerStatus& st = f.status;
    // "(finished)" once, not "(finished, finished)": a finished run's phase says it all
    const std::string state = st.phase == Phase::finished && st.state == RunState::finished
                                  ? std::string(phase_name(st.phase))
                                  : std::string(phase_name(st.phase)) + ", " + run_state_name(st.state);
    // The rates are measured while the engine runs; paused or finished, they are not shown.
    const bool running = st.state == RunState::playing || st.state == RunState::stepping;
    // Beside the engine's rate, the rate it has with a core to itself: their
    // ratio is what the window costs it.
    const std::string rate =
        !running ? "-"
        : st.collisions_per_cpu_second > 0.0
            ? si(st.collisions_per_second) + " (" + format("%.0f", 100.0 * st.collisions_per_second / st.collisions_per_cpu_second) +
                  "% of " + si(st.collisions_per_cpu_second) + " alone)"
            : si(st.collisions_per_second);
    ImGui::Text("tau %.3f (%s) | %s collisions/s | %.1f frames/s | TC events %llu (%llu at walls) | %s tau/s | "
                "last batch %s events in %.0f ms | scene %.0f ms",
                st.tau, state.c_str(), rate.c_str(), fps_,
                static_cast<unsigned long long>(st.counters.tc_activations),
                static_cast<unsigned long long>(st.counters.tc_wall_activations),
                running ? format("%.3g", st.tau_per_wall_second).c_str() : "-",
                si(static_cast<double>(st.last_batch_events)).c_str(), 1e3 * st.last_batch_seconds,
                1e3 * m.scene_view.last_render_seconds());
  }
  ImGui::End();

  // ---- draw, capture, present -------------------------------------------------
  window_.end_frame();
  if (!m.pending_window_shot.empty()) {
    try {
      files_.write_file(m.pending_window_shot, encode_png(window_.read_back_buffer(), 0.0, m.pending_window_shot));
      log_.push_back({Message::Kind::info, "wrote " + m.pending_window_shot.string()});
    } catch (const std::exception& e) {
      log_.push_back({Message::Kind::error, e.what()});
    }
    m.pending_window_shot.clear();
  }
  if (m.recording && have && f.snapshot_seq != m.record_last_snapshot) {
    m.record_last_snapshot = f.snapshot_seq;
    if (m.record_seen++ % static_cast<std::uint64_t>(std::max(1, m.record_every)) == 0) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%05d.png", m.record_count);
      try {
        const std::filesystem::path file = std::filesystem::path(m.record_dir) / name;
        files_.write_file(file, encode_png(m.scene_view.read_pixels(), 0.0, file));
        ++m.record_count;
      } catch (const std::exception& e) {
        log_.push_back({Message::Kind::error, e.what()});
        m.recording = false;
      }
    }
  }
  window_.present();

  const auto t1 = Clock::now();
  frame_times_.push_back(std::chrono::duration<double>(t1 - t0).count());
  ++frame_count_;
  // Frames per second over the wall clock (waits for input included).
  if (frame_count_ > 1) {
    const double wall = std::max(std::chrono::duration<double>(t1 - m.last_present).count(), 1e-6);
    fps_ = fps_ > 0.0 ? 0.9 * fps_ + 0.1 / wall : 1.0 / wall;
  }
  m.last_present = t1;
  return true;
}

}  // namespace granmix::viewer
