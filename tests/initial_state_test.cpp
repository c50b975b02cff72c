// The initial state (engine/src/initial_state.cpp): zero momentum at the
// asked temperature, placement without overlap up to dense packings, largest
// spheres first, and a clear refusal when nothing fits.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "granmix/simulation.hpp"
#include "initial_state.hpp"
#include "model.hpp"
#include "test_support.hpp"

namespace granmix {
namespace {

using test::periodic_gas;
using ::testing::HasSubstr;

TEST(InitialState, HasZeroMomentumAndExactlyTheInitialTemperature) {
  Spec spec = test::vibrated_binary(5000, 0.9, 8);
  spec.run.initial_temperature = 2.5;
  Simulation sim(spec);
  const Sample& s = sim.samples().front();
  EXPECT_NEAR(s.total_kinetic_energy() / (1.5 * 5000), 2.5, 1e-12);
  for (double p : s.momentum) EXPECT_NEAR(p, 0.0, 1e-9);
}

TEST(InitialState, ASingleParticleMovesAtTheInitialTemperature) {
  // zero total momentum would leave it at rest whatever the temperature
  Spec spec = test::vibrated_binary(1, 0.9, 8);
  spec.run.initial_temperature = 2.5;
  Simulation sim(spec);
  EXPECT_NEAR(sim.samples().front().total_kinetic_energy() / 1.5, 2.5, 1e-12);
}

TEST(InitialState, DenseSystemsArePlacedOnALatticeWithoutOverlap) {
  Spec spec = periodic_gas(2000, 0.95, 1.0, 3);  // packing fraction 0.50, beyond random insertion
  Simulation sim(spec);
  EXPECT_GT(sim.min_gap(), -1e-12);
}

TEST(InitialState, TooDenseToPlaceIsASpecErrorGivingThePackingFraction) {
  Spec spec = periodic_gas(2000, 1.40, 1.0, 3);  // packing fraction 0.733: no FCC lattice fits this box
  try {
    Simulation sim(spec);
    ADD_FAILURE() << "placed";
  } catch (const SpecError& e) {
    EXPECT_THAT(e.what(), HasSubstr("the number density is too high (packing fraction 0.733)"));
  }
}

// The insertion grid's cells were one diameter wide whatever the box:
// (L / sigma)^3 of them, 10^10 for ten particles at n = 1e-9 (out of memory).
TEST(InitialState, TheInsertionGridHasAboutTwoCellsPerParticleInADiluteGas) {
  for (const double density : {1e-9, 1e-6}) {
    Spec spec = periodic_gas(10, density, 1.0, 3);
    const Model model = Model::from_spec(spec);
    const std::array<int, 3> counts = insertion_grid_counts(model, 10);
    EXPECT_LE(static_cast<double>(counts[0]) * counts[1] * counts[2], 20.0) << density;
    for (int d = 0; d < 3; ++d) EXPECT_GE(model.box[d] / counts[d], 1.0) << density;  // at least a diameter
    Simulation sim(spec);
    EXPECT_GT(sim.min_gap(), 0.0);
  }
  // A dense gas keeps cells of about one diameter.
  const Spec dense = periodic_gas(2000, 0.5, 1.0, 3);
  const Model model = Model::from_spec(dense);
  EXPECT_EQ(insertion_grid_counts(model, 2000)[0], static_cast<int>(std::floor(model.box[0])));
}

// A few big spheres among many small ones: placed in the species' order, the
// small ones first, the big ones would find no room long before the gas is
// dense. Largest first, both orders place.
TEST(InitialState, UnequalSizesArePlacedLargestFirstWhateverTheSpeciesOrder) {
  for (const bool small_first : {true, false}) {
    Spec spec = periodic_gas(2000, 0.03, 1.0, 3);  // packing fraction 0.21
    const SpeciesSpec small{"small", 1.0, 1.0, 0.9}, big{"big", 1.0, 5.0, 0.1};
    spec.system.species = small_first ? std::vector<SpeciesSpec>{small, big} : std::vector<SpeciesSpec>{big, small};
    spec.system.restitution = {1.0, 1.0, 1.0, 1.0};
    Simulation sim(spec);
    EXPECT_GT(sim.min_gap(), -1e-12) << small_first;
  }
}

// Under gravity the start is barometric: each species' heights follow
// n_a(z) ~ exp(-m_a g z / T0) between the plate and the lid, so that the
// elastic relaxation finds the gas in equilibrium and does not heat it
// (with heights spread evenly, the fall from the upper box turned T0 = 1
// into T_A = 7.9). Here g = 1, T0 = 5, masses 1 and 0.1: scale heights
// T0 / (m g) of 5 and 50 in a box 37 high. The truncated exponential on
// [0, L] has mean 1/k - L / (e^(kL) - 1) and variance
// 1/k^2 - L^2 e^(kL) / (e^(kL) - 1)^2, k = m g / T0. The overlap check
// rejects more heights near the bottom, where the spheres exclude about 15%
// of the volume (the hard-sphere gas's own profile is flatter there too):
// the mean heights are checked to 5% plus 4 standard errors.
TEST(InitialState, UnderGravityEachSpeciesStartsBarometricAndStaysAtTheAskedTemperature) {
  const double t0 = 5.0;
  Spec spec = test::vibrated_binary(2000, 0.9, 21);
  spec.system.gravity = 1.0;
  spec.system.number_density = 0.01;
  spec.system.box_aspect = {2.0, 2.0, 1.0};
  spec.run.initial_temperature = t0;
  spec.run.relax_time = 40.0;
  spec.run.time = 1.0;
  spec.run.vacf_waiting_times.clear();
  Simulation sim(spec);
  const Snapshot start = sim.snapshot();
  const double bottom = start.plate_height + 0.5, height = start.box[2] - 1.0;  // where centres may go
  for (std::uint8_t a = 0; a < 2; ++a) {
    const double k = spec.system.species[a].mass * spec.system.gravity / spec.run.initial_temperature;
    const double kl = k * height, tail = height / std::expm1(kl);
    const double mean = 1.0 / k - tail;
    const double variance = 1.0 / (k * k) - tail * tail * std::exp(kl);
    double sum = 0.0;
    int count = 0;
    for (std::size_t i = 0; i < start.species.size(); ++i)
      if (start.species[i] == a) sum += start.position[3 * i + 2] - bottom, ++count;
    const double error = std::sqrt(variance / count);
    std::printf("species %d: mean height %.3f, barometric %.3f +- %.3f\n", a, sum / count, mean, error);
    EXPECT_NEAR(sum / count, mean, 0.05 * mean + 4.0 * error) << "species " << int(a);
  }
  // After the relaxation (the last half of it averaged): both at T0 within
  // 4 standard errors of one sample's T_a, T0 sqrt(2 / (3 N_a)).
  sim.advance_to(0.0);
  for (std::size_t a = 0; a < 2; ++a) {
    double sum = 0.0;
    int count = 0;
    for (const Sample& s : sim.samples())
      if (s.tau >= -20.0 && s.tau <= 0.0) sum += s.temperature[a], ++count;
    const double error = t0 * std::sqrt(2.0 / (3.0 * 1000.0));
    std::printf("species %zu: T after the relaxation %.3f (asked %g +- %.3f)\n", a, sum / count, t0, error);
    EXPECT_NEAR(sum / count, t0, 4.0 * error) << "species " << a;
  }
}

// A bed too dense for the barometric heights at T0 starts at uniform heights
// (and falls in the relaxation, which heats it): the start says so, naming
// run.initial_temperature and a value that fits, which the note has tried:
// at it the start is barometric (no note), at half of it it is not.
TEST(InitialState, ABedTooDenseForTheBarometricHeightsSaysSoNamingATemperatureThatFits) {
  Spec spec = test::vibrated_binary(600, 0.9, 5);
  spec.system.gravity = 1.0;
  spec.system.number_density = 0.3;  // uniform heights fit (packing fraction 0.16)
  spec.system.box_aspect = {1.0, 1.0, 4.0};  // a plate of 63 sigma^2: about 10 grains on each sigma^2
  spec.run.initial_temperature = 1.0;        // scale heights 1 and 10 sigma
  const Model model = Model::from_spec(spec);
  const InitialState uniform = make_initial_state(model, spec.run);
  EXPECT_THAT(uniform.note, HasSubstr("the barometric heights at run.initial_temperature = 1 do not fit"));
  EXPECT_THAT(uniform.note, HasSubstr("at heights spread evenly"));
  double fits = 0.0;
  const std::string key = "run.initial_temperature = ";
  const std::size_t at = uniform.note.rfind(key);
  ASSERT_NE(at, std::string::npos) << uniform.note;
  fits = std::stod(uniform.note.substr(at + key.size()));
  EXPECT_THAT(uniform.note, HasSubstr(" fits them"));
  EXPECT_GT(fits, 1.0);
  RunSpec run = spec.run;
  run.initial_temperature = fits;
  EXPECT_EQ(make_initial_state(model, run).note, "") << "at " << fits;
  run.initial_temperature = 0.5 * fits;
  EXPECT_NE(make_initial_state(model, run).note, "") << "at " << 0.5 * fits;
  // The run carries the note to print (granmix run, campaigns).
  EXPECT_EQ(Simulation(spec).start_note(), uniform.note);
  // A gas the barometric heights fit: no note.
  spec.system.number_density = 0.01;
  EXPECT_EQ(Simulation(spec).start_note(), "");
}

}  // namespace
}  // namespace granmix
