// The run protocol around the event-driven core: the elastic relaxation with
// the plate at rest, then the inelastic phase with the plate moving, stopping
// at every sampling and snapshot time.
#include "granmix/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "engine.hpp"
#include "initial_state.hpp"
#include "sampler.hpp"
#include "sampling_grid.hpp"
#include "serialize.hpp"

namespace granmix {

// Default cell edge. Larger cells mean fewer crossings but more pair tests
// per scan: per collision the crossings go as 1/(n L) and the tests as
// n L^3 + const, so the best edge grows as the mean spacing n^(-1/3) does.
// Measured at the paper's n = 0.02 (docs/benchmarks.md): best near 2.5-3
// diameters, i.e. 0.73 of the spacing 3.68; never below one diameter.
double default_cell_edge(double number_density, double diameter) {
  const double spacing = std::cbrt(1.0 / number_density);
  return std::max(diameter, 0.73 * spacing);
}

Model Model::from_spec(const Spec& spec) {
  const SystemSpec& sys = spec.system;
  Model m;
  m.particles = sys.particles;
  m.species = sys.species.size();
  const std::array<double, 3> edges = box_edges(sys);
  for (int d = 0; d < 3; ++d) m.box[d] = edges[d];
  m.vibrated = sys.boundary == Boundary::vibrated;
  m.periodic = {true, true, !m.vibrated};
  m.plate_model = sys.base.model;
  m.gravity = m.vibrated ? sys.gravity : 0.0;
  m.tc = sys.tc;
  m.lid_restitution = sys.lid_restitution;
  m.rest_speed = m.vibrated ? rest_speed_of(sys) : 0.0;
  for (const SpeciesSpec& s : sys.species) {
    m.mass.push_back(s.mass);
    m.diameter.push_back(s.diameter);
    m.fraction.push_back(s.fraction);
    m.inertia.push_back(s.inertia);
    m.max_diameter = std::max(m.max_diameter, s.diameter);
  }
  const std::size_t n = m.species;
  m.contact.resize(n * n);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) m.contact[a * n + b] = 0.5 * (m.diameter[a] + m.diameter[b]);
  m.rough = is_rough(sys);
  m.plate_tangential = sys.base.tangential_restitution.empty() ? std::vector<double>(n, -1.0)
                                                                : sys.base.tangential_restitution;
  m.lid_tangential = sys.lid_tangential_restitution;
  m.viscoelastic = sys.restitution_model == RestitutionModel::viscoelastic;
  if (m.viscoelastic) {
    ViscoelasticDeltas deltas = viscoelastic_deltas(sys);
    m.pair_delta = std::move(deltas.pair);
    m.wall_delta = std::move(deltas.wall);
  }
  // Room below z = 0 for the plate, also for amplitudes raised while running.
  m.max_amplitude = Plate::max_amplitude(m.plate_model, sys.base.amplitude);
  m.grid_bottom = Plate::lowest_surface(m.plate_model, sys.base.amplitude);
  const double density_for_cells = sys.number_density;
  m.cell_target = sys.cell_size > 0.0 ? sys.cell_size * m.max_diameter
                                      : default_cell_edge(density_for_cells, m.max_diameter);
  return m;
}

namespace {
std::string join_errors(const std::vector<std::string>& errors) {
  std::string all;
  for (const auto& e : errors) all += (all.empty() ? "" : "; ") + e;
  return all;
}

const Spec& checked(const Spec& spec) {
  const auto errors = validate(spec);
  if (!errors.empty()) throw SpecError(join_errors(errors));
  return spec;
}
}  // namespace

// The version names the state layout: bump it whenever the archived fields
// change. A checkpoint of another version is refused by name.
constexpr char kCheckpointMagic[] = "granmix-checkpoint-v11";

