// Simulating one config, shared by `granmix run` and `granmix campaign`:
// advancing a Simulation to its end in event batches, and collecting what
// write_run writes from it.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "granmix/simulation.hpp"
#include "io/h5_writer.hpp"

namespace granmix::cli {

// Events per batch: small enough that a progress display and Ctrl-C stay
// responsive when the simulated time crawls, large enough to cost nothing.
inline constexpr std::uint64_t kEventBatch = 200000;

// Advances `sim` in batches of kEventBatch events (not of simulated time)
// until it is finished. Before each batch `keep_going()` is asked (false:
// stop now); after each, `after_batch()` is called. Returns true when the
// run finished, false when it was stopped.
bool run_to_end(Simulation& sim, const std::function<bool()>& keep_going,
                const std::function<void()>& after_batch);

// Everything write_run writes, taken from `sim` (normally finished).
// `config_text` is the resolved TOML (io::Config::resolved_toml);
// `wall_seconds` the time spent simulating (collisions/s follows from it).
io::RunOutput make_run_output(const Simulation& sim, const std::string& config_text, double wall_seconds);

}  // namespace granmix::cli
