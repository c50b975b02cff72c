// granmix-viewer: the interactive explorer. Opens a window, runs the engine in
// a worker thread, and shows the particles and the live plots while the run
// goes on (viewer/ui.hpp has the controls, viewer/worker.hpp the threads).
//
//   granmix-viewer [CONFIG.toml] [--set section.key=value ...]
//   granmix-viewer CONFIG --frames N --screenshot out.png   (scripted: N frames, then exit)
//
// In the scripted mode the program prints what it did to stdout, one
// "key value" line each (tau, rates, frame times, memory, where the scene and
// the plots are on the screenshot), for tests and benchmarks.
//
// main() parses the command line, checks it (bad input: exit status 2 before
// any window opens) and runs the window.
#include <CLI/CLI.hpp>
#include <hdf5.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>

#include "cli/errors.hpp"
#include "cli_checks.hpp"
#include "io/atomic_file.hpp"
#include "io/config.hpp"
#include "ui.hpp"
#include "viewer_io/io_live_files.hpp"
#include "window_context.hpp"
#include "worker.hpp"

namespace {

using namespace granmix;
using namespace granmix::viewer;
using Clock = std::chrono::steady_clock;

// The command line as given.
struct CommandLine {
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
  bool paused = false;
  double orbit = 0.0;
  double max_fps = 30.0;
};

void add_options(CLI::App& app, CommandLine& c) {
  app.add_option("config", c.config_file, "TOML config (see assets/quick.toml); none: the built-in default");
  app.add_option("--set", c.overrides, "Override a config value: section.key=value (repeatable)");
  app.add_option("--frames", c.frames, "Scripted mode: draw this many frames once the run is set up, then exit")
      ->check(cli::positive_number());
  app.add_option("--screenshot", c.screenshot, "Scripted mode: PNG of the window after the last frame");
  app.add_option("--min-tau", c.min_tau, "Scripted mode: also wait until the simulated time reaches this");
  app.add_option("--timeout", c.timeout, "Scripted mode: give up after this many seconds (exit status 1)");
  app.add_option("--speed", c.speed, "Simulated time per second, or 'max' (flat out)");
  app.add_option("--batch", c.batch, "Events per engine batch")->check(cli::positive_number());
  app.add_option("--size", c.size, "Window size WIDTHxHEIGHT");
  app.add_option("--camera", c.camera, "front, side, top or reset")
      ->check(CLI::IsMember({"front", "side", "top", "reset"}));
  app.add_option("--color", c.color, color_mode_list() + " (spin: rough spheres only)")
      ->check([](const std::string& v) {
        return color_mode_named(v) ? std::string() : "must be " + color_mode_list() + " (got '" + v + "')";
      });
  app.add_option("--orbit", c.orbit, "Turn the camera about the box, degrees per second");
  app.add_option("--max-fps", c.max_fps, "At most this many frames a second (default 30), leaving the rest to the engine")
      ->check(CLI::Range(1.0, 1000.0));
  app.add_flag("--paused", c.paused, "Start paused");
}

// What the checked command line asks for.
struct Setup {
  io::Config config;
  WindowContext::Options window;
  Worker::Options worker;
  UiOptions ui;
  int frames = 0;  // scripted mode when positive
  std::string screenshot;
  double min_tau = 0.0, timeout = 0.0;
};

// The --screenshot's name and directory, checked before the window opens,
// like every command's output.
void check_screenshot(const CommandLine& c) {
  if (c.screenshot.empty()) return;
  if (c.frames <= 0) throw std::invalid_argument("--screenshot needs --frames N");
  if (!names_a_png(c.screenshot))
    throw std::invalid_argument("--screenshot must name a .png file (got '" + c.screenshot + "')");
  try {
    io::check_output_writable(c.screenshot);
  } catch (const io::OutputError& e) {
    throw std::invalid_argument(std::string("--screenshot: ") + e.what());
  }
}

Worker::Options worker_options(const CommandLine& c) {
  Worker::Options o;
  o.batch_events = c.batch;
  o.flat_out = c.speed == "max";
  if (!o.flat_out) {
    try {
      o.tau_per_second = std::stod(c.speed);
    } catch (const std::exception&) {
      o.tau_per_second = -1.0;
    }
    if (!(o.tau_per_second > 0.0))
      throw std::invalid_argument("--speed must be a positive number or 'max', got '" + c.speed + "'");
  }
  o.start_playing = !c.paused;
  return o;
}

UiOptions ui_options(const CommandLine& c) {
  UiOptions o;
  o.config_path = c.config_file;
  o.camera = c.camera == "front" ? CameraPreset::front
             : c.camera == "side" ? CameraPreset::side
             : c.camera == "top"  ? CameraPreset::top
                                  : CameraPreset::reset;
  o.color = color_mode_named(c.color).value_or(ColorMode::species);
  o.orbit_degrees_per_second = c.orbit;
  o.max_fps = c.max_fps;
  return o;
}

// Throws std::invalid_argument (an option) or io::ConfigError (the config).
Setup check(const CommandLine& c) {
  Setup s;
  const auto size = cli::parse_image_size(c.size);
  if (!size) throw std::invalid_argument("--size must be " + cli::image_size_rule() + " (got '" + c.size + "')");
  check_screenshot(c);
  s.config = c.config_file.empty() ? io::load_config_string("", c.overrides, "<built-in default>")
                                   : io::load_config(c.config_file, c.overrides);
  s.worker = worker_options(c);
  s.ui = ui_options(c);
  if (needs_rotation(s.ui.color) && !is_rough(s.config.spec.system))
    throw std::invalid_argument("--color " + c.color +
                                " needs rough spheres, and this config's are smooth: set "
                                "collisions.tangential_restitution above -1 (or colour by another quantity)");
  s.window.width = size->first;
  s.window.height = size->second;
  s.window.title = "granmix-viewer: " + s.config.source;
  s.window.vsync = c.frames <= 0;
  s.frames = c.frames;
  s.screenshot = c.screenshot;
  s.min_tau = c.min_tau;
  s.timeout = c.timeout;
  return s;
}

// Mesa's software renderer (llvmpipe) rasterises on one thread per core
// unless told otherwise; here it rasterises on the UI thread, so that the
// window is one thread beside the engine's and never takes the engine's
// core (with it there is no other core to rasterise on anyway). A value the
// user set is kept; a GPU driver ignores it.
void keep_the_renderer_on_this_thread() { setenv("LP_NUM_THREADS", "0", 0); }

// What a scripted run measured beyond what the UI keeps.
struct ScriptedRun {
  bool timed_out = false;
  std::size_t first_running_frame = 0;  // frame times are counted from the first frame with particles
  // The engine's mean rate from the first frame with particles to the last one before the pause.
  Clock::time_point rate_from{}, rate_to{};
  std::uint64_t collisions_from = 0, collisions_to = 0;
};

// N frames once the run is set up (and, with --min-tau, until tau reaches
// it), then a pause and the screenshot's frame; or the timeout.
ScriptedRun run_frames(Ui& ui, Worker& worker, const Setup& s) {
  ScriptedRun r;
  const auto started = Clock::now();
  bool running = false;
  while (ui.run_frame()) {
    const Frame& f = ui.frame();
    if (!running && f.has_simulation) {
      running = true;
      r.first_running_frame = ui.frame_times().size();
      r.rate_from = Clock::now();
      r.collisions_from = f.status.counters.pair_collisions;
    }
    const bool reached = std::isnan(s.min_tau) ||
                         (f.has_simulation && (f.status.tau >= s.min_tau || f.status.state == RunState::finished));
    if (running && ui.frames() >= r.first_running_frame + static_cast<std::uint64_t>(s.frames) && reached) {
      r.rate_to = Clock::now();
      r.collisions_to = f.status.counters.pair_collisions;
      // Let the plots and the scene catch up with the newest frame, then shoot.
      worker.send(Pause{});
      if (s.screenshot.empty()) break;
      ui.request_window_screenshot(s.screenshot);
      ui.run_frame();
      break;
    }
    if (std::chrono::duration<double>(Clock::now() - started).count() > s.timeout) {
      r.timed_out = true;
      break;
    }
  }
  return r;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t k = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1));
  return v[k];
}

