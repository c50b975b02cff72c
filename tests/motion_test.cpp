// Time to contact: pairs, cell faces under gravity, and the moving plate.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "motion.hpp"
#include "random.hpp"

namespace granmix {
namespace {

using motion::kNever;

TEST(PairContact, HeadOnApproachMeetsAtTheAnalyticTime) {
  const double dr[3] = {3.0, 0.0, 0.0}, dv[3] = {-2.0, 0.0, 0.0};
  EXPECT_DOUBLE_EQ(motion::pair_contact_time(dr, dv, 1.0), 1.0);  // gap 2 closed at speed 2
}

TEST(PairContact, OffsetLineMissesWhenImpactParameterExceedsContact) {
  const double dr[3] = {3.0, 1.01, 0.0}, dv[3] = {-1.0, 0.0, 0.0};
  EXPECT_EQ(motion::pair_contact_time(dr, dv, 1.0), kNever);
}

TEST(PairContact, SeparatingSpheresNeverMeet) {
  const double dr[3] = {1.5, 0.0, 0.0}, dv[3] = {0.1, 0.0, 0.0};
  EXPECT_EQ(motion::pair_contact_time(dr, dv, 1.0), kNever);
}

TEST(PairContact, OverlapByRoundOffWhileApproachingCollidesNow) {
  const double dr[3] = {1.0 - 1e-14, 0.0, 0.0}, dv[3] = {-1.0, 0.0, 0.0};
  EXPECT_EQ(motion::pair_contact_time(dr, dv, 1.0), 0.0);
}

TEST(PairContact, GrazingContactIsAccurate) {
  // impact parameter b = 0.999: contact at x = sqrt(1 - b^2)
  const double b = 0.999;
  const double dr[3] = {10.0, b, 0.0}, dv[3] = {-1.0, 0.0, 0.0};
  EXPECT_NEAR(motion::pair_contact_time(dr, dv, 1.0), 10.0 - std::sqrt(1 - b * b), 1e-12);
}

TEST(PairContact, SeparatingSpheresThatOverlapNeverMeet) {
  // overlap by round-off but moving apart: not a collision (the order of the
  // selects in the branch-free form decides this)
  const double dr[3] = {1.0 - 1e-14, 0.0, 0.0}, dv[3] = {1.0, 0.0, 0.0};
  EXPECT_EQ(motion::pair_contact_time(dr, dv, 1.0), kNever);
}

// The engine's branch-free form selects among the same expressions as the
// plain one below, so it must agree bit for bit on every kind of pair:
// separating, missing, hitting, touching, at rest relative to each other.
double contact_time_with_branches(const double* dr, const double* dv, double sigma) {
  const double b = dr[0] * dv[0] + dr[1] * dv[1] + dr[2] * dv[2];
  if (b >= 0.0) return kNever;
  const double c = dr[0] * dr[0] + dr[1] * dr[1] + dr[2] * dr[2] - sigma * sigma;
  if (c <= 0.0) return 0.0;
  const double a = dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2];
  const double disc = b * b - a * c;
  if (disc <= 0.0) return kNever;
  return c / (-b + std::sqrt(disc));
}

TEST(PairContact, BranchFreeFormAgreesBitForBitWithTheBranchingOne) {
  Random rng(21);
  int hits = 0, touching = 0, never = 0;
  for (int k = 0; k < 200000; ++k) {
    double dr[3], dv[3];
    const double reach = k % 4 == 0 ? 1.2 : 6.0;  // a quarter of the pairs at touching distance
    for (int d = 0; d < 3; ++d) {
      dr[d] = reach * (2.0 * rng.uniform() - 1.0);
      dv[d] = k % 50 == 0 ? 0.0 : 2.0 * rng.uniform() - 1.0;  // some at relative rest
    }
    const double expected = contact_time_with_branches(dr, dv, 1.0);
    const double got = motion::pair_contact_time(dr, dv, 1.0);
    ASSERT_EQ(std::memcmp(&expected, &got, sizeof got), 0) << "pair " << k << ": " << got << " vs " << expected;
    hits += expected > 0.0 && expected != kNever;
    touching += expected == 0.0;
    never += expected == kNever;
  }
  // every outcome many times (never: separating pairs and misses)
  EXPECT_GT(hits, 1000);
  EXPECT_GT(touching, 1000);
  EXPECT_GT(never, 1000);
}

TEST(Ballistic, UpTimeIsTheFirstCrossingOfTheLevel) {
  // z = v s - g s^2 / 2 reaches 1 at s = (v - sqrt(v^2 - 2g)) / g
  const double v = 3.0, g = 2.0;
  EXPECT_NEAR(motion::ballistic_up_time(0.0, v, g, 1.0), (v - std::sqrt(v * v - 2 * g)) / g, 1e-14);
  EXPECT_EQ(motion::ballistic_up_time(0.0, 1.0, g, 1.0), kNever);  // apex at 0.25
}

TEST(Ballistic, DownTimeComesAfterTheApex) {
  const double v = 1.0, g = 2.0;  // from z = 0 back to z = 0 after 2v/g
  EXPECT_NEAR(motion::ballistic_down_time(0.0, v, g, 0.0), 1.0, 1e-14);
}

// The first contact found by a fine scan of the gap, refined by bisection.
double brute_force_contact(double z, double vz, double g, double half, const motion::PlateMotion& p,
                           double horizon) {
  auto gap = [&](double s) { return z + vz * s - 0.5 * g * s * s - half - p.height(s); };
  const double step = 1e-5;
  for (double s = 0.0; s < horizon; s += step) {
    if (gap(s + step) <= 0.0) {
      double lo = s, hi = s + step;
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        (gap(mid) > 0.0 ? lo : hi) = mid;
      }
      return hi;
    }
  }
  return kNever;
}

