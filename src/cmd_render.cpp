// `granmix render`: one PNG per particle snapshot, drawn headless (OSMesa)
// with the same scene as the live viewer, and optionally an MP4 through
// ffmpeg. The input is a run's file (its stored snapshots) or a config,
// which is simulated and drawn as it goes, storing nothing.
#include <CLI/CLI.hpp>

#include <vtkRenderWindow.h>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include "cli_checks.hpp"
#include "commands.hpp"
#include "granmix/simulation.hpp"
#include "io/atomic_file.hpp"
#include "io/config.hpp"
#include "io/h5_writer.hpp"
#include "offscreen_window.hpp"
#include "render_common.hpp"
#include "scene.hpp"
#include "snapshot_file.hpp"
#include "viewer_io/png_file.hpp"

extern char** environ;

namespace granmix::cli {
namespace fs = std::filesystem;

namespace {

// frame_00000.png, ...: the names ffmpeg's frame_%05d.png reads.
std::string frame_name(std::size_t f) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05zu.png", f);
  return name;
}

// A bad option or input file; check_input() turns it into exit status 2.
class BadInput : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

std::pair<int, int> parse_size(const std::string& text) {
  const auto size = parse_image_size(text);
  if (!size) throw BadInput("--size must be " + image_size_rule() + " (got '" + text + "')");
  return *size;
}

viewer::ColorMode parse_color(const std::string& s) {
  if (const auto mode = viewer::color_mode_named(s)) return *mode;
  throw BadInput("--color must be " + viewer::color_mode_list() + " (got '" + s + "')");
}

struct Slab {
  bool on = false;
  int axis = 1;
  double center = 0.5, width = 0.1;
};

Slab parse_slab(const std::string& s) {
  Slab slab;
  if (s.empty()) return slab;
  char axis = 0, extra = 0;
  double c = 0, w = 0;
  if (std::sscanf(s.c_str(), "%c:%lf:%lf%c", &axis, &c, &w, &extra) != 3 || (axis != 'x' && axis != 'y' && axis != 'z') ||
      !(c >= 0.0 && c <= 1.0) || !(w > 0.0 && w <= 1.0))
    throw BadInput("--slab must be AXIS:CENTER:WIDTH with AXIS x, y or z and CENTER, WIDTH fractions of the box "
                   "edge, e.g. y:0.5:0.1 (got '" + s + "')");
  slab.on = true;
  slab.axis = axis - 'x';
  slab.center = c;
  slab.width = w;
  return slab;
}

viewer::SceneInfo scene_info(const Spec& spec) {
  viewer::SceneInfo info;
  for (const SpeciesSpec& s : spec.system.species) {
    info.species_names.push_back(s.name);
    info.masses.push_back(s.mass);
    info.diameters.push_back(s.diameter);
  }
  info.plate = spec.system.boundary == Boundary::vibrated;
  if (info.plate) info.plate_amplitude = plate_surface_top(spec.system.base.model, spec.system.base.amplitude);
  return info;
}

// The caption's markup (viewer/rich_text.hpp): tau, e (or the restitution
// matrix), N, the slab, and the plate's height z_b.
std::string caption(const Snapshot& s, const Spec& spec, const viewer::SceneOptions& o) {
  std::string text = "tau = " + num(s.tau, "%.2f") + "     " + restitution_label(spec) + "     N = " +
                     grouped(s.species.size());
  if (s.tau < 0.0) text += "     (elastic relaxation)";
  if (o.slab) {
    const std::string axis(1, static_cast<char>('x' + o.slab_axis));
    text += "     slab " + axis + " / L_" + axis + " in [" + num(o.slab_center - 0.5 * o.slab_width, "%.2f") + ", " +
            num(o.slab_center + 0.5 * o.slab_width, "%.2f") + "]";
  }
  if (spec.system.boundary == Boundary::vibrated) {
    const double h = std::abs(s.plate_height) < 5e-4 ? 0.0 : s.plate_height;
    text += "\nplate z_b = " + std::string(h < 0 ? "-" : h > 0 ? "+" : "") + num(std::abs(h), "%.3f") +
            " sigma     (A = " + num(spec.system.base.amplitude) + " sigma, f = " + num(spec.system.base.frequency) +
            ")";
  }
  return text;
}

// The directory of PATH entries holding an executable `name`, or empty.
std::string find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path) return "";
  std::string p = path;
  std::size_t start = 0;
  while (start <= p.size()) {
    const std::size_t end = p.find(':', start);
    const std::string dir = p.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (!dir.empty()) {
      const fs::path candidate = fs::path(dir) / name;
      if (access(candidate.c_str(), X_OK) == 0 && fs::is_regular_file(candidate)) return candidate.string();
    }
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return "";
}

