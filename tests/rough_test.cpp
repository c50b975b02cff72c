// Rough spheres that spin and viscoelastic restitution, in whole runs: the
// energy books balance with rotation, the elastic perfectly rough gas keeps
// its energy and shares it equally, checkpoints carry the spins, and the
// smooth constant-restitution path is untouched.
#include <gtest/gtest.h>

#include <cmath>

#include "granmix/simulation.hpp"
#include "test_support.hpp"

namespace granmix {
namespace {

// The vibrated binary mixture, rough at every contact, in a low box so that
// the plate and the lid see many contacts.
Spec rough_vibrated(std::uint64_t seed) {
  Spec spec = test::vibrated_binary(2000, 0.85, seed);
  spec.system.box_aspect = {1.0, 1.0, 0.3};
  spec.system.base.amplitude = 0.3;
  spec.system.base.frequency = 2.0;
  spec.system.tangential_restitution = restitution_from_like({0.2, 0.6});
  spec.system.species[1].inertia = 0.25;
  spec.system.base.tangential_restitution = {0.5, -0.2};
  spec.system.lid_tangential_restitution = 0.3;
  spec.system.lid_restitution = 0.9;
  spec.run.time = 30.0;
  return spec;
}

TEST(RoughSpheres, StartWithTheRotationalTemperatureOfTheTranslation) {
  Simulation sim(rough_vibrated(1));
  ASSERT_TRUE(sim.rotating());
  const Sample& first = sim.samples().front();
  ASSERT_EQ(first.rotational_temperature.size(), 2u);
  // sum I w^2 = 3 N T0 exactly, as sum m v^2 is
  EXPECT_NEAR(sim.rotational_energy() / (1.5 * 2000), 1.0, 1e-12);
  EXPECT_NEAR(first.total_rotational_energy(), first.total_kinetic_energy(), 1e-9 * first.total_kinetic_energy());
}

TEST(RoughSpheres, TheEnergyBalanceIncludesRotationAtPairsPlateAndLid) {
  Simulation sim(rough_vibrated(2));
  sim.advance_to(1e9);
  const Counters& c = sim.counters();
  EXPECT_GT(c.plate_contacts, 1000u);
  EXPECT_GT(c.lid_contacts, 100u);
  EXPECT_NEAR(test::balance_residual(sim), 0.0, 1e-11);
  // without the rotational energy the books would not balance
  const Sample& first = sim.samples().front();
  const Sample& last = sim.samples().back();
  const double translation_only = last.total_kinetic_energy() - first.total_kinetic_energy() -
                                  (last.counters.energy_injected - first.counters.energy_injected) +
                                  (last.counters.energy_dissipated - first.counters.energy_dissipated);
  EXPECT_GT(std::abs(translation_only) / first.total_energy_of_motion(), 1e-3);
}

TEST(RoughSpheres, TheEnergyBalanceHoldsUnderGravityWithTheKickPlane) {
  Spec spec = rough_vibrated(3);
  spec.system.gravity = 0.5;
  spec.system.base.model = PlateModel::velocity_kick;
  Simulation sim(spec);
  sim.advance_to(1e9);
  EXPECT_GT(sim.counters().plate_contacts, 1000u);
  EXPECT_NEAR(test::balance_residual(sim), 0.0, 1e-11);
}

// e = 1, beta = +1 conserves energy collision by collision, while translation
// and rotation exchange it: started without spin (steered in after the
// relaxation), the gas reaches equipartition, T_rot = T_tr.
TEST(RoughSpheres, TheElasticPerfectlyRoughGasKeepsItsEnergyAndReachesEquipartition) {
  Spec spec = test::periodic_gas(1000, 0.05, 1.0, 4);
  spec.run.time = 40.0;
  Simulation sim(spec);
  ASSERT_FALSE(sim.rotating());
  sim.set_tangential_restitution({1.0});
  ASSERT_TRUE(sim.rotating());
  EXPECT_EQ(sim.rotational_energy(), 0.0);  // made rough: from rest
  const double e0 = sim.kinetic_energy();
  sim.advance_to(1e9);
  const Sample& last = sim.samples().back();
  EXPECT_NEAR(last.total_energy_of_motion() / e0, 1.0, 1e-12);
  EXPECT_NEAR(last.counters.energy_dissipated, 0.0, 1e-12 * e0);
  // about 11 collisions per particle: relaxed (T_rot - T_tr decays at
  // 0.54 per collision per particle, Huthmann & Zippelius 1997); the ratio
  // of a finite gas scatters by ~sqrt(2/(3N)) = 2.6%
  EXPECT_GT(sim.counters().pair_collisions, 5000u);
  EXPECT_NEAR(last.rotation_ratio(0), 1.0, 0.1);
  ASSERT_EQ(sim.parameter_log().size(), 1u);
  EXPECT_NE(sim.parameter_log()[0].what.find("tangential restitution"), std::string::npos);
}

TEST(RoughSpheres, AnInelasticRoughGasLosesTheTangentialEnergyToo) {
  Spec smooth = test::periodic_gas(1000, 0.05, 0.95, 5);
  Spec rough = smooth;
  rough.system.tangential_restitution = {0.0};
  Simulation a(smooth), b(rough);
  a.advance_to(1e9);
  b.advance_to(1e9);
  const double lost_smooth = a.counters().energy_dissipated / a.samples().front().total_energy_of_motion();
  const double lost_rough = b.counters().energy_dissipated / b.samples().front().total_energy_of_motion();
  EXPECT_GT(lost_rough, 2.0 * lost_smooth);
  EXPECT_NEAR(test::balance_residual(b), 0.0, 1e-12);
}

// The run to its end in one go, and stopped at tau_stop, checkpointed and
// restored, then run to its end.
struct StraightAndResumed {
  Simulation straight, resumed;
};
StraightAndResumed run_straight_and_resumed(const Spec& spec, double tau_stop) {
  Simulation straight(spec);
  straight.advance_to(1e9);
  Simulation first(spec);
  first.advance_to(tau_stop);
  Simulation resumed = Simulation::restore(spec, first.checkpoint());
  resumed.advance_to(1e9);
  return {std::move(straight), std::move(resumed)};
}

TEST(RoughSpheres, ACheckpointCarriesTheSpinsBitForBit) {
  Spec spec = rough_vibrated(6);
  spec.run.snapshot_interval = 10.0;
  const auto [straight, resumed] = run_straight_and_resumed(spec, 12.3);
  const Snapshot x = straight.snapshot(), y = resumed.snapshot();
  EXPECT_EQ(test::state_hash(x), test::state_hash(y));
  EXPECT_EQ(x.angular_velocity, y.angular_velocity);
  ASSERT_EQ(resumed.stored_snapshots().size(), straight.stored_snapshots().size());
  EXPECT_EQ(resumed.stored_snapshots().back().angular_velocity, straight.stored_snapshots().back().angular_velocity);
}

TEST(RoughSpheres, TangentialRestitutionMinusOneEverywhereIsTheSmoothRunBitForBit) {
  const Spec smooth = test::vibrated_binary(1000, 0.9, 7);
  Spec explicit_smooth = smooth;
  explicit_smooth.system.tangential_restitution = restitution_from_like({-1.0, -1.0});
  explicit_smooth.system.base.tangential_restitution = {-1.0, -1.0};
  explicit_smooth.system.lid_tangential_restitution = -1.0;
  Simulation a(smooth), b(explicit_smooth);
  a.advance_to(1e9);
  b.advance_to(1e9);
  EXPECT_FALSE(b.rotating());
  EXPECT_EQ(a.counters().events, b.counters().events);
  EXPECT_EQ(test::state_hash(a.snapshot()), test::state_hash(b.snapshot()));
  EXPECT_TRUE(a.snapshot().angular_velocity.empty());
  EXPECT_TRUE(a.samples().back().rotational_energy.empty());
}

TEST(RoughSpheres, TheSameSeedGivesTheSmoothRunsPositionsAndVelocitiesAtTheStart) {
  const Spec smooth = test::vibrated_binary(1000, 0.9, 8);
  Spec rough = smooth;
  rough.system.tangential_restitution = restitution_from_like({0.5, 0.5});
  rough.run.relax_time = 0.0;
  Spec smooth_now = smooth;
  smooth_now.run.relax_time = 0.0;
  EXPECT_EQ(test::state_hash(Simulation(smooth_now).snapshot()), test::state_hash(Simulation(rough).snapshot()));
}

TEST(RoughSpheres, ATangentialRestitutionOutsideMinusOneToOneIsRefusedWhenSteered) {
  Simulation sim(test::periodic_gas(200, 0.05, 0.9, 9));
  EXPECT_THROW(sim.set_tangential_restitution({1.5}), std::invalid_argument);
  EXPECT_THROW(sim.set_tangential_restitution({0.1, 0.2}), std::invalid_argument);
  EXPECT_FALSE(sim.rotating());
}

// ---------------------------------------------------------------------------
// Viscoelastic restitution

TEST(ViscoelasticRuns, DeltaZeroIsElastic) {
  Spec spec = test::periodic_gas(500, 0.05, 0.8, 10);
  spec.system.restitution_model = RestitutionModel::viscoelastic;
  spec.system.viscoelastic_delta = 0.0;
  spec.run.time = 20.0;
  Simulation sim(spec);
  const double e0 = sim.kinetic_energy();
  sim.advance_to(1e9);
  EXPECT_GT(sim.counters().pair_collisions, 1500u);
  EXPECT_EQ(sim.counters().energy_dissipated, 0.0);
  EXPECT_NEAR(sim.kinetic_energy() / e0, 1.0, 1e-12);
}

// The energy lost in a collision is (1 - e(g_n)^2) mu g_n^2 / 2 with e from
// the impact speed: a viscoelastic gas cools, the more slowly the colder
// it is (zeta ~ T^(3/5) rather than T^(1/2)).
TEST(ViscoelasticRuns, TheGasCoolsAndTheBooksBalance) {
  Spec spec = test::periodic_gas(1000, 0.05, 0.8, 11);
  spec.system.restitution_model = RestitutionModel::viscoelastic;
  spec.system.viscoelastic_delta = 0.1;  // e ~ 0.88 at the thermal speed
  spec.run.time = 30.0;
  Simulation sim(spec);
  sim.advance_to(1e9);
  const Sample& first = sim.samples().front();
  const Sample& last = sim.samples().back();
  EXPECT_LT(last.total_kinetic_energy(), 0.7 * first.total_kinetic_energy());
  EXPECT_NEAR(test::balance_residual(sim), 0.0, 1e-12);
}

TEST(ViscoelasticRuns, WorkWithRoughSpheresAndAtTheWalls) {
  Spec spec = rough_vibrated(12);
  spec.system.restitution_model = RestitutionModel::viscoelastic;
  spec.system.viscoelastic_delta = 0.08;
  Simulation sim(spec);
  sim.advance_to(1e9);
  EXPECT_GT(sim.counters().plate_contacts, 1000u);
  EXPECT_GT(sim.counters().energy_dissipated, 0.0);
  EXPECT_NEAR(test::balance_residual(sim), 0.0, 1e-11);
}

TEST(ViscoelasticRuns, ACheckpointContinuesBitForBit) {
  Spec spec = test::periodic_gas(500, 0.05, 0.8, 13);
  spec.system.restitution_model = RestitutionModel::viscoelastic;
  spec.system.viscoelastic_delta = 0.1;
  const auto [straight, resumed] = run_straight_and_resumed(spec, 4.5);
  EXPECT_EQ(test::state_hash(straight.snapshot()), test::state_hash(resumed.snapshot()));
}

}  // namespace
}  // namespace granmix