class Driver {
 public:
  // Continue a run from a checkpoint of the same spec.
  Driver(const Spec& spec, ArchiveReader& in)
      : spec_(checked(spec)),
        engine_(Model::from_spec(read_header(spec_, in)), in),
        sampler_(engine_.model(), spec_.run),
        t_relax_(spec_.run.relax_time),
        t_end_(spec_.run.relax_time + spec_.run.time) {
    sampler_.load(in);
    transfer_state(in);
    if (!in.done()) throw std::runtime_error("checkpoint has trailing data");
  }

  std::vector<std::uint8_t> checkpoint() const {
    ArchiveWriter out;
    out.put(std::string(kCheckpointMagic));
    out.put<std::uint64_t>(spec_.system.particles);
    engine_.save(out);
    sampler_.save(out);
    const_cast<Driver*>(this)->transfer_state(out);
    return std::move(out.bytes());
  }

  explicit Driver(const Spec& spec)
      : spec_(checked(spec)),
        engine_(start_engine(spec_, start_note_)),
        sampler_(engine_.model(), spec_.run),
        t_relax_(spec_.run.relax_time),
        t_end_(spec_.run.relax_time + spec_.run.time) {
    const double dt = spec_.run.sample_interval;
    next_sample_ = static_cast<long>(std::ceil(-spec_.run.relax_time / dt - sampling_grid::kTolerance));
    if (spec_.run.snapshot_interval > 0.0) next_snapshot_ = 0;
    handle_stops();  // the relaxation may be empty: start the inelastic phase at once
  }

  double tau() const { return engine_.now() - t_relax_; }
  Phase phase() const { return phase_; }
  const std::string& start_note() const { return start_note_; }

  // Absolute time of the next stop: phase change, sample, snapshot, plate change, end.
  double next_stop() const {
    double t = t_end_;
    if (phase_ == Phase::relaxation) t = std::min(t, t_relax_);
    t = std::min(t, sample_time(next_sample_));
    if (next_snapshot_ >= 0) t = std::min(t, t_relax_ + snapshot_tau(next_snapshot_));
    if (pending_plate_) t = std::min(t, plate_change_time_);
    return t;
  }

  std::uint64_t advance(double t_target, std::uint64_t budget) {
    t_target = std::min(t_target, t_end_);
    std::uint64_t done = 0;
    while (phase_ != Phase::finished && engine_.now() < t_target && done < budget) {
      const double stop = std::min(t_target, next_stop());
      done += engine_.run_until(stop, budget - done);
      if (engine_.now() == stop) handle_stops();
    }
    return done;
  }

  void handle_stops() {
    const double now = engine_.now();
    if (phase_ == Phase::relaxation && now >= t_relax_) start_inelastic_phase();
    if (pending_plate_ && now >= plate_change_time_) apply_plate_change();
    // Samples and snapshots are labelled with their grid time k * interval,
    // not now() - t_relax, which rounds it (11.3 - 10 = 1.2999999999999998).
    while (sample_time(next_sample_) <= now) {
      sampler_.sample(engine_, sample_tau(next_sample_));
      ++next_sample_;
    }
    while (next_snapshot_ >= 0 && t_relax_ + snapshot_tau(next_snapshot_) <= now) {
      snapshots_.push_back(snapshot(snapshot_tau(next_snapshot_)));
      ++next_snapshot_;
      if (snapshot_tau(next_snapshot_) > spec_.run.time + 1e-9) next_snapshot_ = -1;
    }
    if (now >= t_end_) phase_ = Phase::finished;
  }

  void set_restitution(const std::vector<double>& matrix) {
    const auto errors = validate_restitution(matrix, spec_.system.species.size());
    if (!errors.empty()) throw std::invalid_argument(join_errors(errors));
    RunParameters p = engine_.parameters();
    p.restitution = matrix;
    p.plate_restitution = plate_restitution(spec_.system.base, matrix);
    engine_.set_parameters(p);
    log("restitution set to " + format(matrix));
  }

