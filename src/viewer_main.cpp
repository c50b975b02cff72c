// granmix-viewer: the interactive explorer. Opens a window, runs the engine in
// a worker thread, and shows the particles and the live plots while the run
// goes on (viewer/ui.hpp has the controls, viewer/worker.hpp the threads).
//
//   granmix-viewer [CONFIG.toml] [--set section.key=value ...]
//   granmix-viewer CONFIG --frames N --screenshot out.png   (scripted: N frames, then exit)
//
// In the scripted mode the program prints what it did to stdout, one
// "key value" line each (tau, frames, frame times, where the scene and the
// plots are on the screenshot), for tests and benchmarks.
#include <CLI/CLI.hpp>
#include <hdf5.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <thread>

#include "cli/errors.hpp"
#include "cli_checks.hpp"
#include "io/atomic_file.hpp"
#include "io/config.hpp"
#include "ui.hpp"
#include "viewer_io/io_live_files.hpp"
#include "window_context.hpp"
#include "worker.hpp"

namespace {

using granmix::cli::kExitBadInput;
using granmix::cli::kExitFailure;
using granmix::cli::kExitOk;

void error(const std::string& message) { granmix::cli::print_error(message); }

// Mesa's software renderer (llvmpipe) rasterises on one thread per core
// unless told otherwise; here it rasterises on the UI thread, so that the
// window is one thread beside the engine's and never takes the engine's
// core (with it there is no other core to rasterise on anyway). A value the
// user set is kept; a GPU driver ignores it.
void keep_the_renderer_on_this_thread() { setenv("LP_NUM_THREADS", "0", 0); }

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t k = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1));
  return v[k];
}

}  // namespace