// Joins DIR/frame_%05d.png (count frames) into an H.264 MP4. Returns the
// exit status.
int make_mp4(const fs::path& dir, std::size_t count, double fps, const std::string& out, bool quiet) {
  const std::string ffmpeg = find_on_path("ffmpeg");
  if (ffmpeg.empty()) {
    print_error("--mp4: ffmpeg is not installed (not found on PATH), so no " + out +
                " was made; the frames are in " + dir.string() +
                ". Install it (Debian: apt-get install ffmpeg) and run: ffmpeg -framerate " + num(fps) + " -i " +
                (dir / "frame_%05d.png").string() + " -pix_fmt yuv420p " + out);
    return kExitFailure;
  }
  std::vector<std::string> args = {ffmpeg, "-y", "-loglevel", "error", "-framerate", num(fps, "%g"),
                                   "-i", (dir / "frame_%05d.png").string(), "-frames:v", std::to_string(count),
                                   // yuv420p (what players expect) needs even sides.
                                   "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2:color=white", "-c:v", "libx264",
                                   "-pix_fmt", "yuv420p", "-crf", "18", "-movflags", "+faststart", out};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, ffmpeg.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
    print_error("--mp4: cannot start " + ffmpeg);
    return kExitFailure;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !fs::exists(out)) {
    print_error("--mp4: ffmpeg failed to make " + out + " (exit status " +
                std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + "); the frames are in " +
                dir.string());
    return kExitFailure;
  }
  if (!quiet) std::printf("  movie       %s (%zu frames at %g frames/s)\n", out.c_str(), count, fps);
  return kExitOk;
}

// --color-range: "first" (the first frame's range, kept for the sequence),
// "auto" (each frame its own) or MIN:MAX.
struct ColorRange {
  enum class Kind { first, per_frame, fixed } kind = Kind::first;
  double min = 0.0, max = 0.0;
};

ColorRange parse_color_range(const std::string& s, viewer::ColorMode mode) {
  ColorRange r;
  if (s.empty() || s == "first") return r;
  if (mode == viewer::ColorMode::species)
    throw BadInput("--color-range applies to --color speed, height, energy or spin (the colours are by species)");
  if (s == "auto") {
    r.kind = ColorRange::Kind::per_frame;
    return r;
  }
  char extra = 0;
  if (std::sscanf(s.c_str(), "%lf:%lf%c", &r.min, &r.max, &extra) != 2 || !std::isfinite(r.min) ||
      !std::isfinite(r.max) || !(r.max > r.min))
    throw BadInput("--color-range must be first, auto or MIN:MAX with MIN < MAX, e.g. 0:2.5 (got '" + s + "')");
  r.kind = ColorRange::Kind::fixed;
  return r;
}

// The plate's phases (fractions of its period) that the frames show; when
// there are one or two, every frame finds the plate at the same height
// (sin 0 = sin pi) and a movie never shows it move.
std::size_t plate_phases(const std::vector<double>& times, double frequency) {
  std::vector<double> phases;
  for (double t : times) {
    double ph = t * frequency - std::floor(t * frequency);
    if (ph > 1.0 - 1e-6) ph = 0.0;
    if (std::none_of(phases.begin(), phases.end(), [&](double q) { return std::abs(q - ph) < 1e-3; }))
      phases.push_back(ph);
    if (phases.size() > 2) break;
  }
  return phases.size();
}

