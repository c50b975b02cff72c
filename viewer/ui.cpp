// One frame of the live viewer (ui.hpp): the worker's newest frame, the
// keyboard shortcuts, the scene and plot views, the status line, captures.
// The control panel's sections are in ui_panels.cpp.
#include "ui.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <vtkContextScene.h>
#include <vtkRenderWindow.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "style.hpp"
#include "ui_impl.hpp"

namespace granmix::viewer {

namespace {

// Shortest wall time between two redraws of the plots while the run goes on:
// they change little from one engine frame to the next.
constexpr double kChartsInterval = 0.25;
// Spheres drawn while the camera moves.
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

bool running(const WorkerStatus& status) {
  return status.state == RunState::playing || status.state == RunState::stepping;
}

// Is every unlike pair's restitution the mean of its two like values (the paper's rule)?
bool unlike_pairs_are_mean(const std::vector<double>& e, std::size_t species) {
  for (std::size_t a = 0; a < species; ++a)
    for (std::size_t b = a + 1; b < species; ++b)
      if (std::abs(e[a * species + b] - 0.5 * (e[a * species + a] + e[b * species + b])) > 1e-12) return false;
  return true;
}

}  // namespace

// ---- the frame ------------------------------------------------------------------

Ui::Impl::Impl(WindowContext& w, Worker& wk, const LiveFiles& f, UiOptions o)
    : window(w), worker(wk), files(f), options(std::move(o)) {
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

bool Ui::run_frame() {
  Impl& m = *impl_;
  m.wait_for_next_frame();
  if (m.window.should_close()) return false;
  const auto work_started = Clock::now();
  m.take_worker_frame();
  const Frame& f = m.worker.frame();
  m.window.begin_frame();
  m.apply_shortcuts(f);
  const FrameLayout layout = m.frame_layout();
  m.controls_window(f, layout);
  m.scene_window(f, layout);
  m.plots_window(f, layout);
  m.status_line(f, layout);
  m.window.end_frame();
  m.take_captures(f);
  m.window.present();
  m.count_frame(work_started);
  return true;
}

// No more than max_fps frames a second; input that comes meanwhile is queued
// by the window and taken in this frame. Idle (nothing moves), wait for input.
void Ui::Impl::wait_for_next_frame() {
  const WorkerStatus& st = worker.frame().status;
  const bool busy = running(st) || recording || auto_rotate != 0.0f || !pending_window_shot.empty();
  window.wait_until(frame_start + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(1.0 / std::max(1.0f, max_fps))));
  if (!busy) window.poll(true, 0.05);
  frame_start = Clock::now();
}

// The newest frame from the worker, its messages, and what follows from it:
// a new run's species, new particles to draw, new observables to plot, the
// controls put back to the values in force.
void Ui::Impl::take_worker_frame() {
  worker.update();
  for (Message& msg : worker.take_messages()) log.push_back(std::move(msg));
  const Frame& f = worker.frame();
  if (!f.has_simulation) return;
  if (f.status.run_id != shown_run) start_showing_run(f);
  if (f.snapshot_seq != shown_snapshot) {
    shown_snapshot = f.snapshot_seq;
    scene_dirty = true;
  }
  take_observables(f);
  follow_worker_settings(f);
}

void Ui::Impl::start_showing_run(const Frame& f) {
  const Spec& spec = f.spec;
  shown_run = f.status.run_id;
  scene_info = SceneInfo{};
  for (const SpeciesSpec& sp : spec.system.species) {
    scene_info.species_names.push_back(sp.name);
    scene_info.masses.push_back(sp.mass);
    scene_info.diameters.push_back(sp.diameter);
  }
  scene_options.species_visible.resize(spec.system.species.size(), true);
  if (!system_edited) system = spec;
  seed = static_cast<std::int64_t>(spec.run.seed);
}

// The controls follow the worker: a refused change puts them back to the
// values in force, and the speed settings follow it (not while dragging).
void Ui::Impl::follow_worker_settings(const Frame& f) {
  const std::size_t S = f.spec.system.species.size();
  const bool refused = f.status.refused != shown_refused;
  shown_refused = f.status.refused;
  if (refused || f.status.restitution != shown_restitution) {
    shown_restitution = f.status.restitution;
    restitution = shown_restitution;
    if (restitution.size() == S * S) unlike_mean = unlike_pairs_are_mean(restitution, S);
  }
  if (refused || f.status.tangential_restitution != shown_tangential) {
    shown_tangential = f.status.tangential_restitution;
    tangential = shown_tangential;
    if (tangential.size() == S * S) tangential_unlike_mean = unlike_pairs_are_mean(tangential, S);
  }
  if (refused || f.status.plate_amplitude != shown_amplitude || f.status.plate_frequency != shown_frequency) {
    shown_amplitude = f.status.plate_amplitude;
    shown_frequency = f.status.plate_frequency;
    plate_amplitude = shown_amplitude;
    plate_frequency = shown_frequency;
  }
  if (f.status.flat_out != shown_flat_out || f.status.tau_per_second != shown_speed ||
      f.status.batch_events != shown_batch) {
    shown_flat_out = f.status.flat_out;
    shown_speed = f.status.tau_per_second;
    shown_batch = f.status.batch_events;
    if (!ImGui::IsAnyItemActive()) {
      flat_out = shown_flat_out;
      speed = static_cast<float>(shown_speed);
      batch = static_cast<int>(std::min<std::uint64_t>(shown_batch, 1u << 30));
    }
  }
}

// Takes what the newest frame adds to the charts' data: the samples and VACF
// values after those already taken (all of them for a new run).
void Ui::Impl::take_observables(const Frame& f) {
  if (!f.record) return;
  if (f.record != series_record) {
    series_record = f.record;
    series.reset(scene_info.species_names, f.record->waiting_times, f.record->sample_interval);
    series_samples = series_vacf = 0;
    shown_profiles = shown_distribution = 0;
    charts_dirty = true;
  }
  const RunRecord& r = *f.record;
  std::vector<double> energy(r.species), rotation(r.species), height(r.species);
  // The species' values of sample k in `values`; false when they are all NaN.
  const auto take = [&](const AppendLog<double>& values, std::size_t k, std::vector<double>& out) {
    bool any = false;
    for (std::size_t a = 0; a < r.species; ++a) {
      out[a] = values[k * r.species + a];
      any = any || !std::isnan(out[a]);
    }
    return any;
  };
  for (; series_samples < f.samples; ++series_samples) {
    const std::size_t k = series_samples;
    take(r.kinetic_energy, k, energy);
    series.add_sample(r.tau[k], r.temperature_ratio[k], energy);
    if (take(r.rotation_ratio, k, rotation)) series.add_rotation(r.tau[k], rotation);
    if (take(r.mean_height, k, height)) series.add_heights(r.tau[k], height);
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
  if (f.distribution_seq != shown_distribution) {
    series.set_velocity_distribution(f.distribution_tau, f.velocity_distribution, f.sonine_a2);
    shown_distribution = f.distribution_seq;
    charts_dirty = true;
  }
}

// Keyboard shortcuts, each key press in the order typed (the window queues
// them: a tap shorter than a frame counts), when no text field has the keyboard.
void Ui::Impl::apply_shortcuts(const Frame& f) {
  const bool typing = ImGui::GetIO().WantCaptureKeyboard;
  bool will_play = f.status.state != RunState::playing;  // what Space sends next
  for (const WindowContext::KeyPress& k : window.take_key_presses()) {
    if (typing) continue;
    if (k.key == GLFW_KEY_PERIOD) worker.send(Step{step_tau});  // repeats while held
    if (k.repeat) continue;
    if (k.key == GLFW_KEY_SPACE) {
      worker.send(will_play ? Command{Play{}} : Command{Pause{}});
      will_play = !will_play;
    }
    if (k.key == GLFW_KEY_1) set_camera(CameraPreset::front);
    if (k.key == GLFW_KEY_2) set_camera(CameraPreset::side);
    if (k.key == GLFW_KEY_3) set_camera(CameraPreset::top);
    if (k.key == GLFW_KEY_R) set_camera(CameraPreset::reset);
  }
}

FrameLayout Ui::Impl::frame_layout() const {
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  FrameLayout l;
  l.display_w = display.x;
  l.status_h = ImGui::GetFrameHeight() + 2.0f * ImGui::GetStyle().WindowPadding.y;
  l.controls_w = std::clamp(display.x * 0.24f, 300.0f, 420.0f);
  l.body_h = std::max(0.0f, display.y - l.status_h);
  const float rest_w = std::max(0.0f, display.x - l.controls_w);
  l.plots_w = show_plots ? std::floor(rest_w * plots_fraction) : 0.0f;
  l.scene_w = rest_w - l.plots_w;
  return l;
}

void Ui::Impl::scene_window(const Frame& f, const FrameLayout& l) {
  if (auto_rotate != 0.0f) {
    scene.orbit(auto_rotate * std::min(ImGui::GetIO().DeltaTime, 0.1f));
    scene_view.mark_dirty();
  }
  // While the camera moves (a drag on the scene, or the auto-orbit when no
  // frames are recorded), an even sample of the particles.
  const bool camera_moving = scene_view.dragging() || (auto_rotate != 0.0f && !recording);
  const std::size_t detail = camera_moving ? kParticlesWhileMoving : 0;
  if (detail != level_of_detail) {
    scene.set_level_of_detail(detail);
    level_of_detail = detail;
    scene_view.mark_dirty();
  }
  if (scene_dirty && f.has_simulation) update_scene(f);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  ImGui::SetNextWindowPos(ImVec2(l.controls_w, 0));
  ImGui::SetNextWindowSize(ImVec2(l.scene_w, l.body_h));
  ImGui::Begin("Scene", nullptr, kFixedWindow | ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar);
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  scene_view.draw(avail.x, avail.y);
  ImGui::End();
  ImGui::PopStyleVar();
}

// The newest particles into the scene, with a caption of tau, the phase and N.
void Ui::Impl::update_scene(const Frame& f) {
  if (needs_rotation(scene_options.color) && f.snapshot.angular_velocity.empty()) {
    say(Message::Kind::info, std::string("colour by ") + color_mode_name(scene_options.color) +
                                 ": this run's spheres are smooth (no spin); coloured by species");
    scene_options.color = ColorMode::species;
  }
  scene.update(f.snapshot, scene_info, scene_options);
  const std::size_t n = f.spec.system.particles;
  std::ostringstream caption;
  caption << style::greek("tau") << " = " << format("%.2f", f.status.tau) << "  (" << phase_name(f.status.phase)
          << ")   N = " << n;
  if (scene.drawn_particles() != n) caption << ", " << scene.drawn_particles() << " drawn";
  scene.set_caption(caption.str());
  scene_view.mark_dirty();
  scene_dirty = false;
}

void Ui::Impl::plots_window(const Frame& f, const FrameLayout& l) {
  if (!show_plots || l.plots_w < 1.0f) return;
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  ImGui::SetNextWindowPos(ImVec2(l.controls_w + l.scene_w, 0));
  ImGui::SetNextWindowSize(ImVec2(l.plots_w, l.body_h));
  ImGui::Begin("Plots", nullptr, kFixedWindow | ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar);
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float ratio = window.pixel_ratio();
  const std::array<int, 2> px{static_cast<int>(avail.x * ratio), static_cast<int>(avail.y * ratio)};
  if (px != charts_layout_for) {
    layout_charts(px[0], px[1]);
    charts_layout_for = px;
  }
  redraw_charts_when_due(f, px);
  const bool any_shown = std::any_of(slots.begin(), slots.end(), [](const ChartSlot& s) { return s.visible; });
  if (any_shown) charts_view.draw(avail.x, avail.y);
  else ImGui::TextUnformatted("No plot is ticked (Plots panel).");
  ImGui::End();
  ImGui::PopStyleVar();
}

// New data are drawn at most every kChartsInterval while the run goes on, at
// once otherwise.
void Ui::Impl::redraw_charts_when_due(const Frame& f, const std::array<int, 2>& pixels) {
  const auto now = Clock::now();
  if (!charts_dirty || (running(f.status) && seconds_between(last_charts_draw, now) < kChartsInterval)) return;
  charts.update(series, chart_columns, hidden_charts());
  rebuild_chart_slots();  // update() may add VACF charts for more species, and the rotation and segregation charts
  if (charts_layout_for != pixels) {
    layout_charts(pixels[0], pixels[1]);
    charts_layout_for = pixels;
    charts.update(series, chart_columns, hidden_charts());
  }
  charts_view.mark_dirty();
  charts_dirty = false;
  last_charts_draw = now;
}

void Ui::Impl::status_line(const Frame& f, const FrameLayout& l) {
  ImGui::SetNextWindowPos(ImVec2(0, l.body_h));
  ImGui::SetNextWindowSize(ImVec2(l.display_w, l.status_h));
  ImGui::Begin("status", nullptr, kFixedWindow | ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar);
  const WorkerStatus& st = f.status;
  // "(finished)" once, not "(finished, finished)": a finished run's phase says it all
  const std::string state = st.phase == Phase::finished && st.state == RunState::finished
                                ? std::string(phase_name(st.phase))
                                : std::string(phase_name(st.phase)) + ", " + run_state_name(st.state);
  // The rates are measured while the engine runs; paused or finished, they
  // are not shown. Beside the engine's rate, the rate it has with a core to
  // itself: their ratio is what the window costs it.
  const bool on = running(st);
  const std::string rate =
      !on ? "-"
      : st.collisions_per_cpu_second > 0.0
          ? si(st.collisions_per_second) + " (" +
                format("%.0f", 100.0 * st.collisions_per_second / st.collisions_per_cpu_second) + "% of " +
                si(st.collisions_per_cpu_second) + " alone)"
          : si(st.collisions_per_second);
  ImGui::Text("tau %.3f (%s) | %s collisions/s | %.1f frames/s | TC events %llu (%llu at walls) | %s tau/s | "
              "last batch %s events in %.0f ms | scene %.0f ms",
              st.tau, state.c_str(), rate.c_str(), fps, static_cast<unsigned long long>(st.counters.tc_activations),
              static_cast<unsigned long long>(st.counters.tc_wall_activations),
              on ? format("%.3g", st.tau_per_wall_second).c_str() : "-",
              si(static_cast<double>(st.last_batch_events)).c_str(), 1e3 * st.last_batch_seconds,
              1e3 * scene_view.last_render_seconds());
  ImGui::End();
}

// After the frame is drawn: a window screenshot asked for, and the frame of a
// recording when the particles are new (every record_every-th of them).
void Ui::Impl::take_captures(const Frame& f) {
  if (!pending_window_shot.empty()) {
    write_image(window.read_back_buffer(), pending_window_shot);
    pending_window_shot.clear();
  }
  if (!recording || !f.has_simulation || f.snapshot_seq == record_last_snapshot) return;
  record_last_snapshot = f.snapshot_seq;
  if (record_seen++ % static_cast<std::uint64_t>(std::max(1, record_every)) != 0) return;
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05d.png", record_count);
  const std::filesystem::path file = std::filesystem::path(record_dir) / name;
  try {
    files.write_file(file, encode_png(scene_view.read_pixels(), 0.0, file));
    ++record_count;
  } catch (const std::exception& e) {
    say(Message::Kind::error, e.what());
    recording = false;
  }
}

void Ui::Impl::count_frame(Clock::time_point work_started) {
  const auto now = Clock::now();
  frame_times.push_back(seconds_between(work_started, now));
  ++frame_count;
  // Frames per second over the wall clock (waits for input included).
  if (frame_count > 1) {
    const double wall = std::max(seconds_between(last_present, now), 1e-6);
    fps = fps > 0.0 ? 0.9 * fps + 0.1 / wall : 1.0 / wall;
  }
  last_present = now;
}

// ---- the plots view's grid -----------------------------------------------------

// One slot per chart Charts has now (VACF charts follow the species), each
// keeping whether it was ticked.
void Ui::Impl::rebuild_chart_slots() {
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
  want("rotation", "T_rot / T_tr", charts.rotation());
  want("segregation", "mean heights", charts.segregation());
  want("velocity_distribution", "velocity distribution", charts.velocity_distribution());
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
    ChartSlot s{w.name, w.label, w.chart, vtkSmartPointer<vtkRenderer>::New(),
                vtkSmartPointer<vtkContextActor>::New(), true, {}};
    for (const ChartSlot& o : old)
      if (o.name == w.name) s.visible = o.visible;
    s.renderer->SetBackground(1.0, 1.0, 1.0);
    s.actor->GetScene()->AddItem(w.chart);
    s.renderer->AddActor(s.actor);
    s.renderer->InteractiveOff();
    win->AddRenderer(s.renderer);
    slots.push_back(std::move(s));
  }
  charts_layout_for = {0, 0};
  charts_dirty = true;
}

// The charts not ticked: update() leaves them as they are.
std::vector<const vtkChartXY*> Ui::Impl::hidden_charts() const {
  std::vector<const vtkChartXY*> hidden;
  for (const ChartSlot& s : slots)
    if (!s.visible) hidden.push_back(s.chart);
  return hidden;
}

// Visible charts on a grid whose cells are closest to 3:2.
void Ui::Impl::layout_charts(int width, int height) {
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

// ---- shared -------------------------------------------------------------------

void Ui::Impl::set_camera(CameraPreset preset) {
  scene.set_camera(preset);
  camera = preset;
  scene_view.mark_dirty();
}

void Ui::Impl::say(Message::Kind kind, std::string text) { log.push_back({kind, std::move(text)}); }

bool Ui::Impl::write_image(const Image& image, const std::filesystem::path& file) {
  try {
    files.write_file(file, encode_png(image, 0.0, file));
    say(Message::Kind::info, "wrote " + file.string());
    return true;
  } catch (const std::exception& e) {
    say(Message::Kind::error, e.what());
    return false;
  }
}

// ---- Ui -------------------------------------------------------------------------

Ui::Ui(WindowContext& window, Worker& worker, const LiveFiles& files, UiOptions options)
    : impl_(std::make_unique<Impl>(window, worker, files, std::move(options))) {}

Ui::~Ui() = default;

void Ui::request_window_screenshot(const std::filesystem::path& file) { impl_->pending_window_shot = file; }
void Ui::set_camera(CameraPreset preset) { impl_->set_camera(preset); }
CameraPreset Ui::camera() const { return impl_->camera; }
const Frame& Ui::frame() const { return impl_->worker.frame(); }
const std::vector<double>& Ui::frame_times() const { return impl_->frame_times; }
double Ui::frames_per_second() const { return impl_->fps; }
std::uint64_t Ui::frames() const { return impl_->frame_count; }
std::uint64_t Ui::scene_renders() const { return impl_->scene_view.renders(); }
double Ui::last_scene_render_seconds() const { return impl_->scene_view.last_render_seconds(); }
std::uint64_t Ui::chart_renders() const { return impl_->charts_view.renders(); }
double Ui::last_chart_render_seconds() const { return impl_->charts_view.last_render_seconds(); }
const std::vector<Message>& Ui::log() const { return impl_->log; }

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

}  // namespace granmix::viewer
