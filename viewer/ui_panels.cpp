// The live viewer's control panel (left of the scene), one function per
// section: Run, Live parameters, System, Files, View, Plots, Capture, Log.
// Each reads the frame the UI shows and sends its commands to the worker.
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "style.hpp"
#include "ui_impl.hpp"

namespace granmix::viewer {

namespace {

const char* kCameraNames[] = {"Front", "Side", "Top", "Reset"};

std::string format(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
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

// A double field of the System panel; true when it was edited.
bool number_field(const char* label, double& value) { return ImGui::InputDouble(label, &value, 0.0, 0.0, "%.4g"); }

}  // namespace

void Ui::Impl::controls_window(const Frame& f, const FrameLayout& l) {
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImVec2(l.controls_w, l.body_h));
  ImGui::Begin("granmix-viewer", nullptr, kFixedWindow);
  // Widgets take a share of the panel's width (scroll bar included), so that
  // the labels to their right keep room.
  ImGui::PushItemWidth(std::floor(ImGui::GetContentRegionAvail().x * 0.58f));
  if (ImGui::CollapsingHeader("Run", ImGuiTreeNodeFlags_DefaultOpen)) run_panel(f);
  if (ImGui::CollapsingHeader("Live parameters", ImGuiTreeNodeFlags_DefaultOpen)) live_parameters_panel(f);
  if (ImGui::CollapsingHeader("System (restart required)")) system_panel(f);
  if (ImGui::CollapsingHeader("Files")) files_panel(f);
  if (ImGui::CollapsingHeader("View", ImGuiTreeNodeFlags_DefaultOpen)) view_panel(f);
  if (ImGui::CollapsingHeader("Plots", ImGuiTreeNodeFlags_DefaultOpen)) plots_panel();
  if (ImGui::CollapsingHeader("Capture")) capture_panel();
  if (ImGui::CollapsingHeader("Log", ImGuiTreeNodeFlags_DefaultOpen)) log_panel(f);
  ImGui::PopItemWidth();
  ImGui::End();
}

void Ui::Impl::run_panel(const Frame& f) {
  const bool playing = f.status.state == RunState::playing;
  if (ImGui::Button(playing ? "Pause" : "Play", ImVec2(70, 0))) worker.send(playing ? Command{Pause{}} : Command{Play{}});
  ImGui::SameLine();
  if (ImGui::Button("Step")) worker.send(Step{step_tau});
  step_button = item_rect(window.pixel_ratio());
  ImGui::SameLine();
  ImGui::SetNextItemWidth(70);
  ImGui::InputFloat("##steptau", &step_tau, 0.0f, 0.0f, "%.3g");
  step_tau = std::max(step_tau, 0.0f);
  ImGui::SameLine();
  ImGui::TextUnformatted("tau");
  help("Play/Pause (Space) runs or stops the engine. Step (.) advances the simulated time by this much, then "
       "pauses; 0 steps one batch of events. Steps asked for while one runs add up.");
  if (ImGui::Checkbox("Flat out", &flat_out)) worker.send(SetSpeed{speed, flat_out});
  help("As fast as the engine can. Off: the simulated time follows the speed below (it never runs ahead; an "
       "engine slower than asked runs flat out).");
  ImGui::BeginDisabled(flat_out);
  if (ImGui::SliderFloat("tau / s", &speed, 0.01f, 1000.0f, "%.3g",
                         ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp))
    worker.send(SetSpeed{speed, flat_out});
  ImGui::EndDisabled();
  if (ImGui::SliderInt("batch", &batch, 1000, 10000000, "%d events",
                       ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp))
    worker.send(SetBatch{static_cast<std::uint64_t>(std::max(1, batch))});
  help("Events the engine runs between two looks at the controls and two published frames. Longer batches run a "
       "little faster; the UI never waits for them, but commands take effect only between batches.");
  ImGui::SetNextItemWidth(110);
  ImGui::InputScalar("seed", ImGuiDataType_S64, &seed);
  seed = std::max<std::int64_t>(seed, 0);
  ImGui::SameLine();
  if (ImGui::Button("New")) seed = std::random_device{}() % 1000000u;
  ImGui::SameLine();
  ImGui::BeginDisabled(!f.has_simulation);
  if (ImGui::Button("Restart")) worker.send(RestartSeed{static_cast<std::uint64_t>(seed)});
  ImGui::EndDisabled();
  help("Restart the run from tau = -relax_time with this seed, keeping the current parameters.");
}

// The sliders of an S x S pair matrix (`symbol` AA, AB, ...: like pairs,
// then unlike ones, which are the mean of their like values while `tied`,
// the check box `tie_label`). True when a slider was released after an edit,
// or the tie was set.
bool Ui::Impl::pair_matrix_sliders(const char* symbol, std::vector<double>& m, std::size_t S, double lo, double hi,
                                   const char* tie_label, bool& tied) {
  const std::vector<std::string>& names = scene_info.species_names;
  if (m.size() != S * S || names.size() < S) return false;
  ImGui::PushID(symbol);
  bool send = false;
  for (std::size_t a = 0; a < S; ++a) {
    slider((std::string(symbol) + " " + names[a] + names[a]).c_str(), m[a * S + a], lo, hi, "%.3f");
    send |= ImGui::IsItemDeactivatedAfterEdit();
  }
  if (S > 1 && ImGui::Checkbox(tie_label, &tied)) send = tied;
  for (std::size_t a = 0; a < S; ++a) {
    for (std::size_t b = a + 1; b < S; ++b) {
      double& x = m[a * S + b];
      if (tied) x = 0.5 * (m[a * S + a] + m[b * S + b]);
      ImGui::BeginDisabled(tied);
      slider((std::string(symbol) + " " + names[a] + names[b]).c_str(), x, lo, hi, "%.3f");
      send |= ImGui::IsItemDeactivatedAfterEdit();
      ImGui::EndDisabled();
      m[b * S + a] = x;
    }
  }
  ImGui::PopID();
  return send;
}

// The restitution and the tangential restitution of every pair (unlike
// pairs the mean of their like values unless untied) and the plate, sent
// when a slider is released.
void Ui::Impl::live_parameters_panel(const Frame& f) {
  const std::size_t S = f.has_simulation ? f.spec.system.species.size() : 0;
  ImGui::TextWrapped("Applied between event batches while the run goes on, and recorded in the run's log.");
  ImGui::BeginDisabled(!f.has_simulation || restitution.size() != S * S);
  if (pair_matrix_sliders("e", restitution, S, 0.05, 1.0, "unlike pairs = mean (paper)", unlike_mean))
    worker.send(SetRestitution{restitution});
  ImGui::EndDisabled();
  ImGui::BeginDisabled(!f.has_simulation || tangential.size() != S * S);
  if (pair_matrix_sliders("beta", tangential, S, -1.0, 1.0, "unlike pairs = mean", tangential_unlike_mean))
    worker.send(SetTangentialRestitution{tangential});
  help("Tangential restitution of pair collisions (rough spheres): the tangential relative velocity at the "
       "contact point is reversed by beta; -1 smooth (no spin), 0 sticking, +1 perfectly rough. Smooth spheres "
       "made rough here start without spin.");
  ImGui::EndDisabled();
  ImGui::BeginDisabled(!f.has_simulation || f.spec.system.boundary != Boundary::vibrated);
  slider("amplitude A", plate_amplitude, 0.0, std::max(f.status.max_plate_amplitude, 0.01), "%.3f");
  bool send_plate = ImGui::IsItemDeactivatedAfterEdit();
  slider("frequency f", plate_frequency, 0.05, 20.0, "%.3f", ImGuiSliderFlags_Logarithmic);
  send_plate |= ImGui::IsItemDeactivatedAfterEdit();
  if (send_plate) worker.send(SetPlate{plate_amplitude, plate_frequency});
  help("The plate z_b = A sin(2 pi f tau). A change takes effect at the plate's next upward zero crossing (at "
       "once during the relaxation), so the plate never jumps into a particle.");
  ImGui::EndDisabled();
}

// The system as edited; Restart sends it with the values steered in the
// running spec, as Restart with a seed does.
void Ui::Impl::system_panel(const Frame& f) {
  const Spec& spec = f.spec;
  const std::size_t S = f.has_simulation ? spec.system.species.size() : 0;
  ImGui::TextColored(ImVec4(0.65f, 0.25f, 0.0f, 1.0f), "Changing these restarts the run from the beginning.");
  Spec& sys = system;
  bool edited = false;
  // Signed, so that a typed 0 or -5 reaches validate() and is listed, not made 1.
  std::int64_t n = static_cast<std::int64_t>(sys.system.particles);
  const std::int64_t n_step = 1000, n_fast = 10000;
  edited |= ImGui::InputScalar("particles N", ImGuiDataType_S64, &n, &n_step, &n_fast);
  sys.system.particles = static_cast<std::size_t>(std::max<std::int64_t>(0, n));
  edited |= number_field("density n", sys.system.number_density);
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
  edited |= number_field("gravity g", sys.system.gravity);
  edited |= species_table(sys);
  edited |= number_field("relax_time", sys.run.relax_time);
  edited |= number_field("time", sys.run.time);
  edited |= number_field("sample_interval", sys.run.sample_interval);
  if (edited) system_edited = true;
  // The spec checked is the one that would be sent.
  Spec restart = sys;
  if (spec.system.restitution.size() == S * S && sys.system.species.size() == S)
    restart.system.restitution = spec.system.restitution;
  restart.system.base.amplitude = spec.system.base.amplitude;
  restart.system.base.frequency = spec.system.base.frequency;
  if (edited) system_problems = validate(restart);
  for (const std::string& p : system_problems) error_text(p);
  ImGui::BeginDisabled(!system_problems.empty());
  if (ImGui::Button("Restart with these values")) {
    system_problems = validate(restart);  // the plate may have been steered since the last edit
    if (system_problems.empty()) {
      worker.send(Restart{restart, files.config_text(restart, "# edited in granmix-viewer"), f.config_source});
      system_edited = false;
    }
  }
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (ImGui::Button("Revert")) {
    system = spec;
    system_edited = false;
    system_problems.clear();
  }
}

// Each species' mass, diameter and fraction; true when one was edited.
bool Ui::Impl::species_table(Spec& spec) {
  if (!ImGui::BeginTable("species", 4, ImGuiTableFlags_SizingStretchSame)) return false;
  bool edited = false;
  for (const char* column : {"species", "mass", "diameter", "fraction"}) ImGui::TableSetupColumn(column);
  ImGui::TableHeadersRow();
  for (std::size_t a = 0; a < spec.system.species.size(); ++a) {
    SpeciesSpec& sp = spec.system.species[a];
    ImGui::PushID(static_cast<int>(a));
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::ColorButton("##c", rgb(style::species(a)), ImGuiColorEditFlags_NoTooltip, ImVec2(12, 12));
    ImGui::SameLine();
    ImGui::TextUnformatted(sp.name.c_str());
    for (auto [id, value] : {std::pair{"##m", &sp.mass}, {"##d", &sp.diameter}, {"##x", &sp.fraction}}) {
      ImGui::TableNextColumn();
      ImGui::SetNextItemWidth(-1);
      edited |= number_field(id, *value);
    }
    ImGui::PopID();
  }
  ImGui::EndTable();
  return edited;
}

void Ui::Impl::files_panel(const Frame& f) {
  ImGui::InputText("config", &config_path);
  if (ImGui::Button("Open config (restarts)")) {
    try {
      LiveFiles::Config c = files.load_config(config_path);
      worker.send(Restart{c.spec, c.text, config_path});
      system = c.spec;
      system_edited = false;
    } catch (const std::exception& e) {
      say(Message::Kind::error, e.what());
    }
  }
  ImGui::Separator();
  ImGui::InputText("##saveconfig", &save_config_path);
  ImGui::SameLine();
  ImGui::BeginDisabled(!f.has_simulation);
  if (ImGui::Button("Save config")) {
    try {  // under a temporary name, then renamed: never half a config
      files.write_file(save_config_path,
                       files.config_text(f.spec, "# saved by granmix-viewer at tau = " + format("%.6g", f.status.tau) +
                                                     " (current parameters)"));
      say(Message::Kind::info, "saved " + save_config_path);
    } catch (const std::exception& e) {
      say(Message::Kind::error, e.what());
    }
  }
  ImGui::EndDisabled();
  help("The current spec as TOML, steered values included; granmix run and this viewer read it back.");
  ImGui::InputText("##hdf5", &hdf5_path);
  ImGui::SameLine();
  ImGui::BeginDisabled(!f.has_simulation);
  if (ImGui::Button("Write HDF5")) worker.send(SaveHdf5{hdf5_path});
  ImGui::EndDisabled();
  help("The current state (particles at this tau) and every observable so far, in granmix run's format "
       "(completed = 0 when the run has not finished). Written by the engine thread between batches.");
}

void Ui::Impl::view_panel(const Frame& f) {
  for (int k = 0; k < 4; ++k) {
    if (k) ImGui::SameLine();
    if (ImGui::Button(kCameraNames[k])) set_camera(static_cast<CameraPreset>(k));
  }
  help("Front (1), side (2), top (3): parallel projections along y, x, z. Reset (R): perspective three-quarter "
       "view. Mouse on the scene: left drag orbits, middle drag (or Shift + left) pans, right drag or wheel "
       "zooms, Ctrl + left rolls. While the camera moves, an even sample of 100,000 spheres is drawn.");
  ImGui::SliderFloat("auto-orbit deg/s", &auto_rotate, -45.0f, 45.0f, "%.0f");
  ImGui::SliderFloat("max frames/s", &max_fps, 1.0f, 120.0f, "%.0f", ImGuiSliderFlags_AlwaysClamp);
  help("The window draws at most this many frames a second and leaves the rest of the machine to the engine "
       "(the status line shows the engine's rate beside the rate it has alone). The 3-D scene is redrawn only for "
       "new particles or a camera move, the plots a few times a second.");
  colour_controls(f);
  visibility_controls();
  float scale = static_cast<float>(scene_options.sphere_scale);
  if (ImGui::SliderFloat("sphere size", &scale, 0.1f, 3.0f, "%.2f x")) {
    scene_options.sphere_scale = scale;
    scene_dirty = true;
  }
}

// Colour by species or by a quantity, with its range fixed or per frame.
void Ui::Impl::colour_controls(const Frame& f) {
  const bool rotating = f.has_simulation && !f.snapshot.angular_velocity.empty();
  const char* shown = "";
  for (const ColorModeName& m : color_modes())
    if (m.mode == scene_options.color) shown = m.label;
  if (ImGui::BeginCombo("colour", shown)) {
    for (const ColorModeName& m : color_modes()) {
      // Spin is offered when the particles carry angular velocities.
      const ImGuiSelectableFlags flags = needs_rotation(m.mode) && !rotating ? ImGuiSelectableFlags_Disabled : 0;
      if (ImGui::Selectable(m.label, m.mode == scene_options.color, flags)) {
        scene_options.color = m.mode;
        scene_dirty = true;
      }
    }
    ImGui::EndCombo();
  }
  help("Species, or a quantity on a colour map with its colour bar. Spin is |omega|, the angular velocity's "
       "magnitude, of rough spheres (collisions.tangential_restitution above -1, or beta steered above -1 in "
       "Live parameters); with smooth spheres it cannot be chosen.");
  if (scene_options.color != ColorMode::species) {
    if (ImGui::Checkbox("fixed range", &fixed_color_range)) {
      if (fixed_color_range && f.has_simulation) {
        const auto r = auto_color_range(f.snapshot, scene_info, scene_options.color);
        color_range[0] = static_cast<float>(r[0]);
        color_range[1] = static_cast<float>(r[1]);
      }
      scene_dirty = true;
    }
    help("Off: the colour bar spans each frame's range (speed, energy: 0 to the 99th percentile; height: the "
         "box). On: fixed, so colours mean the same in every frame.");
    if (fixed_color_range) {
      scene_dirty |= ImGui::InputFloat2("min, max", color_range, "%.4g");
      if (!(color_range[1] > color_range[0])) error_text("min must be below max: each frame's own range is used");
    }
  }
  scene_options.color_min = fixed_color_range ? color_range[0] : 0.0;
  scene_options.color_max = fixed_color_range ? color_range[1] : 0.0;
}

// Which species are drawn, and the slab across the box.
void Ui::Impl::visibility_controls() {
  ImGui::TextUnformatted("show:");
  for (std::size_t a = 0; a < scene_info.species_names.size() && a < scene_options.species_visible.size(); ++a) {
    ImGui::SameLine();
    ImGui::ColorButton(("##sc" + std::to_string(a)).c_str(), rgb(style::species(a)), ImGuiColorEditFlags_NoTooltip,
                       ImVec2(12, 12));
    ImGui::SameLine();
    bool v = scene_options.species_visible[a];
    if (ImGui::Checkbox(scene_info.species_names[a].c_str(), &v)) {
      scene_options.species_visible[a] = v;
      scene_dirty = true;
    }
  }
  scene_dirty |= ImGui::Checkbox("slab", &scene_options.slab);
  help("Draw only the particles in a slab across the box: pick its axis, centre and width (fractions of the box "
       "edge). Looking along the slab's axis shows the inside of a large box.");
  if (!scene_options.slab) return;
  for (int axis = 0; axis < 3; ++axis) {
    ImGui::SameLine();
    scene_dirty |= ImGui::RadioButton(axis == 0 ? "x" : axis == 1 ? "y" : "z", &scene_options.slab_axis, axis);
  }
  float c = static_cast<float>(scene_options.slab_center), w = static_cast<float>(scene_options.slab_width);
  if (ImGui::SliderFloat("centre", &c, 0.0f, 1.0f, "%.3f")) scene_dirty = true;
  if (ImGui::SliderFloat("width", &w, 0.005f, 1.0f, "%.3f", ImGuiSliderFlags_Logarithmic)) scene_dirty = true;
  scene_options.slab_center = c;
  scene_options.slab_width = w;
}

void Ui::Impl::plots_panel() {
  int scale = static_cast<int>(energy_scale);
  ImGui::TextUnformatted("energy axes:");
  bool changed = false;
  for (auto [label, value] : {std::pair{"linear", 0}, {"semi-log", 1}, {"log-log", 2}}) {
    ImGui::SameLine();
    changed |= ImGui::RadioButton(label, &scale, value);
  }
  if (changed) {
    energy_scale = static_cast<AxisScale>(scale);
    charts.set_energy_scale(energy_scale);
    charts_dirty = true;
  }
  ImGui::Checkbox("show plots", &show_plots);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(-1);
  ImGui::SliderFloat("##plotsw", &plots_fraction, 0.2f, 0.75f, "width %.2f");
  for (ChartSlot& s : slots) {
    if (ImGui::Checkbox(s.label.c_str(), &s.visible)) charts_layout_for = {0, 0};
  }
}

void Ui::Impl::capture_panel() {
  ImGui::InputText("##shot", &screenshot_path);
  if (ImGui::Button("Screenshot window") && screenshot_name_is_png(screenshot_path))
    pending_window_shot = screenshot_path;
  ImGui::SameLine();
  if (ImGui::Button("Screenshot scene") && screenshot_name_is_png(screenshot_path))
    write_image(scene_view.read_pixels(), screenshot_path);
  ImGui::InputText("frames dir", &record_dir);
  ImGui::SliderInt("every", &record_every, 1, 30, "%d frames");
  if (ImGui::Button(recording ? "Stop recording" : "Record frames")) {
    if (recording) {
      recording = false;
      say(Message::Kind::info, std::to_string(record_count) + " frames in " + record_dir);
    } else if (make_recording_directory(record_dir)) {
      recording = true;
      record_count = 0;
    }
  }
  help("Writes the scene as dir/frame_00000.png, ... for every new engine frame shown (thinned by 'every'); "
       "e.g. ffmpeg -i frame_%05d.png movie.mp4.");
  if (recording) {
    ImGui::SameLine();
    ImGui::Text("%d written", record_count);
  }
}

void Ui::Impl::log_panel(const Frame& f) {
  const std::size_t first = log.size() > 8 ? log.size() - 8 : 0;
  for (std::size_t k = first; k < log.size(); ++k) {
    const Message& msg = log[k];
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

// The same rule as --screenshot: a PNG, named so.
bool Ui::Impl::screenshot_name_is_png(const std::string& file) {
  if (names_a_png(file)) return true;
  say(Message::Kind::error, "screenshot: the file name must end in .png (got '" + file + "')");
  return false;
}

// A recording's folder is made when it starts (a typed screenshot path is not:
// its directory must exist, as for --screenshot).
bool Ui::Impl::make_recording_directory(const std::string& dir) {
  if (dir.empty()) {
    say(Message::Kind::error, "record frames: no frames dir given");
    return false;
  }
  try {
    files.make_directory(dir);
  } catch (const std::exception& e) {
    say(Message::Kind::error, std::string("record frames: ") + e.what());
    return false;
  }
  return true;
}

}  // namespace granmix::viewer
