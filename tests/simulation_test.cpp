// The run protocol (engine/src/simulation.cpp): the same spec and seed give
// the same trajectory in any batches, the relaxation and the sampling grid,
// steering between batches, checkpoints and snapshots.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "granmix/simulation.hpp"
#include "test_support.hpp"

namespace granmix {
namespace {

TEST(Determinism, SameSpecAndSeedGiveTheSameTrajectoryBitForBit) {
  const Spec spec = test::vibrated_binary(2000, 0.85, 99);
  Simulation a(spec), b(spec);
  a.advance_to(20.0);
  b.advance_to(20.0);
  EXPECT_EQ(test::state_hash(a.snapshot()), test::state_hash(b.snapshot()));
  EXPECT_EQ(a.counters().events, b.counters().events);
}

TEST(Determinism, AnotherSeedGivesAnotherTrajectory) {
  Simulation a(test::vibrated_binary(2000, 0.85, 1)), b(test::vibrated_binary(2000, 0.85, 2));
  a.advance_to(5.0);
  b.advance_to(5.0);
  EXPECT_NE(test::state_hash(a.snapshot()), test::state_hash(b.snapshot()));
}

TEST(Determinism, BatchSizesDoNotChangeTheTrajectory) {
  Spec spec = test::vibrated_binary(1000, 0.9, 4);
  spec.run.time = 15.0;
  Simulation a(spec), b(spec);
  a.advance_to(spec.run.time);
  while (!b.finished()) b.advance_events(777);  // batches end between events
  EXPECT_EQ(test::state_hash(a.snapshot()), test::state_hash(b.snapshot()));
}

// advance(target, budget) stops at whichever bound comes first: short of the
// target when the budget runs out, exactly at it otherwise, and the same
// trajectory as one call to advance_to.
TEST(Determinism, AdvanceStopsAtTheTargetOrTheBudgetWhicheverComesFirst) {
  Spec spec = test::vibrated_binary(1000, 0.9, 5);
  Simulation a(spec), b(spec);
  a.advance_to(3.0);
  const std::uint64_t needed = a.counters().events;
  EXPECT_EQ(b.advance(3.0, needed / 2), needed / 2);
  EXPECT_LT(b.tau(), 3.0);
  std::uint64_t more = 0, got = 0;
  while ((got = b.advance(3.0, 1000)) == 1000) more += got;  // a batch cut short: there
  more += got;
  EXPECT_EQ(needed / 2 + more, needed);
  EXPECT_EQ(b.tau(), a.tau()) << "the same clock as advance_to";
  EXPECT_NEAR(b.tau(), 3.0, 1e-12);
  EXPECT_EQ(b.advance(3.0, 1000), 0u) << "never past the target";
  EXPECT_EQ(test::state_hash(a.snapshot()), test::state_hash(b.snapshot()));
}

TEST(Determinism, AdvanceWithNoBudgetATargetInThePastOrAfterTheEndDoesNothing) {
  Spec spec = test::vibrated_binary(500, 0.9, 6);
  spec.run.time = 2.0;
  spec.run.vacf_waiting_times.clear();
  Simulation sim(spec);
  sim.advance_to(1.0);
  const std::uint64_t events = sim.counters().events;
  const double tau = sim.tau();
  EXPECT_EQ(sim.advance(2.0, 0), 0u);
  EXPECT_EQ(sim.advance(0.5, 1000), 0u);
  EXPECT_EQ(sim.counters().events, events);
  EXPECT_EQ(sim.tau(), tau);
  while (sim.advance(1e9, 100000) == 100000) {
  }
  EXPECT_TRUE(sim.finished());
  EXPECT_EQ(sim.advance(1e9, 1000), 0u);
}

TEST(RunProtocol, TauIsNegativeDuringRelaxationAndRelaxationIsElastic) {
  Spec spec = test::vibrated_binary(2000, 0.8, 6);
  spec.run.relax_time = 10.0;
  Simulation sim(spec);
  EXPECT_DOUBLE_EQ(sim.tau(), -10.0);
  EXPECT_EQ(sim.phase(), Phase::relaxation);
  const double e0 = sim.kinetic_energy();
  sim.advance_to(-1.0);
  EXPECT_GT(sim.counters().pair_collisions, 100u);
  EXPECT_NEAR(sim.kinetic_energy() / e0, 1.0, 1e-12);
  sim.advance_to(5.0);
  EXPECT_EQ(sim.phase(), Phase::inelastic);
  EXPECT_LT(sim.kinetic_energy(), e0);
}

TEST(RunProtocol, SamplesSitOnTheSamplingGrid) {
  Spec spec = test::vibrated_binary(500, 0.9, 6);
  spec.run.relax_time = 2.0;
  spec.run.time = 5.0;
  spec.run.sample_interval = 0.5;
  spec.run.vacf_waiting_times = {1.0};
  Simulation sim(spec);
  sim.advance_to(1e9);
  ASSERT_EQ(sim.samples().size(), 15u);  // tau = -2, -1.5, ..., 5
  EXPECT_DOUBLE_EQ(sim.samples().front().tau, -2.0);
  EXPECT_DOUBLE_EQ(sim.samples().back().tau, 5.0);
  EXPECT_TRUE(sim.finished());
}

// The times in the output are the grid's, k * interval as a script computes
// them: tau = now - relax_time rounds them (11.3 - 10 = 1.2999999999999998,
// where 1 * 1.3 is 1.3).
TEST(RunProtocol, SampleAndSnapshotTimesAreExactMultiplesOfTheirIntervals) {
  Spec spec = test::vibrated_binary(300, 0.9, 6);
  spec.run.relax_time = 10.0;
  spec.run.time = 6.0;
  spec.run.sample_interval = 0.1;
  spec.run.snapshot_interval = 1.3;
  spec.run.vacf_waiting_times = {1.0};
  Simulation sim(spec);
  sim.advance_to(1e9);
  const std::vector<Sample>& samples = sim.samples();
  ASSERT_EQ(samples.size(), 161u);  // tau = -10, -9.9, ..., 6
  for (std::size_t k = 0; k < samples.size(); ++k)
    EXPECT_EQ(samples[k].tau, static_cast<double>(static_cast<long>(k) - 100) * 0.1) << k;
  ASSERT_EQ(sim.stored_snapshots().size(), 5u);  // tau = 0, 1.3, 2.6, 3.9, 5.2
  for (std::size_t k = 0; k < 5; ++k) EXPECT_EQ(sim.stored_snapshots()[k].tau, static_cast<double>(k) * 1.3) << k;
}

TEST(Steering, RestitutionChangeIsAppliedAndLogged) {
  Simulation sim(test::vibrated_binary(1000, 0.9, 2));
  sim.advance_to(5.0);
  sim.set_restitution(restitution_from_like({0.8, 0.8}));
  ASSERT_EQ(sim.parameter_log().size(), 1u);
  EXPECT_DOUBLE_EQ(sim.parameter_log()[0].tau, 5.0);
  EXPECT_EQ(sim.parameters().restitution[0], 0.8);
  EXPECT_EQ(sim.parameters().plate_restitution, (std::vector<double>{0.8, 0.8}));  // follows e_aa
  EXPECT_EQ(sim.spec().system.restitution[0], 0.9);  // the spec stays as started
  EXPECT_THROW(sim.set_restitution({1.2, 1, 1, 1}), std::invalid_argument);
  EXPECT_EQ(sim.parameters().restitution[0], 0.8);
}

TEST(Steering, PlateChangeWaitsForTheNextUpwardZeroCrossing) {
  Simulation sim(test::vibrated_binary(1000, 0.9, 2));
  sim.advance_to(5.3);  // phase 0.3 of a period of 1
  sim.set_plate(0.2, 1.0);
  sim.advance_to(5.9);
  EXPECT_EQ(sim.parameters().plate_amplitude, 0.1);
  sim.advance_to(6.2);
  EXPECT_EQ(sim.parameters().plate_amplitude, 0.2);
  EXPECT_EQ(sim.spec().system.base.amplitude, 0.1);
  EXPECT_EQ(with_parameters(sim.spec(), sim.parameters()).system.base.amplitude, 0.2);
  ASSERT_EQ(sim.parameter_log().size(), 1u);
  EXPECT_NEAR(sim.parameter_log()[0].tau, 6.0, 1e-9);
  EXPECT_GT(sim.min_plate_gap(), -1e-9);
}

// max_plate_amplitude is the bound set_plate enforces: the moving plate
// takes it and refuses just above it; the kick plane has none.
TEST(Steering, TheLargestAmplitudeIsTheOneSetPlateAccepts) {
  Spec spec = test::vibrated_binary(1000, 0.9, 2);
  spec.system.base.amplitude = 0.4;
  Simulation moving(spec);
  const double top = moving.max_plate_amplitude();
  EXPECT_DOUBLE_EQ(top, 0.8);  // room kept below z = 0: max(2 A, 0.5)
  EXPECT_NO_THROW(moving.set_plate(top, 1.0));
  EXPECT_THROW(moving.set_plate(top * (1.0 + 1e-12), 1.0), std::invalid_argument);
  spec.system.base.model = PlateModel::velocity_kick;
  EXPECT_TRUE(std::isinf(Simulation(spec).max_plate_amplitude()));
}

TEST(Steering, VelocityKickPlateTakesAnyAmplitude) {
  Spec spec = test::vibrated_binary(1000, 0.9, 2);
  spec.system.base.model = PlateModel::velocity_kick;
  Simulation sim(spec);
  sim.advance_to(1.0);
  EXPECT_NO_THROW(sim.set_plate(0.5, 2.0));
  EXPECT_THROW(sim.set_plate(-0.1, 1.0), std::invalid_argument);
}

TEST(Checkpoint, RestoredRunContinuesBitForBit) {
  Spec spec = test::vibrated_binary(1500, 0.85, 31);
  spec.run.time = 30.0;
  spec.run.snapshot_interval = 10.0;
  Simulation whole(spec);
  whole.advance_to(1e9);

  Simulation first(spec);
  first.advance_to(12.3);
  first.set_plate(0.15, 1.0);  // a pending steering change must survive too
  const std::vector<std::uint8_t> bytes = first.checkpoint();
  Simulation second = Simulation::restore(spec, bytes);
  Simulation untouched = std::move(first);
  untouched.advance_to(1e9);
  second.advance_to(1e9);
  EXPECT_EQ(test::state_hash(second.snapshot()), test::state_hash(untouched.snapshot()));
  EXPECT_EQ(second.counters().events, untouched.counters().events);
  ASSERT_EQ(second.samples().size(), untouched.samples().size());
  EXPECT_EQ(second.samples().back().kinetic_energy, untouched.samples().back().kinetic_energy);
  EXPECT_EQ(second.stored_snapshots().size(), 4u);
  EXPECT_EQ(second.parameter_log().size(), 1u);
  EXPECT_NE(test::state_hash(whole.snapshot()), test::state_hash(second.snapshot()));  // it was steered
}

TEST(Checkpoint, UnsteeredRestoreEqualsAnUninterruptedRun) {
  Spec spec = test::vibrated_binary(1500, 0.85, 32);
  spec.run.time = 20.0;
  Simulation whole(spec);
  whole.advance_to(1e9);
  Simulation part(spec);
  part.advance_events(123457);  // stop between two events, anywhere
  Simulation rest = Simulation::restore(spec, part.checkpoint());
  rest.advance_to(1e9);
  EXPECT_EQ(test::state_hash(rest.snapshot()), test::state_hash(whole.snapshot()));
  EXPECT_EQ(rest.vacf().raw, whole.vacf().raw);
}

TEST(Checkpoint, DamagedOrForeignCheckpointIsASpecError) {
  Spec spec = test::vibrated_binary(500, 0.9, 33);
  Simulation sim(spec);
  std::vector<std::uint8_t> bytes = sim.checkpoint();
  bytes.resize(bytes.size() / 2);
  EXPECT_THROW(Simulation::restore(spec, bytes), SpecError);
  Spec other = spec;
  other.system.particles = 600;
  EXPECT_THROW(Simulation::restore(other, sim.checkpoint()), SpecError);
}

// A checkpoint of an older state layout is refused by name, never misread.
TEST(Checkpoint, OlderFormatIsRefusedNamingItsVersion) {
  Spec spec = test::vibrated_binary(500, 0.9, 34);
  Simulation sim(spec);
  std::vector<std::uint8_t> bytes = sim.checkpoint();
  const std::string current = "granmix-checkpoint-v11";
  auto at = std::search(bytes.begin(), bytes.end(), current.begin(), current.end());
  ASSERT_NE(at, bytes.end());
  // the same length as the current name (the archive stores its length): v01 ... v09, v10
  for (char older : {'1', '2', '3', '4', '5', '6', '7', '8', '9'}) {
    at[current.size() - 2] = '0';
    at[current.size() - 1] = older;
    try {
      Simulation::restore(spec, bytes);
      FAIL() << "an older checkpoint was accepted";
    } catch (const SpecError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("granmix-checkpoint-v0") + older + " is from another version"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(Snapshot, FillingAGivenSnapshotGivesTheSameAsANewOne) {
  Simulation sim(test::vibrated_binary(500, 0.9, 17));
  sim.advance_to(0.5);
  Snapshot reused = sim.snapshot();
  sim.advance_to(1.0);
  sim.snapshot(reused);
  const Snapshot fresh = sim.snapshot();
  EXPECT_EQ(reused.tau, fresh.tau);
  EXPECT_EQ(reused.position, fresh.position);
  EXPECT_EQ(reused.velocity, fresh.velocity);
  EXPECT_EQ(reused.species, fresh.species);
  EXPECT_EQ(reused.plate_height, fresh.plate_height);
}

}  // namespace
}  // namespace granmix
