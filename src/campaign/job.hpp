// One run of a campaign: simulate its config to its run file, with
// checkpoints every so often, continuing from a checkpoint when one is there.
// Single-threaded; several runs may execute at once in different threads
// (they share nothing).
#pragma once

#include <atomic>
#include <chrono>
#include <filesystem>
#include <cmath>
#include <functional>
#include <string>

#include "campaign/plan.hpp"
#include "granmix/simulation.hpp"

namespace granmix::campaign {

struct RunResult {
  enum class Status { done, failed, interrupted };
  Status status = Status::failed;
  double wall_seconds = 0.0;  // all the time spent on the run, before a checkpoint included
  double collisions_per_second = 0.0;
  bool resumed = false;  // continued from a checkpoint
  double resumed_at_tau = NAN;
  double stopped_at_tau = NAN;      // interrupted runs
  bool checkpoint_saved = false;    // interrupted runs: a checkpoint holds their progress
  std::string message;              // why it failed; warnings (a checkpoint ignored, ...)
};

struct JobOptions {
  // Seconds of wall time between checkpoints; 0 or less: none (but one is
  // still written when the run is interrupted).
  double checkpoint_every = 600.0;
  // Set (by a signal handler) to stop: the run writes a checkpoint and
  // returns Status::interrupted.
  const std::atomic<bool>* stop = nullptr;
};

// Runs `run` to its file (io::write_run, atomic) and removes its checkpoint.
// `progress` (may be empty) gets the fraction done, 0..1, after every batch
// of events. Never throws: failures come back as Status::failed.
RunResult execute_run(const RunPlan& run, const JobOptions& options,
                      const std::function<void(double fraction)>& progress);

// The fraction of a run's simulated time (relaxation + inelastic phase) done.
double run_fraction(const Simulation& sim);

// The parts of a checkpointed run, shared with `granmix run`.

// How a run started: from a checkpoint (at tau, with the wall seconds it
// had already spent) or from the beginning; `note` says why a checkpoint
// that was there went unused (another config, damaged).
struct RunStart {
  bool resumed = false;
  double tau = NAN;
  double wall_before = 0.0;
  std::string note;
};

// The simulation of `spec`: continued bit for bit from `checkpoint` when the
// file holds a run of this same spec, else from the start (a checkpoint there
// of another spec is then replaced by the run's own).
Simulation start_run(const Spec& spec, const std::filesystem::path& checkpoint, RunStart& start);

// Writes a run's checkpoint now and then: tick() after every batch of
// events writes one when `every` seconds of wall time have passed since the
// last (never for every <= 0); save() writes one at once (an interrupt).
// A failed write is reported once (error()) and the run goes on.
class CheckpointWriter {
 public:
  // `started`: when this process began on the run (before building or
  // restoring the simulation); `wall_before`: what the checkpoint had spent.
  CheckpointWriter(std::filesystem::path file, const Spec& spec, double every, double wall_before,
                   std::chrono::steady_clock::time_point started);
  void tick(const Simulation& sim);  // when a write fails, error() says why from then on
  bool save(const Simulation& sim);  // false when it could not be written
  double wall_seconds() const;       // all the wall time of the run, before a checkpoint included
  const std::string& error() const { return error_; }

 private:
  std::filesystem::path file_;
  std::string config_;
  double every_;
  double wall_before_;
  std::chrono::steady_clock::time_point started_, last_save_;
  std::string error_;
};

}  // namespace granmix::campaign