int main(int argc, char** argv) {
  using namespace granmix;
  using namespace granmix::viewer;
  H5dont_atexit();  // as in granmix's main: a file whose write failed is not flushed again at exit
  granmix::cli::set_program_name("granmix-viewer");

  CLI::App app{"granmix-viewer: watch and steer a vibrated granular mixture while it runs"};
  std::string config_file;
  std::vector<std::string> overrides;
  int frames = 0;
  std::string screenshot;
  double min_tau = std::numeric_limits<double>::quiet_NaN();
  double timeout = 600.0;
  std::string speed = "max";
  std::uint64_t batch = 20000;
  std::string size = "1600x1000";
  std::string camera = "reset";
  std::string color = "species";
  std::string energy_axes;
  bool paused = false;
  double orbit = 0.0;
  double max_fps = 30.0;
  app.add_option("config", config_file, "TOML config (see assets/quick.toml); none: the built-in default");
  app.add_option("--set", overrides, "Override a config value: section.key=value (repeatable)");
  app.add_option("--frames", frames, "Scripted mode: draw this many frames once the run is set up, then exit")->check(granmix::cli::positive_number());
  app.add_option("--screenshot", screenshot, "Scripted mode: PNG of the window after the last frame");
  app.add_option("--min-tau", min_tau, "Scripted mode: also wait until the simulated time reaches this");
  app.add_option("--timeout", timeout, "Scripted mode: give up after this many seconds (exit status 1)");
  app.add_option("--speed", speed, "Simulated time per second, or 'max' (flat out)");
  app.add_option("--batch", batch, "Events per engine batch")->check(granmix::cli::positive_number());
  app.add_option("--size", size, "Window size WIDTHxHEIGHT");
  app.add_option("--camera", camera, "front, side, top or reset")
      ->check(CLI::IsMember({"front", "side", "top", "reset"}));
  app.add_option("--color", color, "species, speed, height or energy")
      ->check(CLI::IsMember({"species", "speed", "height", "energy"}));
  app.add_option("--orbit", orbit, "Turn the camera about the box, degrees per second");
  app.add_option("--max-fps", max_fps, "At most this many frames a second (default 30), leaving the rest to the engine")
      ->check(CLI::Range(1.0, 1000.0));
  app.add_flag("--paused", paused, "Start paused");
  if (const auto status = granmix::cli::parse_command_line(app, argc, argv)) return *status;
  const auto window_size = granmix::cli::parse_image_size(size);
  if (!window_size) {
    error("--size must be " + granmix::cli::image_size_rule() + " (got '" + size + "')");
    return kExitBadInput;
  }
  const auto [width, height] = *window_size;
  const bool scripted = frames > 0;
  if (!screenshot.empty() && !scripted) {
    error("--screenshot needs --frames N");
    return kExitBadInput;
  }
  if (!screenshot.empty()) {
    // Checked before the window opens, like every command's output.
    if (!viewer::names_a_png(screenshot)) {
      error("--screenshot must name a .png file (got '" + screenshot + "')");
      return kExitBadInput;
    }
    try {
      io::check_output_writable(screenshot);
    } catch (const io::OutputError& e) {
      error(std::string("--screenshot: ") + e.what());
      return kExitBadInput;
    }
  }

  io::Config config;
  try {
    config = config_file.empty() ? io::load_config_string("", overrides, "<built-in default>")
                                 : io::load_config(config_file, overrides);
  } catch (const io::ConfigError& e) {
    error(e.what());
    return kExitBadInput;
  }

  Worker::Options wopt;
  wopt.batch_events = batch;
  wopt.flat_out = speed == "max";
  if (!wopt.flat_out) {
    try {
      wopt.tau_per_second = std::stod(speed);
    } catch (const std::exception&) {
      wopt.tau_per_second = -1.0;
    }
    if (!(wopt.tau_per_second > 0.0)) {
      error("--speed must be a positive number or 'max', got '" + speed + "'");
      return kExitBadInput;
    }
  }
  wopt.start_playing = !paused;

  UiOptions uopt;
  uopt.config_path = config_file;
  uopt.camera = camera == "front" ? CameraPreset::front
                : camera == "side" ? CameraPreset::side
                : camera == "top"  ? CameraPreset::top
                                   : CameraPreset::reset;
  uopt.color = color == "speed"    ? ColorMode::speed
               : color == "height" ? ColorMode::height
               : color == "energy" ? ColorMode::kinetic_energy
                                   : ColorMode::species;
  uopt.orbit_degrees_per_second = orbit;
  uopt.max_fps = max_fps;

  try {
    WindowContext::Options win;
    win.width = width;
    win.height = height;
    win.title = "granmix-viewer: " + config.source;
    win.vsync = !scripted;
    keep_the_renderer_on_this_thread();
    const viewer_io::IoLiveFiles files;
    WindowContext window(win);
    Worker worker(config.spec, config.resolved_toml, config.source, wopt, files);
    Ui ui(window, worker, files, uopt);

    const auto started = std::chrono::steady_clock::now();
    bool shot_requested = false, done = false, timed_out = false;
    std::size_t first_running_frame = 0;  // frame times are counted from the first frame with particles
    bool running = false;
    // The engine's mean rate from the first frame with particles to the last one before the pause.
    std::chrono::steady_clock::time_point rate_from{}, rate_to{};
    std::uint64_t collisions_from = 0, collisions_to = 0;
    while (!done && ui.run_frame()) {
      if (!scripted) continue;
      if (!running && ui.frame().has_simulation) {
        running = true;
        first_running_frame = ui.frame_times().size();
        rate_from = std::chrono::steady_clock::now();
        collisions_from = ui.frame().status.counters.pair_collisions;
      }
      if (shot_requested) {
        done = true;
        break;
      }
      const Frame& f = ui.frame();
      const bool reached = std::isnan(min_tau) || (f.has_simulation && (f.status.tau >= min_tau ||
                                                                        f.status.state == RunState::finished));
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      if (running && ui.frames() >= first_running_frame + static_cast<std::uint64_t>(frames) && reached) {
        // Let the plots and the scene catch up with the newest frame, then shoot.
        rate_to = std::chrono::steady_clock::now();
        collisions_to = f.status.counters.pair_collisions;
        worker.send(Pause{});
        if (!screenshot.empty()) ui.request_window_screenshot(screenshot);
        shot_requested = true;
        if (screenshot.empty()) done = true;
      } else if (elapsed > timeout) {
        timed_out = true;
        break;
      }
    }

    if (scripted) {
      const Frame& f = ui.frame();
      const auto& times = ui.frame_times();
      // Frame times once the particles are there, less the first few (shader
      // compilation, first uploads).
      const std::size_t skip = std::min(times.size(), first_running_frame + 5);
      std::vector<double> steady(times.begin() + static_cast<std::ptrdiff_t>(skip), times.end());
      double mean = 0.0;
      for (double t : steady) mean += t;
      mean = steady.empty() ? NAN : mean / static_cast<double>(steady.size());
      std::printf("gl %s\n", window.gl_info().c_str());
      std::printf("particles %zu\n", f.spec.system.particles);
      std::printf("tau_start %.6f\n", -config.spec.run.relax_time);
      std::printf("tau %.6f\n", f.status.tau);
      std::printf("phase %s\n", phase_name(f.status.phase));
      std::printf("samples %zu\n", f.samples);
      std::printf("collisions %llu\n", static_cast<unsigned long long>(f.status.counters.pair_collisions));
      std::printf("collisions_per_second %.4g\n", f.status.collisions_per_second);
      std::printf("collisions_per_cpu_second %.4g\n", f.status.collisions_per_cpu_second);
      const double rate_seconds = std::chrono::duration<double>(rate_to - rate_from).count();
      std::printf("collisions_per_second_mean %.4g\n",
                  rate_seconds > 0.0 ? static_cast<double>(collisions_to - collisions_from) / rate_seconds : 0.0);
      std::printf("batch_events %llu\n", static_cast<unsigned long long>(f.status.batch_events));
      std::printf("frames %llu\n", static_cast<unsigned long long>(ui.frames()));
      std::printf("scene_renders %llu\n", static_cast<unsigned long long>(ui.scene_renders()));
      std::printf("scene_render_ms_last %.2f\n", 1e3 * ui.last_scene_render_seconds());
      std::printf("chart_renders %llu\n", static_cast<unsigned long long>(ui.chart_renders()));
      std::printf("chart_render_ms_last %.2f\n", 1e3 * ui.last_chart_render_seconds());
      std::printf("frames_timed %zu\n", steady.size());
      std::printf("frame_ms_mean %.2f\n", 1e3 * mean);
      std::printf("frames_per_second %.2f\n", 1.0 / mean);
      std::printf("frames_per_second_wall %.2f\n", ui.frames_per_second());
      std::printf("frame_ms_median %.2f\n", 1e3 * percentile(steady, 0.5));
      std::printf("frame_ms_p95 %.2f\n", 1e3 * percentile(steady, 0.95));
      std::printf("frame_ms_max %.2f\n", 1e3 * percentile(steady, 1.0));
      rusage usage{};
      getrusage(RUSAGE_SELF, &usage);
      std::printf("peak_rss_mb %.1f\n", static_cast<double>(usage.ru_maxrss) / 1024.0);  // ru_maxrss is in kB
      const UiLayout l = ui.layout();
      std::printf("scene_rect %d %d %d %d\n", l.scene[0], l.scene[1], l.scene[2], l.scene[3]);
      std::printf("step_button %d %d %d %d\n", l.step_button[0], l.step_button[1], l.step_button[2], l.step_button[3]);
      static const char* kCameras[] = {"front", "side", "top", "reset"};
      std::printf("camera %s\n", kCameras[static_cast<int>(ui.camera())]);
      for (const UiLayout::Plot& p : l.plots) {
        std::printf("plot_area %s %d %d %d %d\n", p.name.c_str(), p.plot_area[0], p.plot_area[1], p.plot_area[2],
                    p.plot_area[3]);
      }
      bool failed = timed_out;
      for (const Message& m : ui.log()) {
        std::fprintf(m.kind == Message::Kind::error ? stderr : stdout, "%s %s\n",
                     m.kind == Message::Kind::error ? "error" : "message", m.text.c_str());
        if (m.kind == Message::Kind::error) failed = true;
      }
      if (timed_out) error("timed out after " + std::to_string(timeout) + " s at tau = " + std::to_string(f.status.tau));
      std::fflush(stdout);
      return failed ? kExitFailure : kExitOk;
    }
  } catch (const std::exception& e) {
    error(e.what());
    return kExitFailure;
  }
  return kExitOk;
}
