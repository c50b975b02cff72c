#include "campaign/job.hpp"

#include <algorithm>
#include <chrono>
#include <optional>
#include <system_error>

#include "campaign/checkpoint.hpp"
#include "io/h5_writer.hpp"
#include "run_one.hpp"

namespace granmix::campaign {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double run_fraction(const Simulation& sim) {
  const RunSpec& r = sim.spec().run;
  const double total = r.relax_time + r.time;
  if (total <= 0) return 1.0;
  return std::clamp((sim.tau() + r.relax_time) / total, 0.0, 1.0);
}

namespace {

void add_message(RunResult& r, const std::string& m) {
  if (!r.message.empty()) r.message += "; ";
  r.message += m;
}

// The simulation to run: from the checkpoint when there is a usable one.
Simulation start(const RunPlan& run, RunResult& result, double& wall_before) {
  std::error_code ec;
  if (fs::exists(run.checkpoint, ec)) {
    try {
      Checkpoint c = read_checkpoint(run.checkpoint);
      if (c.config != canonical_config(run.config.spec)) throw CheckpointError("it was written for a different config");
      Simulation sim = Simulation::restore(run.config.spec, c.engine);  // SpecError when damaged or foreign
      result.resumed = true;
      result.resumed_at_tau = sim.tau();
      wall_before = c.wall_seconds;
      return sim;
    } catch (const std::exception& e) {
      add_message(result, "ignored checkpoint " + run.checkpoint.filename().string() + " (" + e.what() +
                              "); started again");
    }
  }
  return Simulation(run.config.spec);
}

}  // namespace

RunResult execute_run(const RunPlan& run, const JobOptions& options,
                      const std::function<void(double)>& progress) {
  RunResult result;
  const auto started = Clock::now();
  double wall_before = 0.0;
  auto wall = [&] { return wall_before + std::chrono::duration<double>(Clock::now() - started).count(); };
  try {
    std::optional<Simulation> sim_holder;
    sim_holder.emplace(start(run, result, wall_before));
    Simulation& sim = *sim_holder;
    auto save = [&] {
      Checkpoint c;
      c.config = canonical_config(run.config.spec);
      c.wall_seconds = wall();
      c.tau = sim.tau();
      c.engine = sim.checkpoint();
      write_checkpoint(run.checkpoint, c);
    };
    auto last_save = Clock::now();
    bool save_failed = false;
    if (progress) progress(run_fraction(sim));
    const bool finished = cli::run_to_end(
        sim, [&] { return !(options.stop && options.stop->load()); },
        [&] {
          if (progress) progress(run_fraction(sim));
          if (options.checkpoint_every <= 0 || save_failed || sim.finished()) return;
          if (std::chrono::duration<double>(Clock::now() - last_save).count() < options.checkpoint_every) return;
          try {
            save();
          } catch (const std::exception& e) {
            save_failed = true;  // keep running; say so once
            add_message(result, std::string("could not write a checkpoint: ") + e.what());
          }
          last_save = Clock::now();
        });
    if (!finished) {
      result.status = RunResult::Status::interrupted;
      result.stopped_at_tau = sim.tau();
      result.wall_seconds = wall();
      try {
        save();
        result.checkpoint_saved = true;
      } catch (const std::exception& e) {
        add_message(result, std::string("could not write a checkpoint: ") + e.what());
      }
      return result;
    }
    result.wall_seconds = wall();
    const io::RunOutput out = cli::make_run_output(sim, run.config.resolved_toml, result.wall_seconds);
    sim_holder.reset();  // free the engine's memory before writing
    io::write_run(run.file, out);
    result.collisions_per_second = out.collisions_per_second;
    std::error_code ec;
    fs::remove(run.checkpoint, ec);
    result.status = RunResult::Status::done;
  } catch (const std::exception& e) {
    result.status = RunResult::Status::failed;
    result.wall_seconds = wall();
    add_message(result, e.what());
  }
  return result;
}

}  // namespace granmix::campaign
