// Grains carried by the plate: they come to rest on it, ride it exactly and
// leave it when it pulls away faster than gravity (engine.cpp, "Riding the
// plate"; docs/model.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "granmix/simulation.hpp"
#include "test_support.hpp"

namespace granmix {
namespace {

constexpr double kPi = std::numbers::pi;

// One ball of diameter 1 and mass 1 in a box 10 x 10 x 10 above a plate
// z_b = A sin(2 pi f t), gravity g, plate restitution e_w; the run starts
// with the plate moving (no relaxation), so that tau is the plate's clock.
Spec bouncing_ball(double gamma, double frequency, double e_wall, std::uint64_t seed) {
  Spec spec = default_binary_spec();
  SystemSpec& sys = spec.system;
  sys.particles = 1;
  sys.number_density = 1e-3;
  sys.species = {SpeciesSpec{"A", 1.0, 1.0, 1.0}};
  sys.restitution = {0.9};
  sys.gravity = 1.0;
  const double omega = 2.0 * kPi * frequency;
  sys.base.frequency = frequency;
  sys.base.amplitude = gamma * sys.gravity / (omega * omega);
  sys.base.restitution = {e_wall};
  spec.run.seed = seed;
  spec.run.relax_time = 0.0;
  spec.run.time = 400.0 / frequency;
  spec.run.sample_interval = 1.0 / frequency;
  spec.run.vacf_waiting_times.clear();
  return spec;
}

// Events run while the simulated time advances by `periods` plate periods.
std::uint64_t events_over(Simulation& sim, double periods) {
  const std::uint64_t before = sim.counters().events;
  sim.advance_to(sim.tau() + periods / sim.spec().system.base.frequency);
  return sim.counters().events - before;
}

// Below Gamma = 1 (A omega^2 = 0.8 g) and with e_w = 0.5 the ball comes to
// rest on the plate and rides it: after that it costs only the cell
// crossings of its horizontal drift. With rest_speed = 0 (no riding) the TC
// model keeps it bouncing at a height that no longer shrinks, some 1/tc
// contacts per unit time (the 54 million contacts in 200 time units).
TEST(RidingThePlate, ABallBelowGammaOneComesToRestAndCostsFewEventsPerPeriod) {
  Simulation sim(bouncing_ball(0.8, 0.45, 0.5, 3));
  sim.advance_to(50.0 / 0.45);
  EXPECT_EQ(sim.counters().takeoffs, 0u);
  ASSERT_GE(sim.counters().rides, 1u);
  const std::uint64_t events = events_over(sim, 100.0);
  std::printf("events per period at rest: %.2f (plate contacts %llu)\n", static_cast<double>(events) / 100.0,
              static_cast<unsigned long long>(sim.counters().plate_contacts));
  EXPECT_LE(events, 100u * 4u);
  EXPECT_NEAR(sim.min_plate_gap(), 0.0, 1e-12);

  EXPECT_LT(sim.counters().events, 1000u);

  Spec bouncing = bouncing_ball(0.8, 0.45, 0.5, 3);
  bouncing.system.base.rest_speed = 0.0;
  Simulation crawling(bouncing);
  crawling.advance_events(300000);
  EXPECT_LT(crawling.tau(), 50.0 / 0.45);
}

// The completely inelastic bouncing ball (Mehta & Luck, Phys. Rev. Lett. 65,
// 393 (1990)). With e_w = 0 every flight starts at rest on the plate, at the
// phase phi_0 where the plate's deceleration reaches g, A omega^2 sin(phi_0)
// = g, i.e. sin(phi_0) = 1/Gamma. In the plate's phase x = omega t the ball
// then flies as
//   z(x) = A [sin(phi_0) + (x - phi_0) cos(phi_0) - (x - phi_0)^2 / (2 Gamma)]
// and lands at the first psi > 0 where z meets the plate:
//   F(psi) = sin(phi_0) + psi cos(phi_0) - psi^2 / (2 Gamma) - sin(phi_0 + psi) = 0.
// If it lands where the plate holds it (sin(phi_0 + psi) < 1/Gamma) before
// the next phi_0 + 2 pi, it sticks and takes off again at phi_0 + 2 pi: the
// period-1 orbit, reached after the first landing and stable because sticking
// forgets the flight (their "locked" orbits). At Gamma = 2: phi_0 = pi/6,
// psi = 4.6588514757 (0.7415 periods), landing at phase 5.1824502513, where
// sin = -0.889 < 1/2. psi is found here by bisection of F, independently of
// the engine's search.
double inelastic_flight(double gamma) {
  const double phi0 = std::asin(1.0 / gamma);
  auto f = [&](double psi) {
    return std::sin(phi0) + psi * std::cos(phi0) - psi * psi / (2.0 * gamma) - std::sin(phi0 + psi);
  };
  double lo = 1e-3, hi = lo;
  while (f(hi + 1e-3) > 0.0) hi += 1e-3;  // F > 0 from the takeoff to the landing
  hi += 1e-3;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(RidingThePlate, TheCompletelyInelasticBallFollowsMehtaAndLucksPeriodOneOrbit) {
  const double gamma = 2.0, frequency = 1.0;
  const double omega = 2.0 * kPi * frequency;
  const double phi0 = std::asin(1.0 / gamma);
  const double psi = inelastic_flight(gamma);
  ASSERT_NEAR(psi, 4.6588514757, 1e-9);
  Spec spec = bouncing_ball(gamma, frequency, 0.0, 5);
  spec.run.time = 60.0;
  Simulation sim(spec);
  std::vector<double> takeoffs, landings;
  std::uint64_t contacts_on_orbit = 0;
  while (!sim.finished()) {
    const Counters before = sim.counters();
    sim.advance_events(1);
    if (sim.counters().takeoffs > before.takeoffs) takeoffs.push_back(sim.tau());
    if (sim.counters().rides > before.rides) landings.push_back(sim.tau());
    if (!takeoffs.empty()) contacts_on_orbit += sim.counters().plate_contacts - before.plate_contacts;
  }
  // the first landing ends the drop from the start; every later one a flight
  ASSERT_GE(landings.size(), 50u);
  ASSERT_GE(takeoffs.size(), 50u);
  double worst_takeoff = 0.0, worst_flight = 0.0;
  for (std::size_t k = 0; k + 1 < takeoffs.size(); ++k) {
    // every takeoff at phi_0 of its own cycle, one cycle after the previous
    const double phase = omega * takeoffs[k];
    const double cycles = std::round((phase - phi0) / (2.0 * kPi));
    worst_takeoff = std::max(worst_takeoff, std::abs(phase - phi0 - 2.0 * kPi * cycles));
    if (k > 0) {
      EXPECT_NEAR(takeoffs[k] - takeoffs[k - 1], 1.0 / frequency, 1e-12);
    }
    // the next landing ends its flight
    const double landing = landings[k + 1];
    ASSERT_GT(landing, takeoffs[k]);
    ASSERT_LT(landing, takeoffs[k + 1]);
    worst_flight = std::max(worst_flight, std::abs(omega * (landing - takeoffs[k]) - psi));
  }
  std::printf("%zu takeoffs: phase off phi_0 by at most %.2e rad, flight off psi by at most %.2e rad\n",
              takeoffs.size(), worst_takeoff, worst_flight);
  // Takeoffs to round-off; landings to the contact search's tolerance (a gap
  // of 1e-11 sigma, here 1.6e-11 time units at the landing speed).
  EXPECT_LT(worst_takeoff, 1e-12);
  EXPECT_LT(worst_flight, 2e-10);
  // once on the orbit, every plate contact is a landing that sticks
  EXPECT_EQ(contacts_on_orbit, landings.size() - 1);
}

// A monolayer: 60 spheres of diameter 1 on a plate 12 x 12 (a third of it
// covered) under g = 1, pair and plate restitution 0.8, plate frequency
// 0.45, amplitude for the given Gamma.
Spec monolayer(double gamma, std::uint64_t seed) {
  Spec spec = bouncing_ball(gamma, 0.45, 0.8, seed);
  SystemSpec& sys = spec.system;
  sys.particles = 60;
  sys.box_aspect = {1.0, 1.0, 0.75};
  sys.number_density = 60.0 / (12.0 * 12.0 * 9.0);
  sys.restitution = {0.8};
  return spec;
}

// Mean height of the spheres' bottoms above the plate's surface.
double mean_lift(const Simulation& sim) {
  const Snapshot s = sim.snapshot();
  double sum = 0.0;
  for (std::size_t i = 0; i < s.species.size(); ++i) sum += s.position[3 * i + 2] - 0.5 - s.plate_height;
  return sum / static_cast<double>(s.species.size());
}

// At Gamma = 0.8 the layer comes to rest on the plate: every grain rides,
// the horizontal collisions between them die out as the layer cools, and a
// period costs less than an event per grain.
TEST(RidingThePlate, AMonolayerBelowGammaOneSettlesAndStopsCostingEvents) {
  Simulation sim(monolayer(0.8, 7));
  std::vector<double> per_grain;
  for (int block = 0; block < 8; ++block)
    per_grain.push_back(static_cast<double>(events_over(sim, 25.0)) / (25.0 * 60.0));
  for (double e : per_grain) std::printf("%.3g ", e);
  std::printf("events per grain per period, 25 periods each; %llu riding, lift %.3g\n",
              static_cast<unsigned long long>(sim.samples().back().riding), mean_lift(sim));
  EXPECT_EQ(sim.samples().back().riding, 60u);
  EXPECT_LT(per_grain.back(), 1.0);
  EXPECT_LT(per_grain.back(), 0.1 * per_grain.front());
  EXPECT_NEAR(mean_lift(sim), 0.0, 1e-9);
}

// At Gamma = 3 the same layer is thrown up every cycle: it stays fluid.
TEST(RidingThePlate, AMonolayerAtGammaThreeFluidises) {
  Simulation sim(monolayer(3.0, 7));
  sim.advance_to(100.0 / 0.45);
  double lift = 0.0, riding = 0.0;
  int n = 0;
  for (const Sample& s : sim.samples()) {
    if (s.tau < 50.0 / 0.45) continue;
    riding += static_cast<double>(s.riding) / 60.0;
    ++n;
  }
  for (int k = 0; k < 40; ++k) {
    sim.advance_to(sim.tau() + 0.37);
    lift += mean_lift(sim) / 40.0;
  }
  std::printf("Gamma = 3: mean lift %.3g, riding at the samples (phase 0) %.3g, events %llu\n", lift,
              riding / n, static_cast<unsigned long long>(sim.counters().events));
  EXPECT_GT(lift, 0.5);
  EXPECT_LT(riding / n, 0.1);
}

// A bed a few layers deep: 400 spheres on a plate 10 x 10 under g = 1, pair
// restitution 0.8 and a nearly dead plate (e_w = 0.1), Gamma = 2 at f = 1.
// Grains ride, are hit while riding (held by the plate or knocked off) and
// take off every cycle.
Spec shallow_bed(std::uint64_t seed) {
  Spec spec = bouncing_ball(2.0, 1.0, 0.1, seed);
  SystemSpec& sys = spec.system;
  sys.particles = 400;
  sys.box_aspect = {1.0, 1.0, 2.0};
  sys.number_density = 400.0 / (10.0 * 10.0 * 20.0);
  sys.restitution = {0.8};
  spec.run.time = 30.0;
  spec.run.sample_interval = 0.25;
  return spec;
}

// Smallest surface gap over all pairs of a snapshot (periodic in x and y),
// every pair tried: the neighbour grid's own check (min_gap) would miss an
// overlap with a grain kept in the wrong cell.
double smallest_gap(const Snapshot& s, double diameter) {
  double gap = 1e9;
  const std::size_t n = s.species.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      double d2 = 0.0;
      for (int d = 0; d < 3; ++d) {
        double dx = s.position[3 * i + d] - s.position[3 * j + d];
        if (d < 2) dx -= s.box[d] * std::round(dx / s.box[d]);
        d2 += dx * dx;
      }
      gap = std::min(gap, std::sqrt(d2) - diameter);
    }
  return gap;
}

// The books balance with the plate's work on the riders and their held
// collisions counted, no sphere overlaps another or sinks into the plate, and
// the horizontal momentum (which only pair collisions change) stays zero.
TEST(RidingThePlate, ABedBalancesItsEnergyWithRidingGrainsAndNeverOverlaps) {
  Simulation sim(shallow_bed(11));
  double worst_gap = 1.0, worst_plate = 1.0, worst_momentum = 0.0, worst_balance = 0.0;
  std::uint64_t riding_samples = 0;
  while (!sim.finished()) {
    sim.advance_to(sim.tau() + 0.25);
    worst_gap = std::min({worst_gap, sim.min_gap(), smallest_gap(sim.snapshot(), 1.0)});
    worst_plate = std::min(worst_plate, sim.min_plate_gap());
    const Sample& s = sim.samples().back();
    worst_momentum = std::max({worst_momentum, std::abs(s.momentum[0]), std::abs(s.momentum[1])});
    worst_balance = std::max(worst_balance, std::abs(test::balance_residual(sim)));
    riding_samples += s.riding;
  }
  const Counters& c = sim.counters();
  std::printf("rides %llu, takeoffs %llu, plate contacts %llu, pair collisions %llu, events %llu; "
              "balance %.2e, gaps %.2e %.2e, momentum %.2e\n",
              static_cast<unsigned long long>(c.rides), static_cast<unsigned long long>(c.takeoffs),
              static_cast<unsigned long long>(c.plate_contacts), static_cast<unsigned long long>(c.pair_collisions),
              static_cast<unsigned long long>(c.events), worst_balance, worst_gap, worst_plate, worst_momentum);
  EXPECT_GT(c.rides, 1000u);
  EXPECT_GT(c.takeoffs, 500u);
  EXPECT_GT(riding_samples, 0u);
  EXPECT_LT(worst_balance, 1e-10);
  EXPECT_GT(worst_gap, -1e-9);
  EXPECT_GT(worst_plate, -1e-9);
  EXPECT_LT(worst_momentum, 1e-9);
}

// A checkpoint taken while grains ride (and one of them is mid-way through
// its events) continues bit for bit as the run that was never stopped.
TEST(RidingThePlate, ACheckpointTakenMidRideContinuesBitForBit) {
  Spec spec = shallow_bed(13);
  spec.run.time = 12.0;
  Simulation whole(spec);
  whole.advance_to(1e9);
  Simulation first(spec);
  first.advance_to(6.0);
  while (first.riding() < 5) first.advance_events(97);
  const std::size_t riding = first.riding();
  Simulation second = Simulation::restore(spec, first.checkpoint());
  EXPECT_EQ(second.riding(), riding);
  second.advance_to(1e9);
  EXPECT_EQ(test::state_hash(second.snapshot()), test::state_hash(whole.snapshot()));
  EXPECT_EQ(second.counters().events, whole.counters().events);
  EXPECT_EQ(second.counters().rides, whole.counters().rides);
  EXPECT_EQ(second.counters().energy_injected, whole.counters().energy_injected);
  ASSERT_EQ(second.samples().size(), whole.samples().size());
  EXPECT_EQ(second.samples().back().potential_energy, whole.samples().back().potential_energy);
}

}  // namespace
}  // namespace granmix