// A note for frames that alias the plate's period, with an interval that does not.
std::string aliasing_note(const std::vector<double>& times, const Spec& spec) {
  const SystemSpec& sys = spec.system;
  if (sys.boundary != Boundary::vibrated || sys.base.model != PlateModel::moving || times.size() < 3) return "";
  const double f = sys.base.frequency, period = 1.0 / f;
  if (!(f > 0.0) || plate_phases(times, f) > 2) return "";
  const double dt = times[1] - times[0];
  return "the frames are " + num(dt, "%g") + " apart, " + num(dt * f, "%g") + " plate period" +
         (std::abs(dt * f - 1.0) < 1e-9 ? "" : "s") + " (1/f = " +
         num(period, "%g") + "): the plate is at the same height in every frame and the movie never shows it "
         "move; a frame interval of " + num(period / 20.0, "%g") + " (20 frames a period) shows its motion, " +
         num(period * (std::max(1.0, std::round(dt * f)) + 0.05), "%g") + " a slowed-down stroboscope";
}

class FrameProgress {
 public:
  FrameProgress(bool quiet, std::size_t total) : enabled_(!quiet && isatty(2)), total_(total) {}
  void update(std::size_t done, double tau) {
    if (!enabled_) return;
    std::fprintf(stderr, "\rrender: frame %zu/%zu  tau = %.2f   ", done, total_, tau);
    std::fflush(stderr);
  }
  void finish() {
    if (enabled_) std::fprintf(stderr, "\r%60s\r", "");
  }

 private:
  bool enabled_;
  std::size_t total_;
};

// What the options ask for, checked.
struct RenderSettings {
  int width = 0, height = 0;
  viewer::SceneOptions scene;
  ColorRange color_range;
  viewer::CameraPreset preset = viewer::CameraPreset::front;
  bool orbit = false;
  int msaa = -1;  // samples a pixel; -1: auto (multisampling_for)
};

// --msaa auto: 4 samples a pixel up to kMsaaAutoParticles particles, none
// above. Multisampling costs a quarter of a frame's time; beyond this size
// the spheres are a few pixels across, and without it the mapper draws them
// as point sprites (viewer/sphere_mapper.hpp), so that a frame of the
// paper's 500,000 draws in well under a second (docs/benchmarks.md).
constexpr std::size_t kMsaaAutoParticles = 200000;

int multisampling_for(int asked, std::size_t particles) {
  if (asked >= 0) return asked;
  return particles > kMsaaAutoParticles ? 0 : 4;
}

RenderSettings parse_render_options(const RenderOptions& o) {
  RenderSettings s;
  std::tie(s.width, s.height) = parse_size(o.size);
  s.scene.color = parse_color(o.color);
  s.color_range = parse_color_range(o.color_range, s.scene.color);
  if (s.color_range.kind == ColorRange::Kind::fixed) {
    s.scene.color_min = s.color_range.min;
    s.scene.color_max = s.color_range.max;
  }
  const Slab slab = parse_slab(o.slab);
  s.scene.slab = slab.on;
  s.scene.slab_axis = slab.axis;
  s.scene.slab_center = slab.center;
  s.scene.slab_width = slab.width;
  if (o.camera == "front") s.preset = viewer::CameraPreset::front;
  else if (o.camera == "side") s.preset = viewer::CameraPreset::side;
  else if (o.camera == "top") s.preset = viewer::CameraPreset::top;
  else if (o.camera == "perspective") s.preset = viewer::CameraPreset::reset;
  else if (o.camera == "orbit") {
    s.preset = viewer::CameraPreset::reset;
    s.orbit = true;
  } else {
    throw BadInput("--camera must be front, side, top, perspective or orbit (got '" + o.camera + "')");
  }
  if (o.every < 1) throw BadInput("--every must be at least 1");
  if (!(o.fps > 0.0 && o.fps <= 240.0)) throw BadInput("--fps must be in (0, 240]");
  if (!o.mp4.empty() && !o.mp4.ends_with(".mp4")) throw BadInput("--mp4 FILE must end in .mp4");
  if (!(o.interval >= 0.0)) throw BadInput("--interval must be positive");
  if (o.msaa == "auto") s.msaa = -1;
  else if (o.msaa == "0" || o.msaa == "2" || o.msaa == "4" || o.msaa == "8") s.msaa = std::stoi(o.msaa);
  else throw BadInput("--msaa must be 0, 2, 4, 8 or auto (got '" + o.msaa + "')");
  return s;
}