// A search's answer (found, from time `at`, after following its "look
// again" answers) against the brute-force one; counts the contacts.
void expect_same_contact(double expected, const motion::PlateContact& found, double at, int trial, int& contacts) {
  if (expected == kNever) {
    EXPECT_FALSE(found.contact) << "trial " << trial;
    return;
  }
  ASSERT_TRUE(found.contact) << "missed contact at " << expected << " in trial " << trial;
  EXPECT_NEAR(at + found.time, expected, 1e-8) << "trial " << trial;
  ++contacts;
}

TEST(PlateContact, AgreesWithAFineBruteForceSearch) {
  Random rng(7);
  motion::PlateMotion plate;
  plate.amplitude = 0.1;
  plate.omega = 2.0 * M_PI;
  int contacts = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double z = 0.5 + 0.1 + rng.uniform() * 2.0;
    const double vz = -1.5 + 2.0 * rng.uniform();
    const double g = trial % 2 ? 0.0 : 1.0;
    const double horizon = 3.0;
    const double expected = brute_force_contact(z, vz, g, 0.5, plate, horizon);
    motion::PlateContact found{0.0, false};
    double now = 0.0;
    // follow "look again" answers as the engine would
    motion::PlateMotion shifted = plate;
    for (int k = 0; k < 100 && !found.contact; ++k) {
      const double zk = z + vz * now - 0.5 * g * now * now, vk = vz - g * now;
      found = motion::plate_contact_time(now, zk, vk, g, 0.5, shifted, horizon - now);
      if (found.time == kNever) break;
      if (!found.contact) now += found.time;
    }
    expect_same_contact(expected, found, now, trial, contacts);
  }
  EXPECT_GT(contacts, 100);
}

TEST(PlateContact, ParticleMovingAwayFromARestingPlateNeverTouches) {
  motion::PlateMotion at_rest;
  EXPECT_FALSE(motion::plate_contact_time(0.0, 2.0, 0.5, 0.0, 0.5, at_rest, 100.0).contact);
}

TEST(PlateContact, RisingPlateCatchesAParticleAtRest) {
  motion::PlateMotion plate;
  plate.amplitude = 0.1;
  plate.omega = 2.0 * M_PI;
  // gap 0.05: the plate reaches z = 0.05 at sin(omega t) = 0.5, t = 1/12
  const motion::PlateContact c = motion::plate_contact_time(0.0, 0.55, 0.0, 0.0, 0.5, plate, 1.0);
  ASSERT_TRUE(c.contact);
  EXPECT_NEAR(c.time, 1.0 / 12.0, 1e-9);
}

