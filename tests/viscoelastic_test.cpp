// The viscoelastic restitution e(x), x = delta g^(1/5) (Brilliantov et al.,
// PRE 53, 5382 (1996); Ramirez et al., PRE 60, 4465 (1999)).
#include <gtest/gtest.h>

#include <cmath>

#include "viscoelastic.hpp"

namespace granmix {
namespace {

TEST(Viscoelastic, TheSeriesCoefficientsAreThoseOfRamirezEtAl) {
  EXPECT_NEAR(viscoelastic::c1(), 1.15344, 2e-5);  // as they quote them, to their digits
  EXPECT_NEAR(viscoelastic::c2(), 0.79826, 2e-5);
}

// The integrated contact gives the series' first two coefficients: the
// remainder e - (1 - C1 x + C2 x^2) shrinks like x^3.
TEST(Viscoelastic, TheExactValueAgreesWithTheSeriesToSecondOrder) {
  double previous = 0.0;
  for (const double x : {0.04, 0.02, 0.01}) {
    const double remainder = viscoelastic::exact(x) - viscoelastic::series(x);
    EXPECT_LT(remainder, 0.0);  // the next term, -C3 x^3, is negative
    EXPECT_NEAR(remainder / (x * x * x), -0.5226, 0.02) << "x " << x;
    if (previous != 0.0) {
      EXPECT_NEAR(previous / remainder, 8.0, 0.4);
    }
    previous = remainder;
  }
}

// Reference values by an adaptive eighth-order integration of the same
// equation (scipy's DOP853 at rtol 1e-12), computed once for this test.
TEST(Viscoelastic, TheExactValueMatchesAnIndependentIntegration) {
  const struct { double x, e; } reference[] = {
      {0.03, 0.9661011332685212}, {0.3, 0.7140448799966908}, {1.5, 0.1841228741663003},
      {7.5, 2.173737804573508e-4}, {15.0, 6.792930638967905e-6}};
  for (const auto& r : reference) EXPECT_NEAR(viscoelastic::exact(r.x) / r.e, 1.0, 3e-6) << "x " << r.x;
}

TEST(Viscoelastic, TheEngineValueIsContinuousAndFallsFromOneToZero) {
  EXPECT_EQ(viscoelastic::restitution(0.0), 1.0);  // a grazing contact is elastic
  double previous = 1.0;
  for (double x = 1e-4; x < 2.0 * viscoelastic::kTableLimit; x *= 1.01) {
    const double e = viscoelastic::restitution(x);
    EXPECT_LE(e, previous) << "x " << x;
    EXPECT_GT(e, 0.0);
    EXPECT_LT(previous - e, 0.02) << "x " << x;
    previous = e;
  }
  // at the switch from the series to the table, the jump is the series' error
  const double below = viscoelastic::restitution(viscoelastic::kSeriesLimit);
  const double above = viscoelastic::restitution(std::nextafter(viscoelastic::kSeriesLimit, 1.0));
  EXPECT_NEAR(below, above, 1e-5);
}

TEST(Viscoelastic, TheTableInterpolatesTheExactValue) {
  for (const double x : {0.0317, 0.123, 0.777, 2.34, 9.1, 17.3})
    EXPECT_NEAR(viscoelastic::restitution(x) / viscoelastic::exact(x), 1.0, 1e-6) << "x " << x;
}

TEST(Viscoelastic, TheScaledSpeedIsDeltaTimesTheFifthRootOfTheSpeed) {
  EXPECT_NEAR(viscoelastic::scaled_speed(0.1, 32.0), 0.2, 1e-15);
  EXPECT_EQ(viscoelastic::scaled_speed(0.1, 0.0), 0.0);
}

}  // namespace
}  // namespace granmix