  void set_tangential_restitution(const std::vector<double>& matrix) {
    const auto errors = validate_tangential_restitution(matrix, spec_.system.species.size());
    if (!errors.empty()) throw std::invalid_argument(join_errors(errors));
    RunParameters p = engine_.parameters();
    p.tangential_restitution = matrix;
    engine_.set_parameters(p);
    log("tangential restitution set to " + format(matrix));
  }

  // Plate changes take effect at the plate's next upward zero crossing, where
  // its height is 0 for any amplitude: the plate never jumps into a particle.
  void set_plate(double amplitude, double frequency) {
    std::vector<std::string> errors;
    const double max_amplitude = engine_.model().max_amplitude;
    if (!(amplitude >= 0.0) || amplitude > max_amplitude)
      errors.push_back("plate amplitude must be in [0, " + shortest_text(max_amplitude) +
                       "] (the room left below the plate), got " + shortest_text(amplitude));
    if (!(frequency > 0.0) || !std::isfinite(frequency))
      errors.push_back("plate frequency must be positive, got " + shortest_text(frequency));
    if (!errors.empty()) throw std::invalid_argument(join_errors(errors));
    pending_amplitude_ = amplitude;
    pending_frequency_ = frequency;
    pending_plate_ = true;
    if (phase_ == Phase::relaxation) {
      plate_change_time_ = engine_.now();
      apply_plate_change();
      return;
    }
    const motion::PlateMotion& p = engine_.plate().motion();
    const double two_pi = 2.0 * M_PI;
    const double phase = p.phase0 + p.omega * (engine_.now() - p.t0);
    const double cycles = std::ceil(phase / two_pi - 1e-12);
    plate_change_time_ = p.omega > 0.0 ? p.t0 + (cycles * two_pi - p.phase0) / p.omega : engine_.now();
  }

  Snapshot snapshot(double label) const {
    Snapshot s;
    snapshot(label, s);
    return s;
  }
  void snapshot(double label, Snapshot& s) const {
    s.tau = label;
    s.events = engine_.counters().events;
    s.phase = phase_;
    s.box = engine_.model().box;
    const std::size_t n = engine_.size();
    s.position.resize(3 * n);
    s.velocity.resize(3 * n);
    s.species.resize(n);
    s.angular_velocity.resize(engine_.rotating() ? 3 * n : 0);
    for (std::uint32_t slot = 0; slot < n; ++slot) {
      const std::uint32_t i = engine_.id(slot);  // in the order of the initial state
      engine_.state_at(slot, engine_.now(), &s.position[3 * i], &s.velocity[3 * i]);
      s.species[i] = engine_.species(slot);
      if (engine_.rotating()) std::copy_n(engine_.angular_velocity(slot), 3, &s.angular_velocity[3 * i]);
    }
    s.plate_height = engine_.plate().surface(engine_.now());
    s.plate_velocity = engine_.plate().velocity(engine_.now());
  }

  const Spec& spec() const { return spec_; }
  const RunParameters& parameters() const { return engine_.parameters(); }
  const Engine& engine() const { return engine_; }
  const Sampler& sampler() const { return sampler_; }
  const std::vector<Snapshot>& snapshots() const { return snapshots_; }
  const std::vector<Simulation::ParameterChange>& parameter_log() const { return log_; }
  std::size_t memory_bytes() const { return engine_.memory_bytes() + sampler_.memory_bytes(); }

 private:
  // The grid times of sample and snapshot k, tau = k * interval.
  double sample_tau(long k) const { return static_cast<double>(k) * spec_.run.sample_interval; }
  double snapshot_tau(long k) const { return static_cast<double>(k) * spec_.run.snapshot_interval; }
  double sample_time(long k) const {
    const double tau = sample_tau(k);
    return tau > spec_.run.time + sampling_grid::kTolerance * spec_.run.sample_interval ? motion::kNever : t_relax_ + tau;
  }

  void start_inelastic_phase() {
    phase_ = Phase::inelastic;
    engine_.set_elastic_phase(false);
    const RunParameters& p = engine_.parameters();
    engine_.set_plate_motion(current_plate(p.plate_amplitude, p.plate_frequency, t_relax_));
  }

