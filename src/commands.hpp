// The subcommands of the `granmix` program. Each returns the process exit
// status: 0 success, 1 a failure while running, 2 bad input (config, options
// or output path), 130 interrupted.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace granmix::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitInterrupted = 130;

struct RunOptions {
  std::string config;
  std::string output;
  std::vector<std::string> overrides;
  bool quiet = false;
};
int run(const RunOptions& options);

struct BenchOptions {
  std::vector<std::size_t> particles{100000, 500000};
  double events_per_particle = 20.0;
  double restitution = 0.9;
  double cell_size = 0.0;  // 0: the engine's default
};
int bench(const BenchOptions& options);

// Each subcommand registers itself on the app; when it is the one given, its
// callback runs it and stores the exit status.
void add_run_command(CLI::App& app, int& exit_status);
void add_bench_command(CLI::App& app, int& exit_status);

// Prints "granmix: error: <message>" to stderr.
void print_error(const std::string& message);

}  // namespace granmix::cli
