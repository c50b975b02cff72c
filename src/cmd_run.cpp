// `granmix run`: load and check the config, simulate with a progress display,
// write the HDF5 file atomically, print a one-screen summary (run_summary.cpp).
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "campaign/job.hpp"
#include "cli/memory_check.hpp"
#include "cli/progress.hpp"
#include "cli/run_one.hpp"
#include "cli_checks.hpp"
#include "commands.hpp"
#include "granmix/simulation.hpp"
#include "io/atomic_file.hpp"
#include "io/config.hpp"
#include "io/h5_writer.hpp"
#include "render_common.hpp"
#include "run_summary.hpp"

namespace granmix::cli {
namespace {

// Advance in batches of events, not of simulated time, so the progress line
// and Ctrl-C stay responsive even when the simulated time crawls.
bool simulate(Simulation& sim, bool quiet, campaign::CheckpointWriter& checkpoints) {
  const RunSpec& run = sim.spec().run;
  Progress progress(quiet, -run.relax_time, run.time);
  progress.resumed_at(sim.tau(), sim.counters().pair_collisions);
  bool reported = false;
  WallStallWatch stall(sim.counters());
  const bool done = run_to_end(
      sim, [] { return !interrupted(); },
      [&] {
        if (const std::string note = stall.check(sim); !note.empty()) {
          progress.finish();
          std::fprintf(stderr, "granmix run: note: %s\n", note.c_str());
        }
        progress.update(phase_name(sim.phase()), sim.tau(), sim.counters().pair_collisions);
        checkpoints.tick(sim);
        if (!reported && !checkpoints.error().empty()) {
          progress.finish();
          std::fprintf(stderr, "granmix run: %s (the run goes on)\n", checkpoints.error().c_str());
          reported = true;
        }
      });
  progress.finish();
  return done;
}

// A fraction too small for N rounds to no particle: allowed (a single
// particle of a binary config is the bouncing-ball problem), but said.
void note_empty_species(const SystemSpec& sys) {
  const std::vector<std::size_t> counts = species_counts(sys);
  for (std::size_t a = 0; a < counts.size(); ++a) {
    if (counts[a] == 0)
      std::fprintf(stderr, "granmix run: note: species %s gets no particles (fraction %s of %zu)\n",
                   sys.species[a].name.c_str(), shortest_text(sys.species[a].fraction).c_str(), sys.particles);
  }
}

// Where `granmix run -o OUT` keeps its checkpoint: OUT.ckpt beside OUT.
std::filesystem::path run_checkpoint_path(const std::string& output) { return output + ".ckpt"; }

// An earlier run of the same output killed with SIGKILL (out of memory, a
// batch system's hard limit) left OUT.partial-<pid> and OUT.ckpt.partial-<pid>,
// which nothing reads (a restart continues from OUT.ckpt): remove them.
void remove_files_of_killed_runs(const std::string& output) {
  for (const std::filesystem::path& file : {std::filesystem::path(output), run_checkpoint_path(output)})
    for (const std::filesystem::path& stale : io::remove_stale_temporaries(file))
      std::fprintf(stderr, "granmix run: note: removed %s, left by a run that was killed\n", stale.string().c_str());
}
}  // namespace

int run(const RunOptions& options) {
  io::Config config;
  const auto load = [&] {
    config = io::load_config(options.config, options.overrides);
    if (const std::string problem = memory_problem(config.spec, 1); !problem.empty()) throw SpecError(problem);
    io::check_output_writable(options.output);
    std::error_code ec;  // false when the output does not exist yet
    if (std::filesystem::equivalent(options.config, options.output, ec))
      throw io::OutputError("cannot write output '" + options.output + "': it is the config file itself");
    io::check_output_writable(run_checkpoint_path(options.output));  // e.g. not a directory
  };
  if (const int status = check_input(load); status != kExitOk) return status;
  note_empty_species(config.spec.system);
  remove_files_of_killed_runs(options.output);
  stop_on_interrupt();
  try {
    const auto started = std::chrono::steady_clock::now();
    const std::filesystem::path checkpoint = run_checkpoint_path(options.output);
    campaign::RunStart start;
    Simulation sim = campaign::start_run(config.spec, checkpoint, start);
    if (!start.note.empty()) std::fprintf(stderr, "granmix run: %s\n", start.note.c_str());
    if (!sim.start_note().empty()) std::fprintf(stderr, "granmix run: note: %s\n", sim.start_note().c_str());
    if (start.resumed)
      std::fprintf(stderr, "granmix run: resumed from %s at tau = %s\n", checkpoint.string().c_str(),
                   num(start.tau, "%.6g").c_str());
    campaign::CheckpointWriter checkpoints(checkpoint, config.spec, options.checkpoint_every, start.wall_before,
                                           started);
    if (!simulate(sim, options.quiet, checkpoints)) {
      std::string message = "interrupted at tau = " + num(sim.tau(), "%.6g") + "; no output written";
      message += checkpoints.save(sim)
                     ? "; " + checkpoint.string() + " keeps the progress: the same command continues from there"
                     : "; " + checkpoints.error();
      print_error(message);
      return kExitInterrupted;
    }
    const io::RunOutput out = io::make_run_output(sim, config.resolved_toml, checkpoints.wall_seconds());
    io::write_run(options.output, out);
    std::error_code ec;
    if (std::filesystem::is_regular_file(checkpoint, ec)) std::filesystem::remove(checkpoint, ec);
    print_run_summary(out, options.output);
  } catch (const SpecError& e) {
    print_error(e.what());
    return kExitBadInput;
  } catch (const io::OutputError& e) {
    print_error(e.what());
    return kExitFailure;
  }
  return kExitOk;
}

void add_run_command(CLI::App& app, int& exit_status) {
  auto options = std::make_shared<RunOptions>();
  auto* cmd = app.add_subcommand("run", "Simulate one run from a TOML config and write an HDF5 file");
  cmd->add_option("config", options->config, "TOML config file (see assets/quick.toml)")->required();
  cmd->add_option("-o,--output", options->output, "HDF5 output file")->required();
  cmd->add_option("--set", options->overrides, "Override a config value: section.key=value (repeatable)");
  cmd->add_flag("-q,--quiet", options->quiet, "No progress display");
  cmd->add_option("--checkpoint-every", options->checkpoint_every,
                  "Seconds of wall time between checkpoints in OUTPUT.ckpt (0: only when interrupted); "
                  "the same command continues from a checkpoint of the same config")
      ->check(non_negative_number())
      ->default_val(600);
  cmd->callback([options, &exit_status] { exit_status = run(*options); });
}

}  // namespace granmix::cli
