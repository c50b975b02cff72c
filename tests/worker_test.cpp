// The viewer's hand-off between the engine thread and the UI thread: the
// TripleBuffer and the Worker. Built twice: plainly (worker_tests) and under
// ThreadSanitizer (worker_tsan_tests), where any data race fails the run.
//
// In these tests the main thread plays the UI: it is the one reader of the
// frames, and it sends commands; the stress test adds a second thread sending
// commands at the same time.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include "io/h5_writer.hpp"
#include "viewer_io/io_live_files.hpp"
#include "test_support.hpp"
#include "triple_buffer.hpp"
#include "worker.hpp"

namespace granmix::viewer {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// The files the program hands the worker (HDF5 and config text through src/io).
const viewer_io::IoLiveFiles kFiles;

// ---- TripleBuffer ------------------------------------------------------------

struct Payload {
  std::uint64_t seq = 0;
  std::vector<std::uint64_t> values;
};

TEST(TripleBuffer, ReaderOnlyEverSeesWholeValuesInOrder) {
  TripleBuffer<Payload> buffer;
  constexpr std::uint64_t kLast = 20000;
  std::thread writer([&] {
    for (std::uint64_t seq = 1; seq <= kLast; ++seq) {
      Payload& p = buffer.back();
      p.seq = seq;
      p.values.assign(16 + seq % 48, seq);  // a size that changes: reallocations too
      buffer.publish();
    }
  });
  std::uint64_t last_seen = 0, updates = 0;
  while (last_seen < kLast) {
    if (!buffer.update()) {
      std::this_thread::yield();
      continue;
    }
    ++updates;
    const Payload& p = buffer.front();
    ASSERT_GT(p.seq, last_seen) << "an update must give a newer value";
    ASSERT_EQ(p.values.size(), 16 + p.seq % 48);
    for (std::uint64_t v : p.values) ASSERT_EQ(v, p.seq) << "a torn value";
    last_seen = p.seq;
  }
  writer.join();
  EXPECT_EQ(last_seen, kLast);
  EXPECT_GE(updates, 1u);
  EXPECT_FALSE(buffer.update()) << "nothing newer than the last value";
  EXPECT_TRUE(buffer.consumed());
}

TEST(TripleBuffer, ConsumedTellsTheWriterWhenTheReaderTookTheValue) {
  TripleBuffer<int> buffer;
  EXPECT_TRUE(buffer.consumed());
  buffer.back() = 7;
  buffer.publish();
  EXPECT_FALSE(buffer.consumed());
  buffer.back() = 8;
  buffer.publish();  // overwrites the unread 7
  EXPECT_TRUE(buffer.update());
  EXPECT_EQ(buffer.front(), 8);
  EXPECT_TRUE(buffer.consumed());
  EXPECT_FALSE(buffer.update());
  EXPECT_EQ(buffer.front(), 8);
}

// ---- Worker ------------------------------------------------------------------

Spec small_spec(std::size_t particles = 400, double time = 5000.0) {
  Spec spec = test::vibrated_binary(particles, 0.9, 3);
  spec.run.relax_time = 2.0;
  spec.run.time = time;
  spec.run.sample_interval = 0.5;
  spec.run.vacf_waiting_times = {1.0, 2.0};
  spec.run.profile_bins = 8;
  return spec;
}

Worker::Options flat_out(std::uint64_t batch = 2000) {
  Worker::Options o;
  o.batch_events = batch;
  o.flat_out = true;
  o.start_playing = true;
  return o;
}

// Checks that one frame is a consistent whole: particles, status, spec and
// observables of one run at one time.
void expect_consistent(const Frame& f) {
  if (!f.has_simulation) return;
  const std::size_t particles = f.spec.system.particles;
  ASSERT_EQ(f.snapshot.position.size(), 3 * particles);
  ASSERT_EQ(f.snapshot.velocity.size(), 3 * particles);
  ASSERT_EQ(f.snapshot.species.size(), particles);
  ASSERT_EQ(f.status.tau, f.snapshot.tau) << "status and particles from different times";
  ASSERT_EQ(f.status.phase, f.snapshot.phase);
  ASSERT_EQ(f.status.restitution.size(), 4u);
  ASSERT_TRUE(f.record);
  const RunRecord& r = *f.record;
  ASSERT_EQ(r.species, 2u);
  for (std::size_t k = 1; k < f.samples; ++k) ASSERT_LT(r.tau[k - 1], r.tau[k]);
  if (f.samples > 0) {
    ASSERT_LE(r.tau[f.samples - 1], f.status.tau + 1e-12);
  }
  for (std::size_t k = 0; k < f.vacf_values; ++k) {
    ASSERT_LT(r.vacf[k].waiting_time, 2u);
    ASSERT_LT(r.vacf[k].species, 2u);
  }
  for (double z = 0; std::size_t i : {std::size_t{0}, particles / 2, particles - 1}) {
    z = f.snapshot.position[3 * i + 2];
    ASSERT_GE(z, f.snapshot.plate_height - 1.0);
    ASSERT_LE(z, f.snapshot.box[2] + 1.0);
  }
}

// Reads frames (the UI's loop) until `done` holds for the newest one or the
// timeout passes; checks each new frame. Returns whether `done` held.
bool pump(Worker& w, const std::function<bool(const Frame&)>& done,
          std::chrono::milliseconds timeout = 20s) {
  const auto end = Clock::now() + timeout;
  std::uint64_t last_seq = w.frame().status.frame_seq;
  while (Clock::now() < end) {
    if (w.update()) {
      const Frame& f = w.frame();
      EXPECT_GT(f.status.frame_seq, last_seq);
      last_seq = f.status.frame_seq;
      expect_consistent(f);
      if (::testing::Test::HasFatalFailure()) return false;
    }
    if (w.frame().status.frame_seq > 0 && done(w.frame())) return true;
    std::this_thread::sleep_for(1ms);
  }
  return false;
}

bool has_message(std::vector<Message>& all, Worker& w, const std::string& part) {
  for (Message& m : w.take_messages()) all.push_back(m);
  for (const Message& m : all)
    if (m.text.find(part) != std::string::npos) return true;
  return false;
}

TEST(Worker, PublishesConsistentFramesWhileItRunsFlatOut) {
  const Spec spec = small_spec();
  Worker w(spec, "", "test", flat_out(), kFiles);
  ASSERT_TRUE(pump(w, [](const Frame& f) { return f.status.tau > 5.0 && f.samples > 10 && f.vacf_values > 0; }));
  const Frame& f = w.frame();
  EXPECT_EQ(f.status.state, RunState::playing);
  EXPECT_EQ(f.status.run_id, 1u);
  EXPECT_GT(f.status.counters.pair_collisions, 0u);
  EXPECT_EQ(f.record->waiting_times, std::vector<double>({1.0, 2.0}));
  EXPECT_FALSE(f.config_text.empty());
}

// The record the UI reads is the run's own: a finished run's samples and the
// VACF values replayed in order are those of the same spec run on its own
// (the engine is deterministic), bit for bit.
TEST(Worker, TheRecordOfAFinishedRunHoldsEverySampleAndTheFinalVacf) {
  Spec spec = small_spec(300, 12.0);
  spec.run.vacf_origins = 3;
  spec.run.vacf_origin_spacing = 1.5;
  Worker w(spec, "", "test", flat_out(700), kFiles);
  ASSERT_TRUE(pump(w, [](const Frame& f) { return f.status.state == RunState::finished; }, 60s));
  const Frame& f = w.frame();
  Simulation alone(spec);
  alone.advance_to(1e9);
  const std::vector<Sample>& samples = alone.samples();
  ASSERT_EQ(f.samples, samples.size());
  const RunRecord& r = *f.record;
  for (std::size_t k = 0; k < f.samples; ++k) {
    ASSERT_EQ(r.tau[k], samples[k].tau);
    ASSERT_EQ(r.kinetic_energy[2 * k + 1], samples[k].kinetic_energy[1]);
    ASSERT_EQ(samples[k].mean_height.size(), 2u);
    ASSERT_EQ(r.mean_height[2 * k], samples[k].mean_height[0]);
    ASSERT_TRUE(std::isnan(r.rotation_ratio[2 * k + 1])) << "smooth spheres";
    if (!std::isnan(samples[k].temperature_ratio)) {
      ASSERT_EQ(r.temperature_ratio[k], samples[k].temperature_ratio);
    }
  }
  EXPECT_EQ(f.distribution_tau, samples.back().tau);
  EXPECT_EQ(f.velocity_distribution, samples.back().velocity_distribution) << "the newest sample's";
  EXPECT_EQ(f.sonine_a2, samples.back().sonine_a2);
  const VacfResult v = alone.vacf();
  std::vector<double> replayed(v.raw.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t k = 0; k < f.vacf_values; ++k) {
    const RunRecord::VacfValue& x = r.vacf[k];
    replayed[(x.waiting_time * v.lag.size() + x.lag) * v.species + x.species] = x.raw;
  }
  for (std::size_t slot = 0; slot < v.raw.size(); ++slot) {
    if (std::isnan(v.raw[slot])) {
      EXPECT_TRUE(std::isnan(replayed[slot])) << slot;
    } else {
      EXPECT_EQ(replayed[slot], v.raw[slot]) << slot;
    }
  }
}

TEST(Worker, PauseStopsTheClockAndStepAdvancesIt) {
  Worker w(small_spec(), "", "test", flat_out(), kFiles);
  ASSERT_TRUE(pump(w, [](const Frame& f) { return f.status.tau > -1.0; }));
  w.send(Pause{});
  ASSERT_TRUE(pump(w, [](const Frame& f) { return f.status.state == RunState::paused; }));
  const double paused_at = w.frame().status.tau;
  std::this_thread::sleep_for(100ms);
  pump(w, [](const Frame&) { return false; }, 50ms);
  EXPECT_EQ(w.frame().status.tau, paused_at) << "a paused engine does not run";

  w.send(Step{1.0});
  ASSERT_TRUE(pump(w, [&](const Frame& f) {
    return f.status.state == RunState::paused && f.status.tau > paused_at;
  }));
  EXPECT_NEAR(w.frame().status.tau, paused_at + 1.0, 1e-9) << "a step of 1 ends exactly one time unit later";

  const double before = w.frame().status.tau;
  w.send(Step{});  // one batch of events
  ASSERT_TRUE(pump(w, [&](const Frame& f) { return f.status.tau > before; }));
  EXPECT_EQ(w.frame().status.state, RunState::paused);

  w.send(Play{});
  ASSERT_TRUE(pump(w, [&](const Frame& f) { return f.status.tau > before + 1.0; }));
}

// Steps sent faster than they finish add up. Sent together (taps queued in
// one UI frame), the worker applies the later ones while the first runs;
// sent one at a time, the worker may take each before or after the previous
// one ended, and the total is the same. The waits are for the state the
// steps must end in, never for the first pause (which may be an
// intermediate one when the steps are taken one at a time).
TEST(Worker, StepsSentWhileOneRunsAddUp) {
  Worker::Options o = flat_out(300);
  o.start_playing = false;
  Worker w(small_spec(), "", "test", o, kFiles);
  ASSERT_TRUE(pump(w, [](const Frame& f) { return f.status.state == RunState::paused; }));
  auto paused_at_or_after = [&](double tau) {
    return pump(w, [&](const Frame& f) { return f.status.state == RunState::paused && f.status.tau >= tau - 1e-9; });
  };
  auto paused_after_events = [&](std::uint64_t events) {
    return pump(w, [&](const Frame& f) {
      return f.status.state == RunState::paused && f.status.counters.events >= events;
    });
  };

  double start = w.frame().status.tau;
  w.send_together({Step{0.5}, Step{0.5}, Step{0.5}});
  ASSERT_TRUE(paused_at_or_after(start + 1.5)) << "three steps of 0.5 sent together did not add up to 1.5";
  EXPECT_NEAR(w.frame().status.tau, start + 1.5, 1e-9);
  std::uint64_t events = w.frame().status.counters.events;
  w.send_together({Step{}, Step{}});
  ASSERT_TRUE(paused_after_events(events + 600)) << "two batch steps sent together ran fewer than two batches";
  EXPECT_EQ(w.frame().status.counters.events, events + 600) << "two batches of 300 events";

  start = w.frame().status.tau;
  for (int k = 0; k < 3; ++k) w.send(Step{0.5});
  ASSERT_TRUE(paused_at_or_after(start + 1.5)) << "three steps of 0.5 sent one at a time did not add up to 1.5";
  EXPECT_NEAR(w.frame().status.tau, start + 1.5, 1e-9);
  events = w.frame().status.counters.events;
  w.send(Step{});
  w.send(Step{});
  ASSERT_TRUE(paused_after_events(events + 600)) << "two batch steps sent one at a time ran fewer than two batches";
  EXPECT_EQ(w.frame().status.counters.events, events + 600) << "two batches of 300 events";
}

TEST(Worker, AZeroBatchLengthStillLetsAStepFinish) {
  Worker::Options o = flat_out(0);  // taken as one event per batch
  o.start_playing = false;
  Worker w(small_spec(), "", "test", o, kFiles);
  ASSERT_TRUE(pump(w, [](const Frame& f) { return f.status.state == RunState::paused; }));
  const double start = w.frame().status.tau;
  w.send(Step{0.01});
  ASSERT_TRUE(pump(w, [&](const Frame& f) {
    return f.status.state == RunState::paused && f.status.tau > start;
  })) << "the step never ended";
  EXPECT_NEAR(w.frame().status.tau, start + 0.01, 1e-9);
  EXPECT_EQ(w.frame().status.batch_events, 1u);
}

TEST(Worker, SteeringIsAppliedBetweenBatchesAndLogged) {
  Worker w(small_spec(), "", "test", flat_out(), kFiles);
  ASSERT_TRUE(pump(w, [](const Frame& f) { return f.status.tau > 0.5; }));
  w.send(SetRestitution{{0.8, 0.85, 0.85, 0.9}});
  w.send(SetPlate{0.2, 2.0});
  ASSERT_TRUE(pump(w, [](const Frame& f) {
    return f.status.restitution[1] == 0.85 && f.status.plate_amplitude == 0.2 && f.parameter_log.size() >= 2;
  }));
  EXPECT_EQ(w.frame().spec.system.base.frequency, 2.0);
  EXPECT_NE(w.frame().parameter_log.front().what.find("restitution"), std::string::npos);

  std::vector<Message> messages;
  w.send(SetRestitution{{1.5, 0.9, 0.9, 0.9}});  // out of range: refused with a message
  w.send(SetPlate{10.0, 1.0});
  ASSERT_TRUE(pump(w, [&](const Frame&) {
    return has_message(messages, w, "restitution not changed") && has_message(messages, w, "plate not changed");
  }));
  EXPECT_EQ(w.frame().status.restitution[0], 0.8);
}

// beta (and e) steered from the viewer take effect between two batches,
// exactly: paused at tau = 1, steered and stepped to tau = 3, the run is bit
// for bit the run of the same spec that changes them at tau = 1 by itself
// (what a run with those values from that state does). Smooth spheres made rough start
// without spin, and the frames then carry the angular velocities and T_rot/T_tr.
TEST(Worker, TangentialRestitutionIsSteeredExactlyBetweenBatches) {
  const Spec spec = small_spec(300, 20.0);
  Worker::Options o = flat_out(500);
  o.start_playing = false;
  Worker w(spec, "", "test", o, kFiles);
  ASSERT_TRUE(pump(w, [](const Frame& f) { return f.status.state == RunState::paused; }));
  w.send(Step{3.0});  // from tau = -2
  ASSERT_TRUE(pump(w, [](const Frame& f) { return f.status.state == RunState::paused && f.status.tau >= 1.0 - 1e-9; }));
  EXPECT_FALSE(w.frame().status.rotating);
  EXPECT_EQ(w.frame().status.tangential_restitution, std::vector<double>(4, -1.0));
  const std::vector<double> beta{0.5, 0.2, 0.2, -0.1}, e{0.8, 0.85, 0.85, 0.9};
  w.send_together({SetTangentialRestitution{beta}, SetRestitution{e}, Step{2.0}});
  ASSERT_TRUE(pump(w, [](const Frame& f) { return f.status.state == RunState::paused && f.status.tau >= 3.0 - 1e-9; }));
  const Frame& f = w.frame();
  EXPECT_EQ(f.status.tangential_restitution, beta);
  EXPECT_EQ(f.spec.system.tangential_restitution, beta) << "what Save config and a restart start from";
  EXPECT_TRUE(f.status.rotating);
  ASSERT_EQ(f.parameter_log.size(), 2u);
  EXPECT_NE(f.parameter_log[0].what.find("tangential restitution"), std::string::npos);
  EXPECT_EQ(f.parameter_log[0].tau, 1.0);

  Simulation alone(spec);
  alone.advance_to(1.0);
  alone.set_tangential_restitution(beta);
  alone.set_restitution(e);
  alone.advance_to(3.0);
  const Snapshot s = alone.snapshot();
  EXPECT_EQ(f.status.counters.events, alone.counters().events);
  EXPECT_EQ(f.snapshot.tau, s.tau);
  ASSERT_EQ(f.snapshot.angular_velocity.size(), 3u * 300u);
  EXPECT_EQ(f.snapshot.position, s.position);
  EXPECT_EQ(f.snapshot.velocity, s.velocity);
  EXPECT_EQ(f.snapshot.angular_velocity, s.angular_velocity);
  // T_rot/T_tr recorded from the change on, the run's own values.
  const std::vector<Sample>& samples = alone.samples();
  ASSERT_EQ(f.samples, samples.size());
  std::size_t rotating_samples = 0;
  for (std::size_t k = 0; k < f.samples; ++k)
    for (std::size_t a = 0; a < 2; ++a) {
      const double recorded = f.record->rotation_ratio[2 * k + a], own = samples[k].rotation_ratio(a);
      if (samples[k].tau <= 1.0) {
        EXPECT_TRUE(std::isnan(recorded)) << "tau " << samples[k].tau;
      } else {
        EXPECT_EQ(recorded, own) << "tau " << samples[k].tau;
        if (a == 0) ++rotating_samples;
      }
    }
  EXPECT_EQ(rotating_samples, 4u) << "tau = 1.5, 2, 2.5, 3";
  EXPECT_GT(f.record->rotation_ratio[2 * (f.samples - 1)], 0.0) << "the spheres spin up";

  // The change mattered: without it the same run ends elsewhere.
  Simulation smooth(spec);
  smooth.advance_to(3.0);
  EXPECT_NE(smooth.snapshot().velocity, s.velocity);

  std::vector<Message> messages;
  w.send(SetTangentialRestitution{{1.5, 0.2, 0.2, 0.0}});
  ASSERT_TRUE(pump(w, [&](const Frame& g) { return g.status.refused == 1 && has_message(messages, w, "tangential"); }));
  EXPECT_TRUE(has_message(messages, w, "tangential restitution not changed"));
  EXPECT_TRUE(has_message(messages, w, "1.5"));
  EXPECT_EQ(w.frame().status.tangential_restitution, beta);
}

// The viewer puts its sliders back when the worker refuses a change: it
// needs to know that one was refused, and the user which value was wrong.
TEST(Worker, ARefusedChangeIsCountedAndItsMessageNamesTheBadValue) {
  Worker w(small_spec(), "", "test", flat_out(), kFiles);
  ASSERT_TRUE(pump(w, [](const Frame& f) { return f.status.tau > 0.5; }));
  EXPECT_EQ(w.frame().status.refused, 0u);
  const double amplitude = w.frame().status.plate_amplitude;
  std::vector<Message> messages;
  w.send(SetPlate{amplitude, -1.0});
  ASSERT_TRUE(pump(w, [&](const Frame& f) { return f.status.refused == 1 && has_message(messages, w, "plate"); }));
  EXPECT_TRUE(has_message(messages, w, "plate frequency must be positive, got -1"));
  EXPECT_FALSE(has_message(messages, w, "plate amplitude")) << "the amplitude was fine";
  EXPECT_EQ(w.frame().status.plate_amplitude, amplitude);
  w.send(SetRestitution{{1.5, 0.9, 0.9, 0.9}});
  ASSERT_TRUE(pump(w, [](const Frame& f) { return f.status.refused == 2; }));
}

TEST(Worker, RestartWithANewSeedStartsAFreshRun) {
  Worker w(small_spec(), "", "test", flat_out(), kFiles);
  ASSERT_TRUE(pump(w, [](const Frame& f) { return f.status.tau > 2.0; }));
  w.send(SetRestitution{{0.7, 0.7, 0.7, 0.7}});
  w.send(RestartSeed{42});
  ASSERT_TRUE(pump(w, [](const Frame& f) { return f.status.run_id == 2 && f.has_simulation; }));
  const Frame& f = w.frame();
  EXPECT_EQ(f.spec.run.seed, 42u);
  EXPECT_EQ(f.spec.system.restitution[0], 0.7) << "steered values carry over";
  // The fresh run starts over with its relaxation. (Not "tau < 0 now": the
  // worker runs flat out and may be past the relaxation when the frame is read.)
  ASSERT_GT(f.samples, 0u);
  EXPECT_EQ(f.record->tau[0], -2.0) << "a fresh run's first sample is at -relax_time";
  for (std::size_t k = 0; k < f.samples; ++k) EXPECT_LE(f.record->tau[k], f.status.tau);
  ASSERT_TRUE(pump(w, [](const Frame& g) { return g.status.run_id == 2 && g.status.tau > 1.0; }));

  // A new spec: another number of particles.
  w.send(Restart{small_spec(250), "", "other"});
  ASSERT_TRUE(pump(w, [](const Frame& g) { return g.status.run_id == 3 && g.status.tau > 0.0; }));
  EXPECT_EQ(w.frame().config_source, "other");
  EXPECT_EQ(w.frame().snapshot.species.size(), 250u);
}

TEST(Worker, ABadSpecFailsWithAMessageAndARestartRecovers) {
  Spec bad = small_spec();
  bad.system.particles = 0;
  Worker w(bad, "", "bad", flat_out(), kFiles);
  std::vector<Message> messages;
  ASSERT_TRUE(pump(w, [&](const Frame& f) {
    return f.status.state == RunState::failed && has_message(messages, w, "cannot start");
  }));
  EXPECT_FALSE(w.frame().has_simulation);
  w.send(Play{});  // nothing to play: no crash
  w.send(Restart{small_spec(), "", "good"});
  ASSERT_TRUE(pump(w, [](const Frame& f) { return f.has_simulation && f.status.tau > 0.0; }));
}

// The start's note (here: a bed too dense for the barometric heights, placed
// at even heights) reaches the viewer's log, as `granmix run` prints it.
TEST(Worker, TheStartsNoteIsLogged) {
  Spec dense = small_spec();
  dense.system.particles = 600;
  dense.system.gravity = 1.0;
  dense.system.number_density = 0.3;
  dense.system.box_aspect = {1.0, 1.0, 4.0};
  dense.run.initial_temperature = 1.0;
  Worker w(dense, "", "dense", flat_out(), kFiles);
  std::vector<Message> messages;
  ASSERT_TRUE(pump(w, [&](const Frame& f) {
    return f.has_simulation && has_message(messages, w, "note: the barometric heights");
  }));
  Worker plain(small_spec(), "", "plain", flat_out(), kFiles);
  std::vector<Message> none;
  ASSERT_TRUE(pump(plain, [](const Frame& f) { return f.has_simulation && f.status.tau > 1.0; }));
  EXPECT_FALSE(has_message(none, plain, "note:"));
}

// The amplitude slider's top is the engine's bound for the moving plate
// (max(2 A, 0.5)) and the same finite range for the velocity-kick plane,
// whose engine takes any amplitude.
TEST(Worker, TheAmplitudeSliderEndsAtTheEnginesBoundAndIsFiniteForTheKickPlane) {
  Spec moving = small_spec();
  moving.system.base.amplitude = 0.4;
  Worker w(moving, "", "moving", flat_out(), kFiles);
  ASSERT_TRUE(pump(w, [](const Frame& f) { return f.has_simulation; }));
  EXPECT_DOUBLE_EQ(w.frame().status.max_plate_amplitude, 0.8);
  Spec kick = moving;
  kick.system.base.model = PlateModel::velocity_kick;
  Worker k(kick, "", "kick", flat_out(), kFiles);
  ASSERT_TRUE(pump(k, [](const Frame& f) { return f.has_simulation; }));
  EXPECT_DOUBLE_EQ(k.frame().status.max_plate_amplitude, 0.8);
}

TEST(Worker, SavesTheCurrentStateAndObservablesAsHdf5) {
  const auto dir = std::filesystem::temp_directory_path() / ("granmix_worker_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / "state.h5";
  Worker w(small_spec(), "", "test", flat_out(), kFiles);
  ASSERT_TRUE(pump(w, [](const Frame& f) { return f.status.tau > 3.0; }));
  w.send(SetRestitution{{0.8, 0.85, 0.85, 0.9}});
  w.send(SaveHdf5{file});
  std::vector<Message> messages;
  ASSERT_TRUE(pump(w, [&](const Frame&) { return has_message(messages, w, "wrote"); }));
  ASSERT_TRUE(std::filesystem::exists(file));
  const io::RunOutput back = io::read_run(file);
  EXPECT_FALSE(back.completed);
  EXPECT_GT(back.samples.size(), 5u);
  ASSERT_EQ(back.snapshots.size(), 1u) << "the current state";
  EXPECT_EQ(back.snapshots.back().position.size(), 3u * 400);
  EXPECT_EQ(back.parameter_log.size(), 1u);

  w.send(SaveHdf5{dir / "no" / "such" / "dir" / "x.h5"});
  ASSERT_TRUE(pump(w, [&](const Frame&) { return has_message(messages, w, "HDF5 not written"); }));
  std::filesystem::remove_all(dir);
}

// The worker's simulated time never runs ahead of the requested speed: every
// frame read, from the start until the run is 3 time units in (0.3 s at the
// requested 10 per second, however long a loaded machine takes to get there),
// is checked against the wall time since before the worker was made.
TEST(Worker, FollowsTheRequestedSpeedAndNeverRunsAhead) {
  Worker::Options o = flat_out(500);
  o.flat_out = false;
  o.tau_per_second = 10.0;
  const Spec spec = small_spec();
  // The worker's clock starts when it has built the run, after this.
  const auto t0 = Clock::now();
  Worker w(spec, "", "test", o, kFiles);
  ASSERT_TRUE(pump(w, [&](const Frame& f) {
    // read after the frame was published: a bound the worker must keep
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    const double advanced = f.status.tau + spec.run.relax_time;
    EXPECT_LE(advanced, 10.0 * wall + 1e-6) << "ahead of the requested 10 per second, after " << wall << " s";
    return advanced >= 3.0 || ::testing::Test::HasFailure();
  }, 120s)) << "the run never got 3 time units in";
}

TEST(Worker, ReachesTheEndAndReportsFinished) {
  Worker w(small_spec(200, 5.0), "", "test", flat_out(5000), kFiles);
  ASSERT_TRUE(pump(w, [](const Frame& f) { return f.status.state == RunState::finished; }, 60s));
  EXPECT_EQ(w.frame().status.tau, 5.0);
  EXPECT_EQ(w.frame().status.phase, Phase::finished);
  w.send(Play{});
  std::vector<Message> messages;
  ASSERT_TRUE(pump(w, [&](const Frame&) { return has_message(messages, w, "finished"); }));
}

// The UI's side of the hand-off never waits for the engine, however long a
// batch runs: taking a frame and sending a command return at once.
TEST(Worker, TheReaderNeverWaitsForALongBatch) {
  Worker w(small_spec(2000), "", "test", flat_out(2000), kFiles);
  ASSERT_TRUE(pump(w, [](const Frame& f) { return f.has_simulation && f.status.tau > -1.5; }));
  // A batch of about a second of engine time.
  ASSERT_TRUE(pump(w, [](const Frame& f) { return f.status.events_per_second > 0.0; }));
  const auto long_batch = static_cast<std::uint64_t>(w.frame().status.events_per_second);
  w.send(SetBatch{long_batch});
  ASSERT_TRUE(pump(w, [&](const Frame& f) { return f.status.batch_events == long_batch; }));
  std::this_thread::sleep_for(100ms);
  double worst = 0.0;
  for (int i = 0; i < 200; ++i) {
    const auto t0 = Clock::now();
    w.update();
    w.send(SetSpeed{10.0, true});
    (void)w.take_messages();
    worst = std::max(worst, std::chrono::duration<double>(Clock::now() - t0).count());
    std::this_thread::sleep_for(2ms);
  }
  EXPECT_LT(worst, 0.05) << "the UI waited " << worst << " s for the engine";
  EXPECT_EQ(w.frame().status.batch_events, long_batch);
  // Destroying the worker waits for the current batch only.
}

// Two threads send commands while the reader reads, with restarts and saves
// in between: everything a UI does at once. Mostly for ThreadSanitizer.
TEST(Worker, StressCommandsFromTwoThreadsWhileReading) {
  const auto dir = std::filesystem::temp_directory_path() / ("granmix_worker_stress_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  Worker w(small_spec(300), "", "test", flat_out(1000), kFiles);
  std::atomic<bool> stop{false};
  std::thread commander([&] {
    int k = 0;
    while (!stop.load()) {
      switch (k++ % 7) {
        case 0: w.send(SetBatch{static_cast<std::uint64_t>(200 + 100 * (k % 7))}); break;
        case 1: w.send(SetRestitution{{0.9, 0.9, 0.9, 0.8 + 0.01 * (k % 10)}}); break;
        case 6: w.send(SetTangentialRestitution{{0.1 * (k % 10), 0.0, 0.0, -0.5}}); break;
        case 2: w.send(SetPlate{0.05 + 0.01 * (k % 5), 1.0}); break;
        case 3: w.send(SetSpeed{50.0, k % 4 == 0}); break;
        case 4: w.send(Step{0.1}); break;
        case 5: w.send(Play{}); break;
      }
      std::this_thread::sleep_for(1ms);
    }
  });
  for (int round = 0; round < 3; ++round) {
    w.send(RestartSeed{static_cast<std::uint64_t>(10 + round)});
    w.send(SaveHdf5{dir / ("stress" + std::to_string(round) + ".h5")});
    const std::uint64_t run = static_cast<std::uint64_t>(round) + 2;
    ASSERT_TRUE(pump(w, [&](const Frame& f) { return f.status.run_id == run && f.status.tau > -1.0; }));
  }
  stop = true;
  commander.join();
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace granmix::viewer
