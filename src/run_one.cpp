#include "run_one.hpp"

namespace granmix::cli {

bool run_to_end(Simulation& sim, const std::function<bool()>& keep_going,
                const std::function<void()>& after_batch) {
  while (!sim.finished()) {
    if (!keep_going()) return false;
    sim.advance_events(kEventBatch);
    after_batch();
  }
  return true;
}

io::RunOutput make_run_output(const Simulation& sim, const std::string& config_text, double wall_seconds) {
  io::RunOutput out;
  out.config_text = config_text;
  out.spec = sim.spec();
  out.samples = sim.samples();
  out.vacf = sim.vacf();
  out.profiles = sim.height_profiles();
  out.snapshots = sim.stored_snapshots();
  out.parameter_log = sim.parameter_log();
  out.box = sim.box();
  out.counters = sim.counters();
  out.wall_seconds = wall_seconds;
  out.collisions_per_second = static_cast<double>(out.counters.pair_collisions) / out.wall_seconds;
  return out;
}

}  // namespace granmix::cli
