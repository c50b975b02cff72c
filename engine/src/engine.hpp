// The event-driven core: particles in free flight between instantaneous
// events, one earliest event per particle in the queue.
//
// Event kinds: a pair collision, a cell crossing (the neighbour grid), a
// plate or lid contact, and a "recheck" (the plate search asking to be
// resumed). Each particle carries its own clock: its position is stored at
// the time it was last touched and brought forward only when needed.
// A collision counter per particle marks its velocity changes; an event that
// names a partner whose counter moved on is stale and discarded when popped
// (lazy invalidation, as in Lubachevsky, J. Comput. Phys. 94, 255 (1991)).
//
// The loop (run_until) reads as its stages: take the earliest event, drop it
// if stale, bring the particles involved to the event time, apply the rule,
// schedule their next events.
//
// Each rule has one home, which this file only calls: the motion between
// events and the times to contact in motion.hpp (free_flight, rise_time,
// fall_time, pair_contact_time), the velocity changes in collision_rules.hpp,
// both plate models in plate.hpp, the fixed tables in the const Model and the
// steerable values (restitution, plate) in RunParameters.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "cell_grid.hpp"
#include "collision_rules.hpp"
#include "event_queue.hpp"
#include "granmix/observables.hpp"
#include "granmix/parameters.hpp"
#include "model.hpp"
#include "motion.hpp"
#include "plate.hpp"
#include "serialize.hpp"

namespace granmix {

// Hot per-particle data: what a pair test reads, in one 64-byte cache line.
struct alignas(64) Kinematics {
  double r[3];             // position at the particle's own time t
  double t;                // the particle's clock
  double v[3];             // velocity at time t
  std::uint32_t counter;   // incremented at every velocity change
  Cell cell;               // packed coordinates in the cell grid
};
static_assert(sizeof(Kinematics) == 64);

// takeoff: a grain riding the plate leaves it (the plate decelerates faster
// than gravity).
enum class EventKind : std::uint8_t { none, pair, cross, plate, lid, recheck, takeoff };

// The best pair collision found so far for a particle. A particle named as
// its own partner is a recheck: no collision before `time`, look again then
// (the search with a grain riding the plate may stop short, as the plate's).
struct PairCandidate {
  double time = motion::kNever;  // absolute
  std::uint32_t partner = 0;
  std::uint32_t partner_counter = 0;
};

// What a particle will do next travels with its queue entry as a one-byte
// tag: the kind, and for a crossing the face (axis * 2 + (direction > 0)).
// The popped entry then says what to do without a further memory access.
namespace event_tag {
inline std::uint8_t make(EventKind kind, int face) {
  return static_cast<std::uint8_t>(static_cast<int>(kind) | face << 3);
}
inline EventKind kind(std::uint8_t tag) { return static_cast<EventKind>(tag & 7); }
inline int face(std::uint8_t tag) { return tag >> 3; }
}  // namespace event_tag

struct InitialState {
  std::vector<double> position;  // [i * 3 + d]
  std::vector<double> velocity;
  std::vector<double> angular_velocity;  // [i * 3 + d]; empty: the spheres do not spin
  std::vector<std::uint8_t> species;
  // How the placement departs from the one the protocol asks for, for the
  // run to print (empty: it does not): under gravity, a bed too dense for
  // the barometric heights at the initial temperature.
  std::string note;
};

// The restitution coefficients of one contact: normal e and tangential beta.
struct Restitution {
  double e;
  double beta;
};

// Checkpoint transfer of the counters (ArchiveWriter or ArchiveReader).
template <class Archive>
void transfer(Archive& a, Counters& c);

class Engine {
 public:
  Engine(const Model& model, const RunParameters& parameters, const InitialState& init);
  // The exact state, for checkpoints: load() on an engine built from the same
  // model continues bit for bit where save() was called (parameters included).
  Engine(const Model& model, ArchiveReader& in);
  void save(ArchiveWriter& out) const;
  void load(ArchiveReader& in);

  // Process events with time <= t_stop, at most `budget` of them. When the
  // budget is not exhausted the clock ends at t_stop. Returns events run.
  std::uint64_t run_until(double t_stop, std::uint64_t budget = std::numeric_limits<std::uint64_t>::max());

  // Relaxation: every contact elastic and the plate at rest at z = 0.
  void set_elastic_phase(bool elastic);
  // The plate moves as A sin(omega (t - t0)) from now on (A = 0: at rest).
  void set_plate_motion(const motion::PlateMotion& plate);
  // The steered values the collision rules read from now on (the plate's
  // motion changes only by set_plate_motion). A tangential restitution
  // other than -1 in a run of smooth spheres makes them rough, starting
  // from rest (no spin).
  void set_parameters(const RunParameters& parameters);
  void reschedule_all();
  // Renumber the particles in cell order, so that neighbours in space start
  // as neighbours in memory, and schedule everything anew. Done once at the
  // start: re-sorting during the run does not pay (measured in
  // docs/benchmarks.md). The particle's original index stays in id().
  void sort_by_cell();

