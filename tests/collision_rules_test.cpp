// Two-body collision rules: momentum, energy, and the restitution law.
#include <gtest/gtest.h>

#include <cmath>

#include "collision_rules.hpp"

namespace granmix {
namespace {

struct TwoBody {
  double vi[3] = {1.3, -0.4, 0.7};
  double vj[3] = {-0.9, 0.5, -0.2};
  double n[3] = {0.6, 0.0, 0.8};  // unit, from j to i
  double mi = 1.0, mj = 0.1;
  double normal_velocity() const {
    return n[0] * (vi[0] - vj[0]) + n[1] * (vi[1] - vj[1]) + n[2] * (vi[2] - vj[2]);
  }
  double momentum(int d) const { return mi * vi[d] + mj * vj[d]; }
  double energy() const {
    double e = 0.0;
    for (int d = 0; d < 3; ++d) e += 0.5 * mi * vi[d] * vi[d] + 0.5 * mj * vj[d] * vj[d];
    return e;
  }
};

TEST(CollisionRules, UnequalMassesConserveMomentumToRoundOff) {
  TwoBody b;
  b.vi[0] = -1.0;  // approaching along n
  const double before[3] = {b.momentum(0), b.momentum(1), b.momentum(2)};
  rules::collide_pair(b.vi, b.vj, b.mi, b.mj, b.n, 0.8);
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(b.momentum(d), before[d], 1e-15);
}

TEST(CollisionRules, EnergyLostIsOneMinusESquaredTimesReducedMassTimesGnSquaredOverTwo) {
  TwoBody b;
  b.vi[0] = -1.0;
  const double gn = b.normal_velocity();
  const double mu = b.mi * b.mj / (b.mi + b.mj);
  const double e = 0.8;
  const double before = b.energy();
  const double reported = rules::collide_pair(b.vi, b.vj, b.mi, b.mj, b.n, e);
  const double expected = 0.5 * (1 - e * e) * mu * gn * gn;
  EXPECT_NEAR(before - b.energy(), expected, 1e-14);
  EXPECT_NEAR(reported, expected, 1e-14);
}

TEST(CollisionRules, NormalRelativeVelocityIsReversedAndScaledByE) {
  TwoBody b;
  b.vi[0] = -1.0;
  const double gn = b.normal_velocity();
  rules::collide_pair(b.vi, b.vj, b.mi, b.mj, b.n, 0.7);
  EXPECT_NEAR(b.normal_velocity(), -0.7 * gn, 1e-14);
}

TEST(CollisionRules, TangentialRelativeVelocityIsUnchanged) {
  TwoBody b;
  b.vi[0] = -1.0;
  auto tangential_y = [&] { return b.vi[1] - b.vj[1]; };  // n has no y component
  const double before = tangential_y();
  rules::collide_pair(b.vi, b.vj, b.mi, b.mj, b.n, 0.7);
  EXPECT_DOUBLE_EQ(tangential_y(), before);
}

// Why the paper's Eqs. (4)-(9), with the factor (1 + e)/2 for every pair,
// are not used: with m_A = 10 m_B they change the total momentum.
TEST(CollisionRules, PapersEqualMassRuleCreatesMomentumForUnequalMasses) {
  TwoBody b;
  b.vi[0] = -1.0;
  const double before = b.momentum(0);
  const double e = 0.9;
  const double gn = b.normal_velocity();
  for (int d = 0; d < 3; ++d) {
    b.vi[d] -= 0.5 * (1 + e) * gn * b.n[d];
    b.vj[d] += 0.5 * (1 + e) * gn * b.n[d];
  }
  EXPECT_GT(std::abs(b.momentum(0) - before), 0.1);
}

TEST(CollisionRules, MovingWallReflectsInTheWallFrame) {
  double vz = -0.5;
  const double v_wall = 0.3, e = 0.8;
  rules::collide_moving_wall(vz, 1.0, v_wall, e);
  EXPECT_NEAR(vz - v_wall, -e * (-0.5 - v_wall), 1e-15);
}

TEST(CollisionRules, MovingWallBookkeepingAddsUpToTheEnergyChange) {
  double vz = -0.5;
  const double m = 0.1, before = 0.5 * m * vz * vz;
  const rules::WallExchange x = rules::collide_moving_wall(vz, m, 0.6, 0.85);
  EXPECT_NEAR(0.5 * m * vz * vz - before, x.work - x.dissipated, 1e-15);
  EXPECT_GT(x.work, 0.0);  // a plate moving up does work on the particle
}

TEST(CollisionRules, VelocityKickUsesThePapersFormula) {
  double vz = -0.5;
  bool reversed = true;
  rules::collide_kick_plane(vz, 1.0, 0.4, 0.9, reversed);
  EXPECT_FALSE(reversed);
  EXPECT_NEAR(vz, -0.9 * (-0.5 - 0.4), 1e-15);
}

TEST(CollisionRules, VelocityKickNeverSendsAParticleIntoThePlane) {
  double vz = -0.2;  // the plate moves down faster than the particle
  bool reversed = false;
  const double before = 0.5 * vz * vz;
  const rules::WallExchange x = rules::collide_kick_plane(vz, 1.0, -0.6, 0.9, reversed);
  EXPECT_TRUE(reversed);
  EXPECT_GT(vz, 0.0);
  EXPECT_NEAR(0.5 * vz * vz - before, x.work - x.dissipated, 1e-15);
}

}  // namespace
}  // namespace granmix
