// The vibrated box: the plate never lets a particle through, and the energy
// books balance with every wall model.
#include <gtest/gtest.h>

#include <cmath>

#include "granmix/simulation.hpp"
#include "test_support.hpp"

namespace granmix {
namespace {


// E(t) + U(t) - E(0) - U(0) = injected - dissipated, relative to E(0).
double balance_residual(const Simulation& sim) {
  const Sample& first = sim.samples().front();
  const Sample& last = sim.samples().back();
  const double change =
      last.total_kinetic_energy() + last.potential_energy - first.total_kinetic_energy() - first.potential_energy;
  const double books = (last.counters.energy_injected - first.counters.energy_injected) -
                       (last.counters.energy_dissipated - first.counters.energy_dissipated);
  return (change - books) / first.total_kinetic_energy();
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
  EXPECT_NEAR(balance_residual(sim), 0.0, 1e-11);
}

TEST(MovingPlate, EnergyBalanceHoldsWithGravityIncludingPotentialEnergy) {
  Simulation sim(plate_heavy(PlateModel::moving, 0.5, 5));
  double worst = 1.0;
  while (!sim.finished()) {
    sim.advance_to(sim.tau() + 1.0);
    worst = std::min(worst, sim.min_plate_gap());
  }
  EXPECT_NEAR(balance_residual(sim), 0.0, 1e-10);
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
  EXPECT_NEAR(balance_residual(sim), 0.0, 1e-11);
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
