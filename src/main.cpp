// granmix: event-driven molecular dynamics of vibrated granular mixtures.
//   granmix run CONFIG -o OUT.h5 [--set section.key=value ...] [--quiet]
//   granmix bench [--particles 100000,500000]
#include <CLI/CLI.hpp>

#include <iostream>

#include "commands.hpp"

namespace {

void add_run(CLI::App& app, granmix::cli::RunOptions& o) {
  auto* run = app.add_subcommand("run", "Simulate one run from a TOML config and write an HDF5 file");
  run->add_option("config", o.config, "TOML config file (see assets/quick.toml)")->required();
  run->add_option("-o,--output", o.output, "HDF5 output file")->required();
  run->add_option("--set", o.overrides, "Override a config value: section.key=value (repeatable)");
  run->add_flag("-q,--quiet", o.quiet, "No progress display");
}

void add_bench(CLI::App& app, granmix::cli::BenchOptions& o) {
  auto* bench = app.add_subcommand(
      "bench", "Measure collisions/s at the paper's state point (binary, n = 0.02, e = 0.9, vibrated)");
  bench->add_option("--particles", o.particles, "System sizes")->delimiter(',');
  bench->add_option("--events-per-particle", o.events_per_particle, "Measured events per particle")
      ->check(CLI::PositiveNumber);
  bench->add_option("--restitution", o.restitution, "Restitution of every pair")->check(CLI::Range(1e-9, 1.0));
  bench->add_option("--cell-size", o.cell_size, "Cell edge in diameters (0: the engine's choice)")
      ->check(CLI::NonNegativeNumber);
  bench->add_option("--queue", o.queue, "Event queue implementation");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"granmix: event-driven MD of vibrated granular mixtures"};
  app.require_subcommand(1);
  granmix::cli::RunOptions run;
  granmix::cli::BenchOptions bench;
  add_run(app, run);
  add_bench(app, bench);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    granmix::cli::print_error(e.what());
    std::cerr << "run 'granmix --help' for usage\n";
    return granmix::cli::kExitBadInput;
  }
  if (app.got_subcommand("run")) return granmix::cli::run(run);
  return granmix::cli::bench(bench);
}
