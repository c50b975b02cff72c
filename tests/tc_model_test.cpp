// The TC model against inelastic collapse (Luding & McNamara, Granular
// Matter 1, 113 (1998)).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "granmix/simulation.hpp"
#include "granmix/statistics.hpp"
#include "test_support.hpp"

namespace granmix {
namespace {

// Strongly inelastic gas in a small vibrated box: clusters at the plate.
Spec collapse_prone(double tc) {
  Spec spec = test::vibrated_binary(3000, 0.8, 17);
  spec.system.number_density = 0.05;
  spec.system.tc = tc;
  spec.run.relax_time = 2.0;
  spec.run.time = 200.0;
  spec.run.vacf_waiting_times.clear();
  return spec;
}

// With the TC model the whole run takes about 0.7 million events; without it,
// four times that leaves it stuck far from the end.
constexpr std::uint64_t kBudget = 3000000;

TEST(TcModel, KeepsAnInelasticRunMovingThroughSimulatedTime) {
  Simulation sim(collapse_prone(1e-5));
  sim.advance_events(kBudget);
  EXPECT_TRUE(sim.finished()) << "stalled at tau = " << sim.tau();
  EXPECT_GT(sim.counters().tc_activations, 0u);
}

// The wall part of the count is a part: some activations at the plate or lid,
// never more than all of them, and pairs make up the rest.
TEST(TcModel, CountsWallActivationsAsAPartOfAll) {
  Simulation sim(collapse_prone(1e-5));
  sim.advance_events(kBudget);
  const Counters& c = sim.counters();
  EXPECT_GT(c.tc_wall_activations, 0u);
  EXPECT_LT(c.tc_wall_activations, c.tc_activations);
  std::printf("TC activations: %llu, of them at the walls %llu (plate contacts %llu, pair collisions %llu)\n",
              static_cast<unsigned long long>(c.tc_activations), static_cast<unsigned long long>(c.tc_wall_activations),
              static_cast<unsigned long long>(c.plate_contacts), static_cast<unsigned long long>(c.pair_collisions));
}

// The check above means something only if the same run without the TC model
// does stall: ever shorter collision sequences eat the event budget while the
// clock hardly moves.
TEST(TcModel, WithoutItTheSameRunStallsInInelasticCollapse) {
  Simulation sim(collapse_prone(0.0));
  sim.advance_events(kBudget);
  EXPECT_FALSE(sim.finished());
  EXPECT_EQ(sim.counters().tc_activations, 0u);
}

// Halving tc changes which rare collisions are made elastic but not the
// measured physics. One run is chaotic, so each tc is run over several seeds
// and the means (energy and temperature ratio over the second half) must agree
// within three combined standard errors, which are themselves small.
TEST(TcModel, HalvingTcDoesNotChangeTheObservables) {
  auto run = [](double tc, std::uint64_t seed) {
    Spec spec = test::vibrated_binary(3000, 0.85, seed);
    spec.system.tc = tc;
    spec.run.time = 100.0;
    Simulation sim(spec);
    sim.advance_to(1e9);
    double energy = 0.0, ratio = 0.0;
    int n = 0;
    for (const Sample& s : sim.samples()) {
      if (s.tau < 50.0) continue;
      energy += s.total_kinetic_energy() / sim.samples().front().total_kinetic_energy();
      ratio += s.temperature_ratio;
      ++n;
    }
    return std::pair{energy / n, ratio / n};
  };
  std::vector<double> energy[2], ratio[2];
  const double tcs[2] = {1e-5, 5e-6};
  for (int k = 0; k < 2; ++k) {
    for (std::uint64_t seed = 40; seed < 45; ++seed) {
      const auto [e, r] = run(tcs[k], seed);
      energy[k].push_back(e);
      ratio[k].push_back(r);
    }
  }
  const Estimate e1 = mean_and_error(energy[0]), e2 = mean_and_error(energy[1]);
  const Estimate r1 = mean_and_error(ratio[0]), r2 = mean_and_error(ratio[1]);
  EXPECT_LT(std::abs(e1.mean - e2.mean), 3.0 * std::hypot(e1.error, e2.error));
  EXPECT_LT(std::abs(r1.mean - r2.mean), 3.0 * std::hypot(r1.error, r2.error));
  EXPECT_LT(r1.error / r1.mean, 0.02);  // the comparison is sharp enough to mean something
  EXPECT_LT(e1.error / e1.mean, 0.02);
}

}  // namespace
}  // namespace granmix
