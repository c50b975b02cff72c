// The TC model against inelastic collapse (Luding & McNamara, Granular
// Matter 1, 113 (1998)).
#include <gtest/gtest.h>

#include <cmath>

#include "granmix/simulation.hpp"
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
// measured physics: energy and temperature ratio averaged over the second
// half agree within their run-to-run scatter.
TEST(TcModel, HalvingTcDoesNotChangeTheObservables) {
  auto averages = [](double tc) {
    Spec spec = test::vibrated_binary(4000, 0.85, 23);
    spec.system.tc = tc;
    spec.run.time = 100.0;
    Simulation sim(spec);
    sim.advance_to(1e9);
    double energy = 0.0, ratio = 0.0;
    int n = 0;
    for (const Sample& s : sim.samples()) {
      if (s.tau < 50.0) continue;
      energy += test::total_kinetic(s);
      ratio += s.temperature_ratio;
      ++n;
    }
    return std::pair{energy / n, ratio / n};
  };
  const auto [e1, r1] = averages(1e-5);
  const auto [e2, r2] = averages(5e-6);
  EXPECT_NEAR(e2 / e1, 1.0, 0.03);
  EXPECT_NEAR(r2 / r1, 1.0, 0.03);
}

}  // namespace
}  // namespace granmix