// A grain leaving the plate at the plate's velocity (here at the takeoff
// phase of Gamma = 2, sin(phase) = 1/2, where the relative acceleration is 0
// too) starts at a triple root of the gap: the first step is taken from the
// gap's Taylor bound, and the flight still ends at the landing a brute-force
// search of the same gap finds (Mehta & Luck's flight, 4.6588514757 rad).
TEST(PlateContact, AGrainLeavingAtThePlatesVelocityFindsItsLanding) {
  motion::PlateMotion plate;
  plate.omega = 2.0 * M_PI;
  plate.amplitude = 2.0 / (plate.omega * plate.omega);  // Gamma = 2 with g = 1
  const double now = std::asin(0.5) / plate.omega;
  const double z = plate.height(now) + 0.5, vz = plate.velocity(now);
  const double first = motion::departure_step(now, 1.0, plate);
  EXPECT_GT(first, 0.1 / plate.omega);
  for (double s = 1e-4; s <= first; s += 1e-4)  // the step is safe
    EXPECT_GT(z + vz * s - 0.5 * s * s - 0.5 - plate.height(now + s), 0.0) << s;
  double at = now;
  motion::PlateContact c{0.0, false};
  for (int k = 0; k < 10 && !c.contact; ++k) {
    const double zk = z + vz * (at - now) - 0.5 * (at - now) * (at - now), vk = vz - (at - now);
    c = motion::plate_contact_time(at, zk, vk, 1.0, 0.5, plate, 10.0);
    ASSERT_NE(c.time, kNever);
    at += c.time;
  }
  ASSERT_TRUE(c.contact);
  EXPECT_NEAR(plate.omega * (at - now), 4.6588514757, 1e-9);
}

// The pair search with one sphere on a curved vertical path agrees with a
// brute-force scan of the distance (here the upper sphere falls freely and
// the lower one rides a plate, z = 0.5 + A sin(omega t)).
TEST(CurvedPairContact, AgreesWithABruteForceSearch) {
  Random rng(11);
  const double g = 1.0, amplitude = 0.1, omega = 2.0 * M_PI;
  const double bound = g + amplitude * omega * omega;
  int contacts = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double dr[3] = {-1.5 + 3.0 * rng.uniform(), -1.5 + 3.0 * rng.uniform(), 1.2 + rng.uniform()};
    const double dv[3] = {-0.5 + rng.uniform(), -0.5 + rng.uniform(), -1.0 + rng.uniform()};
    const double phase = 2.0 * M_PI * rng.uniform();
    auto vertical = [&](double s, double& dz, double& dvz) {  // dr_z(s): the free one minus the rider
      dz = dr[2] + dv[2] * s - 0.5 * g * s * s - amplitude * (std::sin(phase + omega * s) - std::sin(phase)) +
           amplitude * omega * std::cos(phase) * s;
      dvz = dv[2] - g * s - amplitude * omega * (std::cos(phase + omega * s) - std::cos(phase));
    };
    auto distance = [&](double s) {
      double dz = 0.0, dvz = 0.0;
      vertical(s, dz, dvz);
      const double x = dr[0] + dv[0] * s, y = dr[1] + dv[1] * s;
      return std::sqrt(x * x + y * y + dz * dz) - 1.0;
    };
    double expected = kNever;
    for (double s = 0.0; s < 3.0; s += 1e-4) {
      if (distance(s + 1e-4) > 0.0) continue;
      double lo = s, hi = s + 1e-4;
      for (int k = 0; k < 60; ++k) (distance(0.5 * (lo + hi)) > 0.0 ? lo : hi) = 0.5 * (lo + hi);
      expected = hi;
      break;
    }
    double now = 0.0;
    motion::PlateContact found{0.0, false};
    for (int k = 0; k < 100 && !found.contact; ++k) {  // follow rechecks
      auto shifted = [&](double s, double& dz, double& dvz) { vertical(now + s, dz, dvz); };
      double d[3], v[3];
      double dz0 = 0.0, dvz0 = 0.0;
      vertical(now, dz0, dvz0);
      d[0] = dr[0] + dv[0] * now, d[1] = dr[1] + dv[1] * now, d[2] = dz0;
      v[0] = dv[0], v[1] = dv[1], v[2] = dvz0;
      found = motion::curved_pair_contact_time(d, v, 1.0, bound, 3.0 - now, shifted);
      if (found.time == kNever) break;
      if (!found.contact) now += found.time;
    }
    expect_same_contact(expected, found, now, trial, contacts);
  }
  EXPECT_GT(contacts, 40);
}

}  // namespace
}  // namespace granmix
