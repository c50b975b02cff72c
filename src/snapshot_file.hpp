// Particle snapshots of a run's file (/particles/all, docs/file-format.md),
// read one frame at a time: io::read_run loads every frame at once, which
// for 5 x 10^5 particles is 28 MB a frame. Used by `granmix render` and
// `granmix export`.
#pragma once

#include <array>
#include <cstdint>
#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "granmix/simulation.hpp"
#include "granmix/spec.hpp"

namespace granmix::cli {

// A frame that reads but cannot be a run's state: a species index beyond the
// run's species, a position or velocity that is not finite. Bad input (exit
// status 2), not a failure of the program.
class BadSnapshot : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class SnapshotFile {
 public:
  // Opens the file and reads the frame times, the box and the run's spec
  // (from its config text). Throws io::OutputError when the file cannot be
  // read, has no snapshots (the message says how to get them) or frame times
  // that do not increase.
  explicit SnapshotFile(const std::filesystem::path& file);
  ~SnapshotFile();
  SnapshotFile(const SnapshotFile&) = delete;
  SnapshotFile& operator=(const SnapshotFile&) = delete;

  std::size_t frames() const { return times_.size(); }
  std::size_t particles() const { return particles_; }
  const std::vector<double>& times() const { return times_; }
  // Each frame's H5MD step: the events run before it (layout 1: the frame's index).
  const std::vector<std::int64_t>& steps() const { return steps_; }
  const std::array<double, 3>& box() const { return box_; }
  // "periodic" or "none" per axis (the H5MD box boundary attribute).
  const std::array<bool, 3>& periodic() const { return periodic_; }
  const Spec& spec() const { return spec_; }
  // Whether the frames carry angular velocities (rough spheres).
  bool rough() const { return rough_; }

  // Frame k (0 <= k < frames()), with angular velocities when rough(). Throws BadSnapshot when its datasets are
  // missing or misshapen or its contents impossible (a species beyond the
  // run's, a number that is not finite, a particle outside the box).
  Snapshot read(std::size_t k) const;

 private:
  void open_contents(long long file);  // reads the frame times, box and particle count
  void check_contents(const Snapshot& s, std::size_t k) const;  // throws BadSnapshot
  bool inside_box(double x, int axis) const;
  std::filesystem::path path_;
  long long file_ = -1;  // hid_t
  std::vector<double> times_;
  std::vector<std::int64_t> steps_;
  bool rough_ = false;
  std::size_t particles_ = 0;
  std::array<double, 3> box_{};
  std::array<bool, 3> periodic_{true, true, false};
  bool species_per_frame_ = true;      // layout 1 files
  std::vector<std::uint8_t> species_;  // layout 2: each particle's species
  Spec spec_;
};

}  // namespace granmix::cli
