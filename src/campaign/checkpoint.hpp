// Checkpoints of a run in progress (DIR/runs/<label>/replica-<i>.ckpt), so
// that a long run killed or preempted continues where it was, bit for bit,
// instead of starting again.
//
// File format (native byte order and layout: a checkpoint resumes a run on
// the same kind of machine with the same granmix build, it is no archive):
//   magic "GRANMIX-CKPT-1\n" (15 bytes)
//   u64 length, bytes      the run's canonical config (plan.hpp canonical_config)
//   f64                    wall seconds spent on the run so far
//   f64                    tau at the checkpoint
//   u64 length, bytes      the engine's state, Simulation::checkpoint()
//                          (continued with Simulation::restore)
//   u64                    FNV-1a 64 of everything above
// Written atomically (io::AtomicFile: temporary file, fsync, rename), so a
// kill while writing leaves the previous checkpoint intact.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace granmix::campaign {

class CheckpointError : public std::runtime_error {
 public:
  explicit CheckpointError(const std::string& what) : std::runtime_error(what) {}
};

struct Checkpoint {
  std::string config;  // canonical_config of the run's spec
  double wall_seconds = 0.0;
  double tau = 0.0;
  std::vector<std::uint8_t> engine;
};

// Throws io::OutputError when the file cannot be written (nothing is left at
// `file` then but what was there before).
void write_checkpoint(const std::filesystem::path& file, const Checkpoint& c);
// Throws CheckpointError for a missing, truncated or corrupt file.
Checkpoint read_checkpoint(const std::filesystem::path& file);

}  // namespace granmix::campaign