// What is drawn: the spec, the tau of every frame, and where each frame
// comes from (simulated from a config, or read from a run's file).
struct RenderInput {
  bool from_config = false;
  std::unique_ptr<SnapshotFile> file;
  Spec spec;
  std::vector<double> frame_times;
  std::vector<std::size_t> file_frames;
};

std::size_t particles_of(const RenderInput& in) {
  if (in.frame_times.empty()) return 0;
  return in.file ? in.file->particles() : in.spec.system.particles;
}

RenderInput frames_of_a_config(const RenderOptions& o) {
  RenderInput in;
  in.from_config = true;
  // The VACF is not drawn: no waiting times (so that a shortened
  // --set run.time needs no matching vacf.waiting_times); --set wins.
  std::vector<std::string> overrides{"vacf.waiting_times=[]"};
  overrides.insert(overrides.end(), o.overrides.begin(), o.overrides.end());
  in.spec = io::load_config(o.input, overrides).spec;
  const double dt = o.interval > 0.0 ? o.interval : in.spec.run.snapshot_interval;
  if (!(dt > 0.0))
    throw BadInput("rendering " + o.input + " needs a frame interval: set run.snapshot_interval in the config "
                   "(or --set run.snapshot_interval=0.5) or give --interval");
  constexpr double kMaxFrames = 1e6;
  if (in.spec.run.time / dt > kMaxFrames)
    throw BadInput("a frame every " + num(dt, "%g") + " over run.time = " + num(in.spec.run.time, "%g") +
                   " is more than 10^6 frames: choose a larger --interval (or run.snapshot_interval)");
  const auto K = static_cast<std::size_t>(std::floor(in.spec.run.time / dt + 1e-9));
  for (std::size_t k = 0; k <= K; k += o.every) in.frame_times.push_back(static_cast<double>(k) * dt);
  in.spec.run.snapshot_interval = 0.0;  // the engine stores nothing; frames are drawn as they come
  return in;
}

RenderInput frames_of_a_run_file(const RenderOptions& o) {
  if (!o.overrides.empty()) throw BadInput("--set applies to a config (.toml), not to a run's file");
  if (o.interval > 0.0)
    throw BadInput("--interval applies to a config (.toml); a run's file is drawn at its stored snapshots "
                   "(use --every to skip some)");
  RenderInput in;
  in.file = std::make_unique<SnapshotFile>(o.input);
  in.spec = in.file->spec();
  for (std::size_t k = 0; k < in.file->frames(); k += o.every) {
    in.file_frames.push_back(k);
    in.frame_times.push_back(in.file->times()[k]);
  }
  return in;
}

// Colour by spin needs angular velocities: rough spheres in the config, or
// in the run's file.
void check_color_has_data(const RenderOptions& o, viewer::ColorMode mode, const RenderInput& in) {
  if (!viewer::needs_rotation(mode)) return;
  if (in.from_config ? is_rough(in.spec.system) : in.file->rough()) return;
  throw BadInput("--color " + o.color + " needs rough spheres, and " + o.input +
                 (in.from_config ? " has smooth ones: set collisions.tangential_restitution above -1"
                                 : " holds no angular velocities (smooth spheres)") +
                 "; colour by another quantity");
}

// The frames on disk, the seconds spent, summed over them (getting the
// snapshot by reading or simulating, filling the scene, drawing and reading
// the pixels back, writing the PNG), and the colour range of the first.
struct FrameCosts {
  std::size_t written = 0;
  double input_s = 0.0, update_s = 0.0, draw_s = 0.0, png_s = 0.0;
  std::array<double, 2> first_range{0.0, 0.0};
};

