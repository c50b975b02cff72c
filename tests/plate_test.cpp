// The plate (engine/src/plate.hpp) for both plate models: its surface,
// contacts and rule one by one; then in the vibrated box, the plate never
// lets a particle through and the energy books balance.
#include "plate.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "granmix/simulation.hpp"
#include "test_support.hpp"

namespace granmix {
namespace {

motion::PlateMotion sine(double amplitude, double frequency) {
  motion::PlateMotion m;
  m.amplitude = amplitude;
  m.omega = 2.0 * M_PI * frequency;
  return m;
}

TEST(Plate, TheMovingSurfaceFollowsTheSineAndTheKickPlaneStaysAtZero) {
  const Plate moving(PlateModel::moving, sine(0.1, 1.0)), kick(PlateModel::velocity_kick, sine(0.1, 1.0));
  EXPECT_DOUBLE_EQ(moving.surface(0.25), 0.1);
  EXPECT_EQ(kick.surface(0.25), 0.0);
  EXPECT_EQ(moving.top(), 0.1);
  EXPECT_EQ(kick.top(), 0.0);
  // the kick plane hands out the same velocity as the moving wall has
  EXPECT_EQ(kick.velocity(0.1), moving.velocity(0.1));
  EXPECT_DOUBLE_EQ(moving.velocity(0.0), 0.1 * 2.0 * M_PI);
  EXPECT_EQ(Plate::max_amplitude(PlateModel::moving, 0.1), 0.5);
  EXPECT_EQ(Plate::max_amplitude(PlateModel::moving, 0.4), 0.8);
  EXPECT_EQ(Plate::lowest_surface(PlateModel::moving, 0.4), -0.8);
  EXPECT_TRUE(std::isinf(Plate::max_amplitude(PlateModel::velocity_kick, 0.1)));
  EXPECT_EQ(Plate::lowest_surface(PlateModel::velocity_kick, 0.1), 0.0);
}

// A sphere of radius 0.5 falling from z = 2 at speed 1 without gravity meets
// the kick plane when its bottom reaches z = 0, after 1.5; under gravity g = 2
// the fall z(s) = 2 - s - s^2 = 0.5 gives s = (-1 + sqrt(7)) / 2.
TEST(Plate, TheKickPlaneIsMetWhenTheSpheresBottomReachesZero) {
  const Plate kick(PlateModel::velocity_kick, sine(0.1, 1.0));
  const motion::PlateContact straight = kick.next_contact(0.0, 2.0, -1.0, 0.0, 0.5, 100.0);
  EXPECT_TRUE(straight.contact);
  EXPECT_DOUBLE_EQ(straight.time, 1.5);
  const motion::PlateContact falling = kick.next_contact(0.0, 2.0, -1.0, 2.0, 0.5, 100.0);
  EXPECT_TRUE(falling.contact);
  EXPECT_NEAR(falling.time, 0.5 * (-1.0 + std::sqrt(7.0)), 1e-14);
  const motion::PlateContact rising = kick.next_contact(0.0, 2.0, 1.0, 0.0, 0.5, 100.0);
  EXPECT_FALSE(rising.contact);
  EXPECT_EQ(rising.time, motion::kNever);
}

// The moving wall: the restitution law in its frame. The kick plane: the
// paper's rule, a particle that round-off left inside put back on it, and the
// plate taken at rest when the kick would point into it.
TEST(Plate, EachModelAppliesItsRuleAndBooksTheEnergy) {
  const Plate moving(PlateModel::moving, sine(0.1, 1.0)), kick(PlateModel::velocity_kick, sine(0.1, 1.0));
  const double t = 0.0, v_plate = 0.1 * 2.0 * M_PI, e = 0.8, m = 2.0;
  bool reversed = true;
  double z = 0.6, vz = -1.0;
  const rules::WallExchange x = moving.collide(t, z, vz, m, 0.5, e, reversed);
  EXPECT_FALSE(reversed);
  EXPECT_DOUBLE_EQ(vz - v_plate, -e * (-1.0 - v_plate));
  EXPECT_EQ(z, 0.6);
  EXPECT_NEAR(x.work - x.dissipated, 0.5 * m * (vz * vz - 1.0), 1e-12);
  z = 0.5 - 1e-13;
  vz = -1.0;
  kick.collide(t, z, vz, m, 0.5, e, reversed);
  EXPECT_FALSE(reversed);
  EXPECT_DOUBLE_EQ(vz, -e * (-1.0 - v_plate));
  EXPECT_EQ(z, 0.5);
  // moving down faster than the particle: reversed, the plate at rest
  vz = -0.1;
  kick.collide(0.5, z, vz, m, 0.5, e, reversed);
  EXPECT_TRUE(reversed);
  EXPECT_DOUBLE_EQ(vz, 0.1 * e);
}

// A small, tall box so that many particles meet the plate.
Spec plate_heavy(PlateModel model, double gravity, std::uint64_t seed) {
  Spec spec = test::vibrated_binary(2000, 0.8, seed);
  spec.system.box_aspect = {1.0, 1.0, 0.25};
  spec.system.base.model = model;
  spec.system.base.amplitude = 0.3;
  spec.system.base.frequency = 2.0;
  spec.system.gravity = gravity;
  spec.run.time = 40.0;
  spec.run.sample_interval = 0.25;
  return spec;
}

TEST(MovingPlate, NoParticleIsEverFoundBelowThePlate) {
  Simulation sim(plate_heavy(PlateModel::moving, 0.0, 3));
  double worst = 1.0;
  while (!sim.finished()) {
    sim.advance_to(sim.tau() + 0.25);
    worst = std::min(worst, sim.min_plate_gap());
  }
  EXPECT_GT(sim.counters().plate_contacts, 1000u);
  EXPECT_GT(worst, -1e-9);
}

TEST(MovingPlate, EnergyBalanceHoldsToRoundOff) {
  Simulation sim(plate_heavy(PlateModel::moving, 0.0, 4));
  sim.advance_to(1e9);
  EXPECT_GT(sim.counters().energy_injected, 0.0);
  EXPECT_NEAR(test::balance_residual(sim), 0.0, 1e-11);
}

TEST(MovingPlate, EnergyBalanceHoldsWithGravityIncludingPotentialEnergy) {
  Simulation sim(plate_heavy(PlateModel::moving, 0.5, 5));
  double worst = 1.0;
  while (!sim.finished()) {
    sim.advance_to(sim.tau() + 1.0);
    worst = std::min(worst, sim.min_plate_gap());
  }
  EXPECT_NEAR(test::balance_residual(sim), 0.0, 1e-10);
  EXPECT_GT(worst, -1e-9);
}

TEST(MovingPlate, ThePlateHeatsAGasThatWouldOtherwiseCool) {
  Spec driven = plate_heavy(PlateModel::moving, 0.0, 6);
  Spec still = driven;
  still.system.base.amplitude = 0.0;
  Simulation a(driven), b(still);
  a.advance_to(1e9);
  b.advance_to(1e9);
  EXPECT_GT(a.kinetic_energy(), 1.2 * b.kinetic_energy());
  EXPECT_EQ(b.counters().energy_injected, 0.0);
}

TEST(VelocityKick, BalancesItsBooksAndCountsReversals) {
  Simulation sim(plate_heavy(PlateModel::velocity_kick, 0.0, 7));
  double worst = 1.0;
  while (!sim.finished()) {
    sim.advance_to(sim.tau() + 0.25);
    worst = std::min(worst, sim.min_plate_gap());
  }
  EXPECT_NEAR(test::balance_residual(sim), 0.0, 1e-11);
  EXPECT_GT(sim.counters().kick_reversals, 0u);  // plate speed 3.8 beats slow particles
  EXPECT_GT(worst, -1e-9);
}

TEST(Lid, InelasticLidDissipatesAndElasticLidDoesNot) {
  Spec spec = plate_heavy(PlateModel::moving, 0.0, 8);
  spec.system.restitution = {1, 1, 1, 1};
  spec.system.base.amplitude = 0.0;
  spec.system.base.restitution = {1.0, 1.0};
  Simulation elastic(spec);
  elastic.advance_to(1e9);
  EXPECT_NEAR(elastic.kinetic_energy() / elastic.samples().front().total_kinetic_energy(), 1.0, 1e-12);
  spec.system.lid_restitution = 0.5;
  Simulation lossy(spec);
  lossy.advance_to(1e9);
  EXPECT_GT(lossy.counters().lid_contacts, 100u);
  EXPECT_LT(lossy.kinetic_energy(), 0.9 * lossy.samples().front().total_kinetic_energy());
}

}  // namespace
}  // namespace granmix
