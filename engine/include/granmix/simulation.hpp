// The engine's one entry point. A Simulation owns the mutable state of one
// run described by a Spec that stays as it was given. A caller (the `granmix
// run` program, the viewer's worker thread, a test) advances it in batches,
// may steer the restitution or plate between batches (RunParameters), and
// reads snapshots and observables.
// Single-threaded and deterministic: the same Spec gives the same trajectory,
// bit for bit.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "granmix/observables.hpp"
#include "granmix/parameters.hpp"
#include "granmix/spec.hpp"

namespace granmix {

// Thrown by the Simulation constructor for a spec that validate() rejects or
// that cannot be set up (particles that cannot be placed).
class SpecError : public std::runtime_error {
 public:
  explicit SpecError(const std::string& what) : std::runtime_error(what) {}
};

enum class Phase { relaxation, inelastic, finished };

// "relaxation", "inelastic" or "finished", for progress lines and captions.
inline const char* phase_name(Phase phase) {
  switch (phase) {
    case Phase::relaxation: return "relaxation";
    case Phase::inelastic: return "inelastic";
    case Phase::finished: return "finished";
  }
  return "";
}

// Positions and velocities of every particle brought to one common time.
struct Snapshot {
  double tau = 0.0;
  std::uint64_t events = 0;             // events run before this state (Counters::events): its step
  Phase phase = Phase::relaxation;
  std::array<double, 3> box{};          // Lx, Ly, Lz
  std::vector<double> position;         // [i * 3 + d]
  std::vector<double> velocity;         // [i * 3 + d]
  std::vector<double> angular_velocity; // [i * 3 + d]; empty unless the spheres are rough
  std::vector<std::uint8_t> species;    // [i]
  double plate_height = 0.0;
  double plate_velocity = 0.0;
};

class Driver;  // internal: the engine, the sampler and the run protocol

class Simulation {
 public:
  explicit Simulation(const Spec& spec);
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  // The spec the run was started with (steering never changes it).
  const Spec& spec() const;
  // The steerable values in force now; with_parameters(spec(), parameters())
  // is the spec with them written in.
  const RunParameters& parameters() const;

  // Time since the start of the inelastic phase (negative while relaxing).
  double tau() const;
  Phase phase() const;
  bool finished() const { return phase() == Phase::finished; }

  // Run events until tau reaches `tau_target` (clamped to the end of the run).
  void advance_to(double tau_target);
  // Run at most `event_budget` events, never past the end of the run. Returns
  // the number of events run.
  std::uint64_t advance_events(std::uint64_t event_budget);
  // Both bounds: run until tau reaches `tau_target` (clamped to the end of the
  // run) or `event_budget` events have run, whichever comes first; never past
  // the target. Returns the number of events run.
  std::uint64_t advance(double tau_target, std::uint64_t event_budget);

  // Checkpoints: the complete state as bytes, and a Simulation that goes on
  // from it bit for bit as the original would have. `spec` must be the spec
  // the run was started with (steered values are restored from the
  // checkpoint). restore() throws SpecError for a damaged or foreign
  // checkpoint. The bytes are for the same build on the same kind of machine.
  std::vector<std::uint8_t> checkpoint() const;
  static Simulation restore(const Spec& spec, const std::vector<std::uint8_t>& checkpoint);

  // Steering between batches (the viewer). Recorded in the parameter log.
  void set_restitution(const std::vector<double>& matrix);
  // The tangential restitution matrix of pair collisions (S x S, entries in
  // [-1, 1]). Smooth spheres made rough this way start without spin.
  void set_tangential_restitution(const std::vector<double>& matrix);
  void set_plate(double amplitude, double frequency);
  // The largest amplitude set_plate accepts: the room kept below z = 0 for a
  // moving plate; infinite for the velocity-kick plane, which never moves.
  double max_plate_amplitude() const;
  struct ParameterChange {
    double tau;
    std::string what;
  };
  const std::vector<ParameterChange>& parameter_log() const;

  Snapshot snapshot() const;
  // The same into `out`, reusing its storage (a caller that copies the
  // particles often allocates nothing after the first).
  void snapshot(Snapshot& out) const;
  const Counters& counters() const;
  // The samples so far (the one under way on the sampler's thread waited
  // for). The reference holds until the run advances: the next sample
  // appends to the vector on that thread, so read it again after advancing.
  const std::vector<Sample>& samples() const;
  const std::vector<Snapshot>& stored_snapshots() const;
  HeightProfiles height_profiles() const;
  VacfResult vacf() const;
  // The VACF values that samples first_sample, first_sample + 1, ... (of
  // samples()) changed, each as it stands now, ordered by waiting time and
  // lag. A display that follows the run asks with the number of samples it
  // has seen and updates those values: the work is in proportion to the new
  // samples, where vacf() is in proportion to the configured run.
  std::vector<VacfPoint> vacf_changes(std::size_t first_sample) const;

  // Total translational kinetic energy now (all species).
  double kinetic_energy() const;
  // Total rotational kinetic energy now (0 for smooth spheres).
  double rotational_energy() const;
  // Whether the particles carry angular velocities (rough spheres).
  bool rotating() const;
  // Grains riding the plate now.
  std::size_t riding() const;
  // How the initial placement departs from the protocol's (docs/model.md, the
  // run protocol), for the run to print; empty when it does not, and for a
  // run restored from a checkpoint.
  const std::string& start_note() const;
  // Smallest centre distance minus contact distance over all pairs that share
  // a cell neighbourhood (negative means overlap). For tests.
  double min_gap() const;
  // Smallest gap between a particle and the plate (negative: below it).
  double min_plate_gap() const;
  // Bytes held by the engine's particle and event data.
  std::size_t memory_bytes() const;
  // Box edges Lx, Ly, Lz.
  std::array<double, 3> box() const;
  // Edge of one cell of the neighbour grid.
  std::array<double, 3> cell_size() const;

 private:
  explicit Simulation(std::unique_ptr<Driver> driver);
  std::unique_ptr<Driver> driver_;
};

}  // namespace granmix