// Draws every frame into DIR/frame_NNNNN.png, until the last or an interrupt.
FrameCosts draw_frames(const RenderOptions& o, RenderSettings& s, RenderInput& in,
                       viewer::OffscreenWindow& window) {
  FrameCosts costs;
  viewer::Scene scene;
  window.window()->AddRenderer(scene.renderer());
  scene.set_camera(s.preset);
  const viewer::SceneInfo info = scene_info(in.spec);
  std::optional<Simulation> sim;
  if (in.from_config) sim.emplace(in.spec);
  FrameProgress progress(o.quiet, in.frame_times.size());
  const std::size_t frames = in.frame_times.size();
  const double orbit_step = s.orbit && frames > 1 ? 360.0 / static_cast<double>(frames) : 0.0;
  const bool by_value = s.scene.color != viewer::ColorMode::species;
  for (std::size_t f = 0; f < frames; ++f) {
    if (interrupted()) break;
    using Clock = std::chrono::steady_clock;
    auto lap = [t = Clock::now()](double& into) mutable {
      const auto now = Clock::now();
      into += std::chrono::duration<double>(now - t).count();
      t = now;
    };
    Snapshot snap;
    if (sim) {
      sim->advance_to(in.frame_times[f]);
      snap = sim->snapshot();
    } else {
      snap = in.file->read(in.file_frames[f]);
    }
    if (by_value && ((f == 0 && s.color_range.kind == ColorRange::Kind::first) ||
                     s.color_range.kind == ColorRange::Kind::per_frame)) {
      // first: one colour scale for the whole sequence, from its first
      // frame; auto: each frame's own.
      const auto r = viewer::auto_color_range(snap, info, s.scene.color);
      s.scene.color_min = r[0];
      s.scene.color_max = r[1];
    }
    if (by_value && f == 0) costs.first_range = {s.scene.color_min, s.scene.color_max};
    lap(costs.input_s);
    scene.update(snap, info, s.scene);
    scene.set_caption(caption(snap, in.spec, s.scene));
    if (f > 0 && orbit_step != 0.0) scene.orbit(orbit_step);
    lap(costs.update_s);
    const viewer::Image image = window.capture();
    lap(costs.draw_s);
    viewer_io::write_png(image, fs::path(o.out_dir) / frame_name(f));
    lap(costs.png_s);
    ++costs.written;
    progress.update(costs.written, snap.tau);
  }
  progress.finish();
  return costs;
}

void print_render_summary(const RenderOptions& o, const RenderSettings& s, const RenderInput& in,
                          const FrameCosts& costs, double wall, const std::string& gl_info) {
  const std::size_t written = costs.written;
  std::vector<std::string> names;
  for (std::size_t f = 0; f < written; ++f) names.push_back(frame_name(f));
  note_leftovers("render", o.out_dir, leftover_files(o.out_dir, "frame_", 5, {".png"}, names));
  std::printf("granmix render: %zu frames of %d x %d from %s into %s\n", written, s.width, s.height, o.input.c_str(),
              o.out_dir.c_str());
  std::printf("  particles   %s (%s), colour by %s, camera %s\n", grouped(particles_of(in)).c_str(),
              viewer::rich::plain(restitution_label(in.spec)).c_str(), o.color.c_str(), o.camera.c_str());
  const double n = written ? static_cast<double>(written) : 1.0;
  std::printf("  per frame   %.3f s: %s %.3f, scene %.3f, draw %.3f, PNG %.3f (%.1f s in all)\n",
              (costs.input_s + costs.update_s + costs.draw_s + costs.png_s) / n, in.from_config ? "simulate" : "read",
              costs.input_s / n, costs.update_s / n, costs.draw_s / n, costs.png_s / n, wall);
  if (s.scene.color != viewer::ColorMode::species) {
    const std::string range = num(costs.first_range[0], "%.4g") + " to " + num(costs.first_range[1], "%.4g");
    if (s.color_range.kind == ColorRange::Kind::per_frame)
      std::printf("  colours     %s, each frame its own range (auto; the first %s)\n", o.color.c_str(), range.c_str());
    else
      std::printf("  colours     %s %s in every frame (%s)\n", o.color.c_str(), range.c_str(),
                  s.color_range.kind == ColorRange::Kind::fixed ? "--color-range" : "the first frame's range");
  }
  const int samples = multisampling_for(s.msaa, particles_of(in));
  std::printf("  OpenGL      %s, %d x multisampling%s\n", gl_info.c_str(), samples,
              s.msaa >= 0 ? "" : (" (--msaa auto: " + std::string(samples ? "up to " : "above ") +
                                  grouped(kMsaaAutoParticles) + " particles)").c_str());
  if (const std::string note = aliasing_note(in.frame_times, in.spec); !note.empty())
    std::printf("  note        %s\n", note.c_str());
}

}  // namespace