// The run's state, its rates and memory.
void print_run(const Ui& ui, const Setup& s, const ScriptedRun& r) {
  const Frame& f = ui.frame();
  std::printf("particles %zu\n", f.spec.system.particles);
  std::printf("tau_start %.6f\n", -s.config.spec.run.relax_time);
  std::printf("tau %.6f\n", f.status.tau);
  std::printf("phase %s\n", phase_name(f.status.phase));
  std::printf("samples %zu\n", f.samples);
  std::printf("collisions %llu\n", static_cast<unsigned long long>(f.status.counters.pair_collisions));
  std::printf("collisions_per_second %.4g\n", f.status.collisions_per_second);
  std::printf("collisions_per_cpu_second %.4g\n", f.status.collisions_per_cpu_second);
  const double rate_seconds = std::chrono::duration<double>(r.rate_to - r.rate_from).count();
  std::printf("collisions_per_second_mean %.4g\n",
              rate_seconds > 0.0 ? static_cast<double>(r.collisions_to - r.collisions_from) / rate_seconds : 0.0);
  std::printf("batch_events %llu\n", static_cast<unsigned long long>(f.status.batch_events));
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("peak_rss_mb %.1f\n", static_cast<double>(usage.ru_maxrss) / 1024.0);  // ru_maxrss is in kB
}

