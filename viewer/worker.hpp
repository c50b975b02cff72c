// The engine in a worker thread, for the live viewer.
//
// The worker owns the Simulation: it is built, advanced, steered, read and
// saved on the worker thread only. It advances in batches of events and, between
// batches, applies the commands the UI sent (a short mutex-protected queue; the
// worker only try_locks it, so it never waits for the UI) and publishes a Frame
// (a consistent copy: particles, plate, observables so far, status) through a
// lock-free TripleBuffer. The UI takes the newest frame with update() and reads
// frame(); it never waits for the engine. Frames with the particles are
// published at the UI's pace (when the previous one was taken) and at most
// every Options::publish_interval, so the engine spends its time running.
//
// A frame copies only what changed since its slot was last filled: the
// particles when the engine moved, the spec when it was steered. The
// observables are not copied at all: each new sample and each changed VACF
// value is appended once to the run's RunRecord, which the frame points to
// with the count the UI may read. Publishing thus costs the new samples,
// never the samples so far or the configured length of the run.
//
// Messages (file written, a rejected value, a config error) come back through
// take_messages(), none lost.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "append_log.hpp"
#include "live_files.hpp"
#include "granmix/observables.hpp"
#include "granmix/simulation.hpp"
#include "granmix/spec.hpp"
#include "triple_buffer.hpp"

namespace granmix::viewer {

// ---- commands (UI -> worker) ------------------------------------------------

struct Play {};
struct Pause {};
// Advance by `tau` of simulated time (0: one batch of events), then pause.
// Steps sent while one runs add up: three steps of 1 advance by 3.
struct Step {
  double tau = 0.0;
};
// Simulated time per wall-clock second; flat_out ignores it and runs as fast
// as the engine can.
struct SetSpeed {
  double tau_per_second = 10.0;
  bool flat_out = false;
};
// Events per batch: how long the engine runs between two looks at the queue.
struct SetBatch {
  std::uint64_t events = 20000;
};
// Full S x S matrix, row-major; applied between batches, logged by the engine.
struct SetRestitution {
  std::vector<double> matrix;
};
// Tangential restitution beta of pair collisions (rough spheres), full S x S
// matrix, entries in [-1, 1]; applied between batches, logged by the engine.
// Smooth spheres made rough this way start without spin.
struct SetTangentialRestitution {
  std::vector<double> matrix;
};
struct SetPlate {
  double amplitude = 0.1;
  double frequency = 1.0;
};
// Restart the current spec (steered values included) with another seed.
struct RestartSeed {
  std::uint64_t seed = 1;
};
// Restart from a new spec; config_text is what is saved with it (to_toml of
// the spec when empty).
struct Restart {
  Spec spec;
  std::string config_text;
  std::string source;
};
// Write the current state and observables (granmix run's HDF5 format).
struct SaveHdf5 {
  std::filesystem::path path;
};

using Command = std::variant<Play, Pause, Step, SetSpeed, SetBatch, SetRestitution, SetTangentialRestitution,
                             SetPlate, RestartSeed, Restart, SaveHdf5>;

// ---- what the worker publishes (worker -> UI) -------------------------------

enum class RunState {
  starting,  // building the Simulation (placing particles)
  playing,
  paused,
  stepping,
  finished,  // the run reached its end; restart to go on
  failed,    // the spec could not be set up; see the messages
};

struct WorkerStatus {
  std::uint64_t run_id = 0;     // +1 at every (re)start
  std::uint64_t frame_seq = 0;  // +1 at every publish
  RunState state = RunState::starting;
  double tau = 0.0;
  Phase phase = Phase::relaxation;
  double relax_time = 0.0;  // the run's clock: tau in [-relax_time, time]
  double time = 0.0;
  // Speed settings in force.
  double tau_per_second = 10.0;
  bool flat_out = false;
  std::uint64_t batch_events = 20000;
  // Measured over the last half second of wall time spent advancing.
  double collisions_per_second = 0.0;
  // Collisions per second of CPU time the engine thread spent advancing over
  // the same half second: the rate it has with a core to itself, which
  // collisions_per_second reaches when nothing else competes for its core.
  double collisions_per_cpu_second = 0.0;
  double events_per_second = 0.0;
  double tau_per_wall_second = 0.0;
  double last_batch_seconds = 0.0;  // wall time of the last batch
  std::uint64_t last_batch_events = 0;  // events it ran (fewer than batch_events when cut short by the clock)
  Counters counters;                // cumulative, from the engine
  // The plate and restitution in force (after pending changes are applied).
  double plate_amplitude = 0.0;
  double plate_frequency = 0.0;
  double max_plate_amplitude = 0.0;  // the amplitude slider's top (what the engine accepts, if finite)
  std::vector<double> restitution;   // S x S
  std::vector<double> tangential_restitution;  // S x S, beta (-1: smooth)
  bool rotating = false;             // the particles carry angular velocities
  std::uint64_t refused = 0;         // +1 at every refused restitution or plate change
};

// What one run measured so far, appended by the worker as it goes and read by
// the UI in place (AppendLog): per sample its time, T_A/T_B, the kinetic
// energy of each species, T_rot/T_tr of each species (NaN without rotation)
// and each species' mean height above the plate (NaN outside a vibrated
// box); and every VACF value each time it changes (a later origin of a
// waiting time changes lags shown before), in order.
struct RunRecord {
  struct VacfValue {
    std::uint32_t waiting_time = 0, lag = 0, species = 0;
    double raw = 0.0;  // C_a(tau_w, tau_w + lag * sample_interval)
  };
  RunRecord(std::size_t species_count, std::vector<double> waits, double interval)
      : species(species_count), waiting_times(std::move(waits)), sample_interval(interval) {}
  const std::size_t species;
  const std::vector<double> waiting_times;
  const double sample_interval;
  AppendLog<double> tau;                // [sample]
  AppendLog<double> temperature_ratio;  // [sample]
  AppendLog<double> kinetic_energy;     // [sample * species + a]
  AppendLog<double> rotation_ratio;     // [sample * species + a], T_rot,a / T_a
  AppendLog<double> mean_height;        // [sample * species + a], <z - z_b>_a
  AppendLog<VacfValue> vacf;
};

struct Frame {
  WorkerStatus status;
  Spec spec;  // the running spec with the steered values
  std::string config_text;  // the config the run started from (resolved TOML)
  std::string config_source;
  std::uint64_t spec_seq = 0;  // changes with spec and config_text
  // Particles and plate at status.tau. snapshot_seq changes with them.
  Snapshot snapshot;
  std::uint64_t snapshot_seq = 0;
  // The run's record, of which the first `samples` samples and `vacf_values`
  // VACF values may be read.
  std::shared_ptr<const RunRecord> record;
  std::size_t samples = 0;
  std::size_t vacf_values = 0;
  // Height profiles so far (a few bins); profiles_seq changes with them.
  HeightProfiles profiles;
  std::uint64_t profiles_seq = 0;
  // The newest sample's velocity distributions (empty before the first):
  // its tau, the density of a component c_x = v_x / sqrt(2 T_a / m_a) per
  // species on velocity_bins ([a * kComponentBins + k]) and each species'
  // Sonine a2. distribution_seq changes with them.
  double distribution_tau = 0.0;
  std::vector<double> velocity_distribution;
  std::vector<double> sonine_a2;
  std::uint64_t distribution_seq = 0;
  std::vector<Simulation::ParameterChange> parameter_log;
  bool has_simulation = false;  // false while starting or after a failed start
};

struct Message {
  enum class Kind { info, error } kind = Kind::info;
  std::string text;
};

class Worker {
 public:
  struct Options {
    std::uint64_t batch_events = 20000;
    double tau_per_second = 10.0;
    bool flat_out = false;
    bool start_playing = true;
    // Shortest wall time between two frames with particles (seconds).
    double publish_interval = 1.0 / 60.0;
  };

