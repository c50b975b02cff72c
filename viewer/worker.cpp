#include "worker.hpp"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <sstream>


namespace granmix::viewer {

using Clock = std::chrono::steady_clock;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Shortest wall time between two recomputations of the height profiles.
constexpr double kProfilesInterval = 0.25;

namespace {
double seconds_between(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// CPU time of the calling thread.
double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The top of the amplitude slider: what the engine accepts (Simulation::
// max_plate_amplitude); for the velocity-kick plane, which accepts any, the
// same range as a moving plate built with this amplitude would have.
double amplitude_slider_top(const Simulation& sim, const Spec& spec) {
  const double accepted = sim.max_plate_amplitude();
  return std::isfinite(accepted) ? accepted : std::max(2.0 * spec.system.base.amplitude, 0.5);
}
}  // namespace

const char* run_state_name(RunState state) {
  switch (state) {
    case RunState::starting: return "starting";
    case RunState::playing: return "playing";
    case RunState::paused: return "paused";
    case RunState::stepping: return "stepping";
    case RunState::finished: return "finished";
    case RunState::failed: return "failed";
  }
  return "";
}

struct Worker::State {
  Options options;
  std::unique_ptr<Simulation> sim;
  std::string config_text;
  std::string source;
  double max_amplitude = 0.0;
  double starting_relax_time = 0.0;  // of the spec being built
  RunState state = RunState::starting;
  bool want_playing = true;  // what to do after a (re)start
  // While stepping: the tau to reach (NaN: steps of one batch, batch_steps of them).
  double step_target = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t batch_steps = 0;

  std::uint64_t run_id = 0;
  std::uint64_t frame_seq = 0;
  std::uint64_t state_seq = 0;  // +1 whenever the particles may have changed
  std::uint64_t spec_seq = 0;
  std::uint64_t refused = 0;  // steering commands refused so far

  // This run's samples and VACF values, appended as they come.
  std::shared_ptr<RunRecord> record;
  // Height profiles, recomputed at most every kProfilesInterval.
  HeightProfiles profiles;
  std::uint64_t profiles_seq = 0;
  std::size_t samples_at_profiles = 0;
  Clock::time_point last_profiles{};

  // Speed control: tau should follow ref_tau + speed * (wall - ref_wall).
  Clock::time_point ref_wall{};
  double ref_tau = 0.0;

  // Rates over windows of about half a second.
  Clock::time_point rate_wall{};
  std::uint64_t rate_collisions = 0;
  std::uint64_t rate_events = 0;
  double rate_tau = 0.0;
  double rate_cpu = 0.0;
  double collisions_per_second = 0.0;
  double collisions_per_cpu_second = 0.0;
  double advancing_cpu_seconds = 0.0;  // CPU time of this thread in the engine
  double events_per_second = 0.0;
  double tau_per_wall_second = 0.0;

  double last_batch_seconds = 0.0;
  std::uint64_t last_batch_events = 0;
  double advancing_seconds = 0.0;  // wall time spent in the engine, for the HDF5 file
  Clock::time_point last_publish{};
  bool dirty = true;  // something changed that the UI has not seen
  bool moved = false;  // the engine advanced since the last publish

  bool advancing() const {
    return sim && (state == RunState::playing || state == RunState::stepping) && !sim->finished();
  }
};

Worker::Worker(Spec spec, std::string config_text, std::string source, Options options, const LiveFiles& files)
    : files_(files), s_(std::make_unique<State>()) {
  s_->options = options;
  s_->options.batch_events = std::max<std::uint64_t>(1, options.batch_events);  // a step must make progress
  s_->want_playing = options.start_playing;
  thread_ = std::thread([this, spec = std::move(spec), text = std::move(config_text), src = std::move(source)]() mutable {
    build(spec, std::move(text), std::move(src));
    run();
  });
}

Worker::~Worker() {
  {
    std::lock_guard lock(queue_mutex_);
    quit_ = true;
  }
  queue_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void Worker::send(Command command) {
  std::vector<Command> one;
  one.push_back(std::move(command));
  send_together(std::move(one));
}

void Worker::send_together(std::vector<Command> commands) {
  {
    std::lock_guard lock(queue_mutex_);
    for (Command& c : commands) queue_.push_back(std::move(c));
  }
  queue_cv_.notify_all();
}

std::vector<Message> Worker::take_messages() {
  std::vector<Message> out;
  std::lock_guard lock(messages_mutex_);
  out.swap(messages_);
  return out;
}

void Worker::say(Message::Kind kind, std::string text) {
  std::lock_guard lock(messages_mutex_);
  messages_.push_back({kind, std::move(text)});
}

void Worker::build(const Spec& spec, std::string config_text, std::string source) {
  State& s = *s_;
  s.sim.reset();
  s.state = RunState::starting;
  s.config_text = config_text.empty() ? files_.config_text(spec, "") : std::move(config_text);
  s.source = std::move(source);
  ++s.run_id;
  s.starting_relax_time = spec.run.relax_time;
  publish();  // "starting", without particles
  try {
    s.sim = std::make_unique<Simulation>(spec);
  } catch (const std::exception& e) {
    s.state = RunState::failed;
    say(Message::Kind::error, std::string("cannot start the run: ") + e.what());
    publish();
    return;
  }
  // what the start had to change (the initial state's note), as `granmix run` prints it
  if (!s.sim->start_note().empty()) say(Message::Kind::info, "note: " + s.sim->start_note());
  s.max_amplitude = amplitude_slider_top(*s.sim, spec);
  s.record = std::make_shared<RunRecord>(spec.system.species.size(), spec.run.vacf_waiting_times,
                                         spec.run.sample_interval);
  s.profiles = HeightProfiles{};
  s.samples_at_profiles = 0;
  ++s.profiles_seq;
  ++s.spec_seq;
  ++s.state_seq;
  s.advancing_seconds = 0.0;
  s.advancing_cpu_seconds = 0.0;
  s.step_target = std::numeric_limits<double>::quiet_NaN();
  s.batch_steps = 0;
  s.state = s.sim->finished() ? RunState::finished : (s.want_playing ? RunState::playing : RunState::paused);
  const auto now = Clock::now();
  s.ref_wall = now;
  s.ref_tau = s.sim->tau();
  s.rate_wall = now;
  s.rate_collisions = 0;
  s.rate_events = 0;
  s.rate_tau = s.sim->tau();
  s.rate_cpu = 0.0;
  s.collisions_per_second = s.collisions_per_cpu_second = s.events_per_second = s.tau_per_wall_second = 0.0;
  s.dirty = true;
  publish();
}

void Worker::run() {
  State& s = *s_;
  std::deque<Command> commands;
  for (;;) {
    {
      std::unique_lock lock(queue_mutex_, std::defer_lock);
      if (s.advancing()) {
        // Running: look at the queue only if the UI is not pushing right now.
        (void)lock.try_lock();
      } else {
        // Idle (paused, finished, failed): sleep until a command arrives.
        lock.lock();
        queue_cv_.wait_for(lock, std::chrono::milliseconds(50), [this] { return quit_ || !queue_.empty(); });
      }
      if (lock.owns_lock()) {
        if (quit_) return;
        commands.swap(queue_);
      }
    }
    for (Command& c : commands) apply(c);
    if (!commands.empty()) s.dirty = true;
    commands.clear();
    if (s.advancing()) advance_once();
    const auto now = Clock::now();
    update_rates(now);
    // State changes at once; new particles at the reader's pace, at most every
    // publish_interval.
    const bool due = s.moved && frames_.consumed() &&
                     seconds_between(s.last_publish, now) >= s.options.publish_interval;
    if (s.dirty || due) publish();
  }
}

void Worker::apply(Command& command) {
  std::visit([this](auto& c) { apply(c); }, command);
}

// Keeps the speed control's clock from jumping: tau follows from now on.
void Worker::anchor_clock() {
  State& s = *s_;
  s.ref_wall = Clock::now();
  if (s.sim) s.ref_tau = s.sim->tau();
}

void Worker::apply(Play&) {
  State& s = *s_;
  s.want_playing = true;
  if (!s.sim) return;
  if (s.sim->finished()) {
    s.state = RunState::finished;
    say(Message::Kind::info, "the run has finished; restart to run again");
    return;
  }
  s.state = RunState::playing;
  anchor_clock();
}

void Worker::apply(Pause&) {
  State& s = *s_;
  s.want_playing = false;
  if (s.sim && !s.sim->finished()) s.state = RunState::paused;
}

// A step sent during a step starts where that one ends.
void Worker::apply(Step& c) {
  State& s = *s_;
  s.want_playing = false;
  if (!s.sim || s.sim->finished()) return;
  const bool stepping = s.state == RunState::stepping;
  if (c.tau > 0.0) {
    const bool timed = stepping && !std::isnan(s.step_target);
    s.step_target = (timed ? s.step_target : s.sim->tau()) + c.tau;
    s.batch_steps = 0;
  } else {
    if (!stepping || !std::isnan(s.step_target)) s.batch_steps = 0;
    s.step_target = std::numeric_limits<double>::quiet_NaN();
    ++s.batch_steps;
  }
  s.state = RunState::stepping;
}

void Worker::apply(SetSpeed& c) {
  State& s = *s_;
  if (c.tau_per_second > 0.0) s.options.tau_per_second = c.tau_per_second;
  s.options.flat_out = c.flat_out;
  anchor_clock();
}

void Worker::apply(SetBatch& c) { s_->options.batch_events = std::max<std::uint64_t>(1, c.events); }

// A steering change on the Simulation; refused (a message naming `what`,
// counted) when it throws.
template <class Change>
void Worker::steer(const char* what, Change&& change) {
  State& s = *s_;
  if (!s.sim) return;
  try {
    change(*s.sim);
    ++s.spec_seq;
  } catch (const std::exception& e) {
    say(Message::Kind::error, std::string(what) + " not changed: " + e.what());
    ++s.refused;
  }
}

void Worker::apply(SetRestitution& c) {
  steer("restitution", [&](Simulation& sim) { sim.set_restitution(c.matrix); });
}

void Worker::apply(SetTangentialRestitution& c) {
  steer("tangential restitution", [&](Simulation& sim) { sim.set_tangential_restitution(c.matrix); });
}

void Worker::apply(SetPlate& c) {
  steer("plate", [&](Simulation& sim) { sim.set_plate(c.amplitude, c.frequency); });
}

// The spec the run started from, with the values steered since.
void Worker::apply(RestartSeed& c) {
  State& s = *s_;
  if (!s.sim) {
    say(Message::Kind::error, "no run to restart; open a config");
    return;
  }
  Spec spec = with_parameters(s.sim->spec(), s.sim->parameters());
  spec.run.seed = c.seed;
  std::string source = s.source;
  build(spec, files_.config_text(spec, "# restarted in granmix-viewer with seed " + std::to_string(c.seed)), source);
  if (s.sim) say(Message::Kind::info, "restarted with seed " + std::to_string(c.seed));
}

void Worker::apply(Restart& c) {
  build(c.spec, std::move(c.config_text), std::move(c.source));
  if (s_->sim) say(Message::Kind::info, "restarted: " + std::to_string(c.spec.system.particles) + " particles");
}

void Worker::apply(SaveHdf5& c) {
  if (!s_->sim) {
    say(Message::Kind::error, "no run to save");
    return;
  }
  save(c.path);
}

void Worker::advance_once() {
  State& s = *s_;
  Simulation& sim = *s.sim;
  const auto t0 = Clock::now();
  const double cpu0 = thread_cpu_seconds();
  const double tau0 = sim.tau();
  const std::uint64_t batch = s.options.batch_events;
  const std::uint64_t events0 = sim.counters().events;

  if (s.state == RunState::stepping) {
    if (std::isnan(s.step_target)) {
      sim.advance_events(batch);
      if (--s.batch_steps == 0) s.state = RunState::paused;
    } else {
      // Toward the target one batch at a time (never past it, and the
      // commands are looked at between batches); a batch cut short by the
      // target means it was reached.
      if (sim.advance(s.step_target, batch) < batch) s.state = RunState::paused;
    }
    s.dirty = true;  // show the end of every step
  } else if (s.options.flat_out) {
    sim.advance_events(batch);
  } else {
    const double speed = s.options.tau_per_second;
    double target = s.ref_tau + speed * seconds_between(s.ref_wall, t0);
    // An engine slower than the requested speed runs flat out but builds up no
    // debt: never more than a quarter second of simulated time behind.
    const double max_lag = 0.25 * speed;
    if (target - tau0 > max_lag) {
      s.ref_tau = tau0 + max_lag;
      s.ref_wall = t0;
      target = s.ref_tau;
    }
    if (tau0 < target) {
      sim.advance(target, batch);  // a batch at the most, never past the clock
    } else {
      // Ahead of the clock: sleep a little (commands still wake the thread).
      const double ahead = (tau0 - target) / speed;
      std::unique_lock lock(queue_mutex_);
      queue_cv_.wait_for(lock, std::chrono::duration<double>(std::clamp(ahead, 0.0005, 0.02)),
                         [this] { return quit_ || !queue_.empty(); });
      return;
    }
  }
  s.moved = true;
  ++s.state_seq;
  const auto t1 = Clock::now();
  s.last_batch_seconds = seconds_between(t0, t1);
  s.last_batch_events = sim.counters().events - events0;
  s.advancing_seconds += s.last_batch_seconds;
  s.advancing_cpu_seconds += thread_cpu_seconds() - cpu0;
  if (sim.finished()) {
    s.state = RunState::finished;
    s.dirty = true;
  }
}

void Worker::update_rates(Clock::time_point now) {
  State& s = *s_;
  if (!s.sim) return;
  const double dt = seconds_between(s.rate_wall, now);
  if (dt < 0.5) return;
  const Counters& c = s.sim->counters();
  const double collisions = static_cast<double>(c.pair_collisions - s.rate_collisions);
  const double cpu = s.advancing_cpu_seconds - s.rate_cpu;
  s.collisions_per_second = collisions / dt;
  s.collisions_per_cpu_second = cpu > 0.0 ? collisions / cpu : 0.0;
  s.events_per_second = static_cast<double>(c.events - s.rate_events) / dt;
  s.tau_per_wall_second = (s.sim->tau() - s.rate_tau) / dt;
  s.rate_wall = now;
  s.rate_collisions = c.pair_collisions;
  s.rate_events = c.events;
  s.rate_tau = s.sim->tau();
  s.rate_cpu = s.advancing_cpu_seconds;
}

void Worker::publish() {
  State& s = *s_;
  Frame& f = frames_.back();
  WorkerStatus& st = f.status;
  st.run_id = s.run_id;
  st.frame_seq = ++s.frame_seq;
  st.state = s.state;
  st.tau_per_second = s.options.tau_per_second;
  st.flat_out = s.options.flat_out;
  st.batch_events = s.options.batch_events;
  st.collisions_per_second = s.collisions_per_second;
  st.collisions_per_cpu_second = s.collisions_per_cpu_second;
  st.events_per_second = s.events_per_second;
  st.tau_per_wall_second = s.tau_per_wall_second;
  st.last_batch_seconds = s.last_batch_seconds;
  st.last_batch_events = s.last_batch_events;
  st.max_plate_amplitude = s.max_amplitude;
  st.refused = s.refused;
  f.has_simulation = s.sim != nullptr;
  if (s.sim) {
    publish_run(f);
  } else {
    st.tau = -s.starting_relax_time;
    st.phase = Phase::relaxation;
    st.relax_time = s.starting_relax_time;
    st.counters = Counters{};
    f.config_text = s.config_text;
    f.config_source = s.source;
    f.spec_seq = 0;
    f.snapshot = Snapshot{};
    f.snapshot_seq = 0;
    f.record.reset();
    f.samples = f.vacf_values = 0;
    f.profiles = HeightProfiles{};
    f.profiles_seq = 0;
    f.velocity_distribution.clear();
    f.sonine_a2.clear();
    f.distribution_seq = 0;
    f.parameter_log.clear();
  }
  frames_.publish();
  s.last_publish = Clock::now();
  s.dirty = false;
  s.moved = false;
}

// The slot may hold what an earlier publish put there: each part is copied
// only when it is not the current one.
void Worker::publish_run(Frame& f) {
  State& s = *s_;
  const Simulation& sim = *s.sim;
  WorkerStatus& st = f.status;
  st.tau = sim.tau();
  st.phase = sim.phase();
  st.relax_time = sim.spec().run.relax_time;
  st.time = sim.spec().run.time;
  st.counters = sim.counters();
  st.plate_amplitude = sim.parameters().plate_amplitude;
  st.plate_frequency = sim.parameters().plate_frequency;
  st.restitution = sim.parameters().restitution;
  st.tangential_restitution = sim.parameters().tangential_restitution;
  st.rotating = sim.rotating();
  // A plate change takes effect inside a batch, and is logged then: the
  // log's length is part of the spec's version.
  const std::uint64_t spec_seq = (s.spec_seq << 32) | sim.parameter_log().size();
  if (f.spec_seq != spec_seq) {
    f.spec = with_parameters(sim.spec(), sim.parameters());
    f.config_text = s.config_text;
    f.config_source = s.source;
    f.parameter_log = sim.parameter_log();
    f.spec_seq = spec_seq;
  }
  if (f.snapshot_seq != s.state_seq) {
    sim.snapshot(f.snapshot);
    f.snapshot_seq = s.state_seq;
  }
  record_new_samples();
  f.record = s.record;
  f.samples = s.record->tau.size();
  f.vacf_values = s.record->vacf.size();
  // The profiles are averages over the second half of the run: a few bins,
  // recomputed a few times a second while new samples come.
  const auto now = Clock::now();
  if (s.samples_at_profiles != f.samples &&
      (!s.advancing() || seconds_between(s.last_profiles, now) >= kProfilesInterval)) {
    s.profiles = sim.height_profiles();
    s.samples_at_profiles = f.samples;
    s.last_profiles = now;
    ++s.profiles_seq;
  }
  if (f.profiles_seq != s.profiles_seq) {
    f.profiles = s.profiles;
    f.profiles_seq = s.profiles_seq;
  }
  publish_distribution(f);
}

// The newest sample's velocity distributions, copied when the slot holds an
// older one (the sample count and the run are its version).
void Worker::publish_distribution(Frame& f) {
  const std::vector<Sample>& all = s_->sim->samples();
  const std::uint64_t seq = (s_->run_id << 40) | all.size();
  if (f.distribution_seq == seq) return;
  f.distribution_seq = seq;
  if (all.empty()) {
    f.velocity_distribution.clear();
    f.sonine_a2.clear();
    return;
  }
  const Sample& last = all.back();
  f.distribution_tau = last.tau;
  f.velocity_distribution = last.velocity_distribution;
  f.sonine_a2 = last.sonine_a2;
}

// Appends the samples taken since the last call, and the VACF values they
// changed, to the run's record.
void Worker::record_new_samples() {
  State& s = *s_;
  RunRecord& r = *s.record;
  const std::vector<Sample>& all = s.sim->samples();
  const std::size_t first = r.tau.size();
  if (first == all.size()) return;
  for (std::size_t i = first; i < all.size(); ++i) {
    const Sample& x = all[i];
    r.tau.push_back(x.tau);
    r.temperature_ratio.push_back(x.temperature_ratio);
    for (std::size_t a = 0; a < r.species; ++a) {
      r.kinetic_energy.push_back(a < x.kinetic_energy.size() ? x.kinetic_energy[a] : 0.0);
      r.rotation_ratio.push_back(x.rotation_ratio(a));
      r.mean_height.push_back(a < x.mean_height.size() ? x.mean_height[a] : kNaN);
    }
  }
  for (const VacfPoint& p : s.sim->vacf_changes(first)) {
    for (std::size_t a = 0; a < p.raw.size(); ++a)
      r.vacf.push_back({static_cast<std::uint32_t>(p.waiting_time), static_cast<std::uint32_t>(p.lag),
                        static_cast<std::uint32_t>(a), p.raw[a]});
  }
}

void Worker::save(const std::filesystem::path& path) {
  State& s = *s_;
  const Simulation& sim = *s.sim;
  try {
    files_.write_run(path, sim, s.config_text, s.advancing_seconds);
    std::ostringstream text;
    text << "wrote " << path.string() << " at tau = " << sim.tau() << (sim.finished() ? "" : " (run not finished)");
    say(Message::Kind::info, text.str());
  } catch (const std::exception& e) {
    say(Message::Kind::error, std::string("HDF5 not written: ") + e.what());
  }
}

}  // namespace granmix::viewer
