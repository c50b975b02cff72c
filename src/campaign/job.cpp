#include "campaign/job.hpp"

#include <algorithm>
#include <chrono>
#include <optional>
#include <system_error>

#include "campaign/checkpoint.hpp"
#include "io/h5_writer.hpp"
#include "cli/run_one.hpp"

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

}  // namespace

Simulation start_run(const Spec& spec, const fs::path& checkpoint, RunStart& start) {
  std::error_code ec;
  if (fs::exists(checkpoint, ec)) {
    try {
      if (!fs::is_regular_file(checkpoint, ec)) throw CheckpointError("not a regular file");
      Checkpoint c = read_checkpoint(checkpoint);
      if (c.config != canonical_config(spec)) throw CheckpointError("it was written for a different config");
      Simulation sim = Simulation::restore(spec, c.engine);  // SpecError when damaged or foreign
      start.resumed = true;
      start.tau = sim.tau();
      start.wall_before = c.wall_seconds;
      return sim;
    } catch (const std::exception& e) {
      start.note = "ignored checkpoint " + checkpoint.filename().string() + " (" + e.what() +
                   "); starting from the beginning, and the run's own checkpoints will replace it";
    }
  }
  return Simulation(spec);
}

CheckpointWriter::CheckpointWriter(fs::path file, const Spec& spec, double every, double wall_before,
                                   Clock::time_point started)
    : file_(std::move(file)),
      config_(canonical_config(spec)),
      every_(every),
      wall_before_(wall_before),
      started_(started),
      last_save_(Clock::now()) {}

double CheckpointWriter::wall_seconds() const {
  return wall_before_ + std::chrono::duration<double>(Clock::now() - started_).count();
}

void CheckpointWriter::tick(const Simulation& sim) {
  if (every_ <= 0 || !error_.empty() || sim.finished()) return;
  if (std::chrono::duration<double>(Clock::now() - last_save_).count() < every_) return;
  save(sim);
  last_save_ = Clock::now();
}

bool CheckpointWriter::save(const Simulation& sim) {
  try {
    Checkpoint c;
    c.config = config_;
    c.wall_seconds = wall_seconds();
    c.tau = sim.tau();
    c.engine = sim.checkpoint();
    write_checkpoint(file_, c);
    return true;
  } catch (const std::exception& e) {
    if (error_.empty()) error_ = std::string("could not write a checkpoint: ") + e.what();
    return false;
  }
}

RunResult execute_run(const RunPlan& run, const JobOptions& options,
                      const std::function<void(double)>& progress) {
  RunResult result;
  const auto started = Clock::now();
  std::optional<CheckpointWriter> checkpoints;
  try {
    RunStart start;
    std::optional<Simulation> sim_holder;
    sim_holder.emplace(start_run(run.config.spec, run.checkpoint, start));
    Simulation& sim = *sim_holder;
    result.resumed = start.resumed;
    result.resumed_at_tau = start.tau;
    if (!start.note.empty()) add_message(result, start.note);
    if (!sim.start_note().empty()) add_message(result, sim.start_note());
    checkpoints.emplace(run.checkpoint, run.config.spec, options.checkpoint_every, start.wall_before, started);
    if (progress) progress(run_fraction(sim));
    cli::WallStallWatch stall(sim.counters());
    const bool finished = cli::run_to_end(
        sim, [&] { return !(options.stop && options.stop->load()); },
        [&] {
          if (const std::string note = stall.check(sim); !note.empty()) add_message(result, note);
          if (progress) progress(run_fraction(sim));
          checkpoints->tick(sim);
        });
    if (!finished) {
      result.status = RunResult::Status::interrupted;
      result.stopped_at_tau = sim.tau();
      result.wall_seconds = checkpoints->wall_seconds();
      result.checkpoint_saved = checkpoints->save(sim);
    }
    if (!checkpoints->error().empty()) add_message(result, checkpoints->error());
    if (!finished) return result;
    result.wall_seconds = checkpoints->wall_seconds();
    const io::RunOutput out = io::make_run_output(sim, run.config.resolved_toml, result.wall_seconds);
    sim_holder.reset();  // free the engine's memory before writing
    io::write_run(run.file, out);
    result.collisions_per_second = out.collisions_per_second;
    std::error_code ec;
    fs::remove(run.checkpoint, ec);
    result.status = RunResult::Status::done;
  } catch (const std::exception& e) {
    result.status = RunResult::Status::failed;
    result.wall_seconds = checkpoints ? checkpoints->wall_seconds()
                                      : std::chrono::duration<double>(Clock::now() - started).count();
    add_message(result, e.what());
  }
  return result;
}

}  // namespace granmix::campaign