int render(const RenderOptions& o) {
  RenderSettings settings;
  if (const int status = check_input([&] { settings = parse_render_options(o); }); status != kExitOk) return status;
  RenderInput input;
  std::optional<io::OutputDir> out_dir;  // removed again if the render fails before its first frame
  const auto open_input = [&] {
    input = o.input.ends_with(".toml") ? frames_of_a_config(o) : frames_of_a_run_file(o);
    check_color_has_data(o, settings.scene.color, input);
    if (!o.mp4.empty()) io::check_output_writable(o.mp4);  // before the frames, not after
    out_dir.emplace(o.out_dir);
  };
  if (const int status = check_input(open_input); status != kExitOk) return status;

  stop_on_interrupt();
  const auto started = std::chrono::steady_clock::now();
  std::size_t written = 0;
  try {
    viewer::OffscreenWindow window(settings.width, settings.height);
    window.set_multisamples(multisampling_for(settings.msaa, particles_of(input)));
    const FrameCosts costs = draw_frames(o, settings, input, window);
    written = costs.written;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (!o.quiet) print_render_summary(o, settings, input, costs, wall, window.gl_info());
  } catch (const SpecError& e) {
    print_error(e.what());
    return kExitBadInput;
  } catch (const BadSnapshot& e) {
    print_error(e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    print_error(std::string("render: ") + e.what());
    return kExitFailure;
  }
  if (interrupted()) {
    print_error("interrupted after " + std::to_string(written) + " frames (they are in " + o.out_dir + ")");
    return kExitInterrupted;
  }
  if (!o.mp4.empty()) return make_mp4(o.out_dir, written, o.fps, o.mp4, o.quiet);
  return kExitOk;
}

void add_render_command(CLI::App& app, int& exit_status) {
  auto o = std::make_shared<RenderOptions>();
  auto* cmd = app.add_subcommand(
      "render", "Draw particle snapshots to PNG frames (and an MP4) without a display: from a run's file, or "
                "simulating a config as it draws");
  cmd->add_option("input", o->input, "RUN.h5 (with snapshots) or CONFIG.toml")->required();
  cmd->add_option("-o,--out", o->out_dir, "Directory for frame_00000.png, ...")->required();
  cmd->add_option("--every", o->every, "Draw every K-th snapshot (default 1)")->check(positive_number());
  cmd->add_option("--size", o->size, "Image size WIDTHxHEIGHT (default 1280x720)");
  cmd->add_option("--color", o->color,
                  "Colour by " + viewer::color_mode_list() + " (default species; spin: |omega| of rough spheres)");
  cmd->add_option("--color-range", o->color_range,
                  "Colour scale of speed, height, energy or spin: first (the first frame's range for every frame, the "
                  "default), auto (each frame its own) or MIN:MAX");
  cmd->add_option("--camera", o->camera, "front, side, top (parallel views), perspective, or orbit (a full turn over the frames); default front");
  cmd->add_option("--slab", o->slab, "Only a slab of the box, AXIS:CENTER:WIDTH as fractions of the edge, e.g. y:0.5:0.1");
  cmd->add_option("--mp4", o->mp4, "Also join the frames into FILE.mp4 with ffmpeg");
  cmd->add_option("--fps", o->fps, "Frames per second of the MP4 (default 25)");
  cmd->add_option("--set", o->overrides, "CONFIG.toml only: override a config value, section.key=value");
  cmd->add_option("--interval", o->interval, "CONFIG.toml only: simulated time between frames (default run.snapshot_interval)");
  cmd->add_option("--msaa", o->msaa,
                  "Anti-aliasing samples a pixel: 0 (off, fastest), 2, 4, 8, or auto (the default: 4 up to 200,000 "
                  "particles, 0 above)");
  cmd->add_flag("-q,--quiet", o->quiet, "No progress or summary");
  cmd->callback([o, &exit_status] { exit_status = render(*o); });
}

}  // namespace granmix::cli