  void apply_plate_change() {
    pending_plate_ = false;
    RunParameters p = engine_.parameters();
    p.plate_amplitude = pending_amplitude_;
    p.plate_frequency = pending_frequency_;
    engine_.set_parameters(p);
    if (phase_ == Phase::inelastic) {
      engine_.set_plate_motion(current_plate(pending_amplitude_, pending_frequency_, plate_change_time_));
    }
    std::ostringstream text;
    text << "plate amplitude " << pending_amplitude_ << ", frequency " << pending_frequency_;
    log(text.str());
  }

  static motion::PlateMotion current_plate(double amplitude, double frequency, double t0) {
    motion::PlateMotion p;
    p.amplitude = amplitude;
    p.omega = 2.0 * M_PI * frequency;
    p.t0 = t0;
    p.phase0 = 0.0;
    return p;
  }

  static Engine start_engine(const Spec& spec, std::string& note) {
    const Model model = Model::from_spec(spec);
    const InitialState init = make_initial_state(model, spec.run);
    note = init.note;
    return Engine(model, initial_parameters(spec.system), init);
  }

  // Checks the checkpoint's header against the spec; returns the spec.
  static const Spec& read_header(const Spec& spec, ArchiveReader& in) {
    std::string magic;
    in.get(magic);
    if (magic.rfind("granmix-checkpoint-", 0) == 0 && magic != kCheckpointMagic)
      throw std::runtime_error("checkpoint format " + magic + " is from another version of granmix (this one reads " +
                               kCheckpointMagic + ")");
    if (magic != kCheckpointMagic) throw std::runtime_error("not a granmix checkpoint");
    std::uint64_t particles = 0;
    in.get(particles);
    if (particles != spec.system.particles) throw std::runtime_error("checkpoint is for another number of particles");
    return spec;
  }

  // The run protocol's own state: phase, next stops, stored snapshots,
  // the steering log and any pending plate change.
  template <class Archive>
  void transfer_state(Archive& a) {
    a.field(phase_);
    a.field(next_sample_);
    a.field(next_snapshot_);
    a.sequence(snapshots_, [&](Snapshot& s) {
      a.field(s.tau);
      a.field(s.events);
      a.field(s.phase);
      a.field(s.box);
      a.field(s.position);
      a.field(s.velocity);
      a.field(s.angular_velocity);
      a.field(s.species);
      a.field(s.plate_height);
      a.field(s.plate_velocity);
    });
    a.sequence(log_, [&](Simulation::ParameterChange& change) {
      a.field(change.tau);
      a.field(change.what);
    });
    a.field(pending_plate_);
    a.field(pending_amplitude_);
    a.field(pending_frequency_);
    a.field(plate_change_time_);
  }

  void log(const std::string& what) { log_.push_back({tau(), what}); }
  static std::string format(const std::vector<double>& v) {
    std::ostringstream out;
    out << "[";
    for (std::size_t k = 0; k < v.size(); ++k) out << (k ? ", " : "") << v[k];
    out << "]";
    return out.str();
  }

  const Spec spec_;
  std::string start_note_;  // before engine_, which start_engine() fills it while making
  Engine engine_;
  Sampler sampler_;
  double t_relax_, t_end_;
  Phase phase_ = Phase::relaxation;
  long next_sample_ = 0;
  long next_snapshot_ = -1;
  std::vector<Snapshot> snapshots_;
  std::vector<Simulation::ParameterChange> log_;
  bool pending_plate_ = false;
  double pending_amplitude_ = 0.0, pending_frequency_ = 0.0, plate_change_time_ = 0.0;
};

