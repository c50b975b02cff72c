// Running a spec to its end. See run_one.hpp.
#include "cli/run_one.hpp"

#include <cstdio>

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

std::string WallStallWatch::check(const Simulation& sim) {
  const Counters& now = sim.counters();
  const std::uint64_t events = now.events - window_start_.events;
  if (said_ || events < kWindow) return {};
  const std::uint64_t elastic = now.tc_wall_activations - window_start_.tc_wall_activations;
  const std::uint64_t reversals = now.kick_reversals - window_start_.kick_reversals;
  window_start_ = now;
  if (2 * (elastic + reversals) <= events) return {};
  said_ = true;
  char text[640];
  if (elastic >= reversals) {
    std::snprintf(text, sizeof text,
                  "%.0f%% of the last %.3g events were wall contacts made elastic by the TC model: particles "
                  "are resting on the plate and the run crawls, some 1/tc = %.3g bounces per such particle per unit "
                  "time. With no grain carried by the plate (base.rest_speed = 0, the default without gravity), a "
                  "very inelastic wall does this; base.rest_speed > 0 lets the moving plate carry them, and a larger "
                  "collisions.tc shortens it (docs/model.md)",
                  100.0 * static_cast<double>(elastic) / static_cast<double>(events), static_cast<double>(events),
                  1.0 / sim.spec().system.tc);
  } else {
    std::snprintf(text, sizeof text,
                  "%.0f%% of the last %.3g events were velocity-kick contacts that would have sent a particle "
                  "into the plate (reversed instead): particles are resting on the plate and the run crawls. A plate "
                  "acceleration A omega^2 below the gravity, or a very inelastic wall, does this; the moving plate "
                  "(base.model = \"moving\") carries such grains (docs/model.md)",
                  100.0 * static_cast<double>(reversals) / static_cast<double>(events), static_cast<double>(events));
  }
  return text;
}

}  // namespace granmix::cli