  // Starts the thread; the Simulation is built there (a bad spec gives
  // RunState::failed and an error message, the worker then waits for Restart).
  // `files` writes the HDF5 file of SaveHdf5 (on the worker's thread) and the
  // config text of a restart; it must outlive the worker.
  Worker(Spec spec, std::string config_text, std::string source, Options options, const LiveFiles& files);
  ~Worker();  // stops the thread and joins it
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;

  // ---- any thread but the worker's; never waits for the engine ----
  void send(Command command);
  // Several commands at once (what one UI frame queued): the worker takes
  // them together and applies them in order before its next batch.
  void send_together(std::vector<Command> commands);

  // ---- the one reader thread ----
  // Takes the newest frame; true when it is new.
  bool update() { return frames_.update(); }
  const Frame& frame() const { return frames_.front(); }
  std::vector<Message> take_messages();

 private:
  void run();
  void build(const Spec& spec, std::string config_text, std::string source);
  void apply(Command& command);
  void apply(Play&);
  void apply(Pause&);
  void apply(Step& c);
  void apply(SetSpeed& c);
  void apply(SetBatch& c);
  void apply(SetRestitution& c);
  void apply(SetTangentialRestitution& c);
  void apply(SetPlate& c);
  void apply(RestartSeed& c);
  void apply(Restart& c);
  void apply(SaveHdf5& c);
  template <class Change>
  void steer(const char* what, Change&& change);
  void anchor_clock();
  void advance_once();
  void publish();
  void publish_run(Frame& f);
  void publish_distribution(Frame& f);
  void record_new_samples();
  void say(Message::Kind kind, std::string text);
  void save(const std::filesystem::path& path);
  void update_rates(std::chrono::steady_clock::time_point now);

  const LiveFiles& files_;
  TripleBuffer<Frame> frames_;

  // Command queue: the UI locks to push, the worker only try_locks to take.
  std::mutex queue_mutex_;
  std::condition_variable queue_cv_;
  std::deque<Command> queue_;
  bool quit_ = false;  // guarded by queue_mutex_

  std::mutex messages_mutex_;
  std::vector<Message> messages_;

  // ---- worker thread only ----
  struct State;
  std::unique_ptr<State> s_;

  std::thread thread_;  // last: started when everything else exists
};

const char* run_state_name(RunState state);

}  // namespace granmix::viewer