// The frames: their number, the renders, and the times once the particles
// are there, less the first few (shader compilation, first uploads).
void print_frames(const Ui& ui, const ScriptedRun& r) {
  const auto& times = ui.frame_times();
  const std::size_t skip = std::min(times.size(), r.first_running_frame + 5);
  const std::vector<double> steady(times.begin() + static_cast<std::ptrdiff_t>(skip), times.end());
  double mean = 0.0;
  for (double t : steady) mean += t;
  mean = steady.empty() ? NAN : mean / static_cast<double>(steady.size());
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
}

// Where things are in the window, for the tests' checks of the screenshot.
void print_layout(const Ui& ui) {
  const UiLayout l = ui.layout();
  std::printf("scene_rect %d %d %d %d\n", l.scene[0], l.scene[1], l.scene[2], l.scene[3]);
  std::printf("step_button %d %d %d %d\n", l.step_button[0], l.step_button[1], l.step_button[2], l.step_button[3]);
  static const char* kCameras[] = {"front", "side", "top", "reset"};
  std::printf("camera %s\n", kCameras[static_cast<int>(ui.camera())]);
  for (const UiLayout::Plot& p : l.plots)
    std::printf("plot_area %s %d %d %d %d\n", p.name.c_str(), p.plot_area[0], p.plot_area[1], p.plot_area[2],
                p.plot_area[3]);
}

// The summary and the log; exit status 1 on a timeout or a logged error.
int report(const Ui& ui, const WindowContext& window, const Setup& s, const ScriptedRun& r) {
  std::printf("gl %s\n", window.gl_info().c_str());
  print_run(ui, s, r);
  print_frames(ui, r);
  print_layout(ui);
  bool failed = r.timed_out;
  for (const Message& m : ui.log()) {
    const bool is_error = m.kind == Message::Kind::error;
    std::fprintf(is_error ? stderr : stdout, "%s %s\n", is_error ? "error" : "message", m.text.c_str());
    failed |= is_error;
  }
  if (r.timed_out)
    cli::print_error("timed out after " + std::to_string(s.timeout) + " s at tau = " +
                     std::to_string(ui.frame().status.tau));
  std::fflush(stdout);
  return failed ? cli::kExitFailure : cli::kExitOk;
}

int run(const Setup& s) {
  try {
    const viewer_io::IoLiveFiles files;
    keep_the_renderer_on_this_thread();
    WindowContext window(s.window);
    Worker worker(s.config.spec, s.config.resolved_toml, s.config.source, s.worker, files);
    Ui ui(window, worker, files, s.ui);
    if (s.frames <= 0) {
      while (ui.run_frame()) {
      }
      return cli::kExitOk;
    }
    const ScriptedRun r = run_frames(ui, worker, s);
    return report(ui, window, s, r);
  } catch (const std::exception& e) {
    cli::print_error(e.what());
    return cli::kExitFailure;
  }
}

}  // namespace

int main(int argc, char** argv) {
  H5dont_atexit();  // as in granmix's main: a file whose write failed is not flushed again at exit
  cli::set_program_name("granmix-viewer");
  CLI::App app{"granmix-viewer: watch and steer a vibrated granular mixture while it runs"};
  CommandLine command_line;
  add_options(app, command_line);
  if (const auto status = cli::parse_command_line(app, argc, argv)) return *status;
  Setup setup;
  if (const int status = cli::check_input([&] { setup = check(command_line); }); status != cli::kExitOk) return status;
  return run(setup);
}