  double now() const { return now_; }
  const Model& model() const { return model_; }
  const RunParameters& parameters() const { return parameters_; }
  const Counters& counters() const { return counters_; }
  const Plate& plate() const { return plate_; }
  std::size_t size() const { return kin_.size(); }
  std::uint8_t species(std::uint32_t i) const { return species_[i]; }
  // Whether the particles carry angular velocities (rough spheres), and
  // particle i's (constant between its collisions).
  bool rotating() const { return !spin_.empty(); }
  const double* angular_velocity(std::uint32_t i) const { return &spin_[3 * i]; }
  // The particle's index in the initial state (slots are renumbered by sorting).
  std::uint32_t id(std::uint32_t i) const { return id_[i]; }
  // O(N^2) checks for tests: smallest surface gap between any two spheres,
  // and between any sphere and the plate (negative means overlap).
  // Position (wrapped into the box) and velocity of particle i at time t >= its clock.
  void state_at(std::uint32_t i, double t, double* r, double* v) const;
  // The same, not wrapped: stays within the particle's cell.
  void state_at_unwrapped(std::uint32_t i, double t, double* r, double* v) const;
  double min_gap() const;
  double min_plate_gap() const;
  // Grains riding the plate: their height is the plate's surface plus their
  // radius, their vertical velocity the plate's.
  std::size_t riders() const { return riders_; }
  bool rides(std::uint32_t i) const { return riding_[i] != 0; }
  // The plate's work on the riding grains from their clocks to now: counters()
  // books it as each grain is brought forward, so a sample adds this part.
  double unbooked_ride_work() const;
  std::size_t memory_bytes() const;
  const CellGrid& grid() const { return grid_; }

 private:
  void set_up();  // grid, arrays and queue for model_
  template <class Archive>
  void transfer_state(Archive& a);  // the particle arrays, counters and clock
  // stages of one event
  void execute_next();                   // the earliest event in the queue
  bool is_stale(std::uint32_t i) const;  // a pair event whose partner changed course
  void execute_pair(std::uint32_t i);
  void execute_crossing(std::uint32_t i, int face);
  void execute_plate(std::uint32_t i);
  void execute_lid(std::uint32_t i);
  void execute_takeoff(std::uint32_t i);
  // riding the plate
  bool comes_to_rest(std::uint32_t i) const;  // at a plate contact now
  void start_ride(std::uint32_t i);
  void end_ride(std::uint32_t i);
  void release_riders();
  void carry_to_now(std::uint32_t i);
  void carried_state(std::uint32_t i, double t, double* r, double* v) const;
  double vertical_energy(std::uint32_t i, const double* r, const double* v) const;
  double collide_with_rider(std::uint32_t i, std::uint32_t j, const double* n, double e, double& impulse);
  void settle_after_push(std::uint32_t i);
  void finish_schedule_rider(std::uint32_t i);
  double carried_crossing(std::uint32_t i, int& face) const;
  motion::PlateContact carried_pair_contact(std::uint32_t i, std::uint32_t j, const double* ri, const double* vi,
                                            double sigma, double best_time) const;
  // scheduling
  void schedule(std::uint32_t i);                       // full neighbourhood scan
  void schedule_after_crossing(std::uint32_t i, int axis, int direction);
  void finish_schedule(std::uint32_t i);                // add crossing and wall events
  // The non-empty cells of one scan: first particle, and the scanning
  // particle's position minus the cell's periodic image shift.
  struct CellBatch {
    std::int32_t head[27];
    double origin[27][3];
    int size = 0;
  };
  void collect(CellBatch& batch, std::int32_t cell_index, const double* r, double sx, double sy, double sz) const;
  void prefetch_first(std::int32_t head) const;
  void scan_cells(std::uint32_t i, CellBatch& batch, PairCandidate& best) const;
  template <bool kGravity, bool kUniformContact, bool kRiders>
  void scan_cells_of(std::uint32_t i, const CellBatch& batch, PairCandidate& best) const;
  void scan_neighbourhood(std::uint32_t i, PairCandidate& best) const;
  void scan_face(std::uint32_t i, int axis, int direction, PairCandidate& best) const;
  // motion helpers
  void bring_to_now(std::uint32_t i);
  double straight_crossing(std::uint32_t i, int axis, const std::array<int, 3>& c, int& code) const;
  bool layer_near_a_wall(int layer) const;
  double wall_event(std::uint32_t i, double horizon, EventKind& kind) const;
  Restitution restitution(std::uint32_t i, std::uint32_t j, double gn);
  Restitution wall_restitution(std::uint32_t i, double e, double beta, double impact_speed);
  void collide_with_wall_tangentially(std::uint32_t i, double normal_z, double beta);
  rules::Spin spin_of(std::uint32_t i);
  bool tc_makes_wall_elastic(std::uint32_t i) const;
  double wall_coefficient(std::uint32_t i, double e, double impact_speed) const;
  double plate_coefficient(std::uint32_t i, double impact_speed) const;

  const Model model_;
  RunParameters parameters_;
  CellGrid grid_;
  std::unique_ptr<EventQueue> queue_;
  std::vector<Kinematics> kin_;
  std::vector<std::uint8_t> species_;
  std::vector<std::uint32_t> id_;
  std::vector<double> last_collision_;   // TC model
  // Rough spheres' angular velocities [i * 3 + d], cold storage: read and
  // changed only at collisions, never by pair tests. Empty for smooth spheres.
  std::vector<double> spin_;
  std::vector<PairCandidate> pair_;  // each particle's best pair collision found
  std::vector<std::uint8_t> riding_;  // 1 while the grain rides the plate
  std::size_t riders_ = 0;            // how many do: 0 keeps every rider branch off the hot path
  Counters counters_;
  Plate plate_;
  bool elastic_ = true;
  bool uniform_contact_ = true;  // one contact distance for every pair: skip the lookup
  double now_ = 0.0;
};

}  // namespace granmix
