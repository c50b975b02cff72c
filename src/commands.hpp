// The subcommands of the `granmix` program. Each returns the process exit
// status (cli/errors.hpp: 0 success, 1 a failure while running, 2 bad input,
// 130 interrupted) and uses the plumbing every command shares (cli/).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "cli/errors.hpp"
#include "cli/interrupt.hpp"

namespace CLI {
class App;
}

namespace granmix::cli {

struct RunOptions {
  std::string config;
  std::string output;
  std::vector<std::string> overrides;
  bool quiet = false;
  double checkpoint_every = 600.0;  // seconds of wall time; 0: only when interrupted
};
int run(const RunOptions& options);

struct BenchOptions {
  std::vector<std::size_t> particles{100000, 500000};
  double events_per_particle = 100.0;
  double restitution = 0.9;
  double cell_size = 0.0;  // 0: the engine's default
  int repeat = 1;          // timed windows per size
};
int bench(const BenchOptions& options);

// `granmix info RUN.h5`: whether the file is complete, the run's summary, its config.
struct InfoOptions {
  std::string input;
  bool no_config = false;
};
int info(const InfoOptions& options);

// `granmix render`, `figures`, `export` (viewer/, only with GRANMIX_WITH_VIEWER).
struct RenderOptions {
  std::string input;  // RUN.h5 or CONFIG.toml
  std::string out_dir;
  std::size_t every = 1;
  std::string size = "1280x720";
  std::string color = "species";  // species | speed | height | energy | spin
  std::string color_range = "first";  // first | auto | MIN:MAX
  std::string camera = "front";   // front | side | top | perspective | orbit
  std::string slab;               // "" or AXIS:CENTER:WIDTH, e.g. "y:0.5:0.1"
  std::string mp4;
  double fps = 25.0;
  std::vector<std::string> overrides;  // CONFIG.toml only
  double interval = 0.0;               // CONFIG.toml only; 0: run.snapshot_interval
  std::string msaa = "auto";           // multisampling samples: 0 (off), 2, 4, 8 or auto (see render.cpp)
  bool quiet = false;
};
int render(const RenderOptions& options);

struct FiguresOptions {
  std::vector<std::string> inputs;  // run files and/or ensemble files
  std::string out_dir;
  std::string formats = "png,pdf,svg";
  double dpi = 200.0;
  std::string width = "single";  // single | double | a length: 3.4in, 8.6cm, 246pt
  bool no_titles = false;
  bool quiet = false;
};
int figures(const FiguresOptions& options);

struct ExportOptions {
  std::string input;
  std::string out_dir;
  std::string format = "vtp";  // vtp | xyz
  std::size_t every = 1;
  bool quiet = false;
};
int export_snapshots(const ExportOptions& options);

// Each subcommand registers itself on the app; when it is the one given, its
// callback runs it and stores the exit status.
void add_run_command(CLI::App& app, int& exit_status);
void add_bench_command(CLI::App& app, int& exit_status);
void add_validate_command(CLI::App& app, int& exit_status);
void add_campaign_command(CLI::App& app, int& exit_status);
void add_info_command(CLI::App& app, int& exit_status);
void add_render_command(CLI::App& app, int& exit_status);   // GRANMIX_WITH_VIEWER
void add_figures_command(CLI::App& app, int& exit_status);  // GRANMIX_WITH_VIEWER
void add_export_command(CLI::App& app, int& exit_status);   // GRANMIX_WITH_VIEWER

}  // namespace granmix::cli