Simulation::Simulation(const Spec& spec) : driver_(std::make_unique<Driver>(spec)) {}
Simulation::Simulation(std::unique_ptr<Driver> driver) : driver_(std::move(driver)) {}
std::vector<std::uint8_t> Simulation::checkpoint() const { return driver_->checkpoint(); }
Simulation Simulation::restore(const Spec& spec, const std::vector<std::uint8_t>& checkpoint) {
  ArchiveReader in(checkpoint);
  try {
    return Simulation(std::make_unique<Driver>(spec, in));
  } catch (const SpecError&) {
    throw;
  } catch (const std::exception& e) {
    throw SpecError(std::string("cannot restore checkpoint: ") + e.what());
  }
}
Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

const Spec& Simulation::spec() const { return driver_->spec(); }
const RunParameters& Simulation::parameters() const { return driver_->parameters(); }
double Simulation::tau() const { return driver_->tau(); }
Phase Simulation::phase() const { return driver_->phase(); }
void Simulation::advance_to(double tau_target) {
  driver_->advance(tau_target + spec().run.relax_time, std::numeric_limits<std::uint64_t>::max());
}
std::uint64_t Simulation::advance_events(std::uint64_t budget) {
  return driver_->advance(motion::kNever, budget);
}
std::uint64_t Simulation::advance(double tau_target, std::uint64_t budget) {
  return driver_->advance(tau_target + spec().run.relax_time, budget);
}
void Simulation::set_restitution(const std::vector<double>& matrix) { driver_->set_restitution(matrix); }
void Simulation::set_tangential_restitution(const std::vector<double>& matrix) {
  driver_->set_tangential_restitution(matrix);
}
void Simulation::set_plate(double amplitude, double frequency) { driver_->set_plate(amplitude, frequency); }
const std::vector<Simulation::ParameterChange>& Simulation::parameter_log() const { return driver_->parameter_log(); }
Snapshot Simulation::snapshot() const { return driver_->snapshot(tau()); }
void Simulation::snapshot(Snapshot& out) const { driver_->snapshot(tau(), out); }
const Counters& Simulation::counters() const { return driver_->engine().counters(); }
const std::vector<Sample>& Simulation::samples() const { return driver_->sampler().samples(); }
const std::vector<Snapshot>& Simulation::stored_snapshots() const { return driver_->snapshots(); }
HeightProfiles Simulation::height_profiles() const { return driver_->sampler().profiles(); }
VacfResult Simulation::vacf() const { return driver_->sampler().vacf(); }
std::vector<VacfPoint> Simulation::vacf_changes(std::size_t first_sample) const {
  return driver_->sampler().vacf_changes(first_sample);
}
double Simulation::kinetic_energy() const {
  double e = 0.0;
  const Engine& eng = driver_->engine();
  for (std::uint32_t i = 0; i < eng.size(); ++i) {
    double r[3], v[3];
    eng.state_at(i, eng.now(), r, v);
    e += 0.5 * eng.model().mass[eng.species(i)] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  }
  return e;
}
double Simulation::rotational_energy() const {
  double e = 0.0;
  const Engine& eng = driver_->engine();
  if (!eng.rotating()) return e;
  for (std::uint32_t i = 0; i < eng.size(); ++i) {
    const double* w = eng.angular_velocity(i);
    e += 0.5 * eng.model().moment_of_inertia(eng.species(i)) * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  }
  return e;
}
bool Simulation::rotating() const { return driver_->engine().rotating(); }
std::size_t Simulation::riding() const { return driver_->engine().riders(); }
const std::string& Simulation::start_note() const { return driver_->start_note(); }
double Simulation::max_plate_amplitude() const { return driver_->engine().model().max_amplitude; }
double Simulation::min_gap() const { return driver_->engine().min_gap(); }
double Simulation::min_plate_gap() const { return driver_->engine().min_plate_gap(); }
std::size_t Simulation::memory_bytes() const { return driver_->memory_bytes(); }
std::array<double, 3> Simulation::box() const { return driver_->engine().model().box; }
std::array<double, 3> Simulation::cell_size() const { return driver_->engine().grid().width(); }

}  // namespace granmix
