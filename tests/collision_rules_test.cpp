// Two-body collision rules: momentum, energy, and the restitution law.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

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

// A sphere riding the plate (j, vertical velocity the plate's, v_b) hit from
// above so that the impulse pushes it down (n_z > 0): the plate holds it.
// Its vertical velocity stays v_b, the horizontal momentum is conserved, g_n
// is reversed and scaled by e, and the kinetic energy changes by the plate's
// work (its impulse on j times v_b) minus the loss returned.
TEST(CollisionRules, ASphereHeldByThePlateKeepsThePlatesVelocityAndBalancesTheBooks) {
  TwoBody b;
  const double v_plate = 0.35;
  b.vj[2] = v_plate;
  b.vi[0] = -1.0;  // approaching along n
  b.vi[2] = -1.0;
  const double gn = b.normal_velocity();
  ASSERT_LT(gn, 0.0);
  const double before[2] = {b.momentum(0), b.momentum(1)};
  const double e_before = b.energy();
  double impulse = 0.0, held = 0.0;
  const double lost = rules::collide_pair_held(b.vi, b.vj, b.mi, b.mj, b.n, 0.7, false, true, &impulse, &held);
  EXPECT_EQ(b.vj[2], v_plate);
  EXPECT_NEAR(b.momentum(0), before[0], 1e-15);
  EXPECT_NEAR(b.momentum(1), before[1], 1e-15);
  EXPECT_NEAR(b.normal_velocity(), -0.7 * gn, 1e-14);
  EXPECT_GT(held, 0.0);  // the plate pushes j up
  EXPECT_GT(lost, 0.0);
  EXPECT_NEAR(b.energy() - e_before, held * v_plate - lost, 1e-14);
  // the loss is that of a pair whose j has inverse mass (1 - n_z^2)/m_j along n
  const double w = 1.0 / b.mi + (1.0 - b.n[2] * b.n[2]) / b.mj;
  EXPECT_NEAR(lost, 0.5 * (1.0 - 0.49) * gn * gn / w, 1e-14);
  EXPECT_NEAR(impulse, 1.7 * -gn / w, 1e-14);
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

// ---------------------------------------------------------------------------
// Rough spheres (Luding, Huthmann, McNamara & Zippelius, PRE 58, 3416 (1998)),
// here with unequal masses, diameters and moments of inertia.

struct RoughPair {
  double vi[3] = {0.3, -0.4, 0.7};
  double vj[3] = {-0.9, 0.5, -0.2};
  double wi[3] = {1.1, -0.6, 0.25};
  double wj[3] = {-0.35, 0.8, -1.4};
  double n[3] = {0.48, -0.6, 0.64};  // unit, from j to i
  double mi = 1.0, mj = 0.1;
  double ai = 0.5, aj = 1.0;  // radii
  double qi = 0.4, qj = 0.25;
  double ri[3], rj[3];  // centres at contact: r_i - r_j = (a_i + a_j) n
  RoughPair() {
    for (int d = 0; d < 3; ++d) {
      rj[d] = 0.3 * (d + 1);
      ri[d] = rj[d] + (ai + aj) * n[d];
    }
  }
  rules::Spin spin_i() { return {wi, ai, qi}; }
  rules::Spin spin_j() { return {wj, aj, qj}; }
  double Ii() const { return qi * mi * ai * ai; }
  double Ij() const { return qj * mj * aj * aj; }
  // velocity of the contact point on i relative to j
  void contact_velocity(double* gc) const {
    double s[3], sxn[3];
    for (int d = 0; d < 3; ++d) s[d] = ai * wi[d] + aj * wj[d];
    sxn[0] = s[1] * n[2] - s[2] * n[1];
    sxn[1] = s[2] * n[0] - s[0] * n[2];
    sxn[2] = s[0] * n[1] - s[1] * n[0];
    for (int d = 0; d < 3; ++d) gc[d] = vi[d] - vj[d] - sxn[d];
  }
  double normal_contact_velocity() const {
    double gc[3];
    contact_velocity(gc);
    return gc[0] * n[0] + gc[1] * n[1] + gc[2] * n[2];
  }
  void tangential_contact_velocity(double* gt) const {
    double gc[3];
    contact_velocity(gc);
    const double gn = gc[0] * n[0] + gc[1] * n[1] + gc[2] * n[2];
    for (int d = 0; d < 3; ++d) gt[d] = gc[d] - gn * n[d];
  }
  double energy() const {
    double e = 0.0;
    for (int d = 0; d < 3; ++d)
      e += 0.5 * (mi * vi[d] * vi[d] + mj * vj[d] * vj[d] + Ii() * wi[d] * wi[d] + Ij() * wj[d] * wj[d]);
    return e;
  }
  // total angular momentum about the origin: orbital plus spin
  void angular_momentum(double* L) const {
    for (int d = 0; d < 3; ++d) {
      const int a = (d + 1) % 3, b = (d + 2) % 3;
      L[d] = mi * (ri[a] * vi[b] - ri[b] * vi[a]) + mj * (rj[a] * vj[b] - rj[b] * vj[a]) + Ii() * wi[d] + Ij() * wj[d];
    }
  }
  double mu() const { return mi * mj / (mi + mj); }
  double mu_t() const { return 1.0 / (1.0 / mi + 1.0 / mj + 1.0 / (qi * mi) + 1.0 / (qj * mj)); }
};

double norm2(const double* x) { return x[0] * x[0] + x[1] * x[1] + x[2] * x[2]; }

TEST(RoughCollision, ConservesLinearAndAngularMomentum) {
  for (double beta : {-1.0, -0.3, 0.0, 0.6, 1.0}) {
    RoughPair p;
    double p0[3], L0[3], L1[3];
    for (int d = 0; d < 3; ++d) p0[d] = p.mi * p.vi[d] + p.mj * p.vj[d];
    p.angular_momentum(L0);
    rules::collide_rough_pair(p.vi, p.vj, p.mi, p.mj, p.spin_i(), p.spin_j(), p.n, 0.8, beta);
    p.angular_momentum(L1);
    for (int d = 0; d < 3; ++d) {
      EXPECT_NEAR(p.mi * p.vi[d] + p.mj * p.vj[d], p0[d], 1e-15) << "beta " << beta;
      EXPECT_NEAR(L1[d], L0[d], 1e-14) << "beta " << beta;
    }
  }
}

// beta = 0 included: the contact point's tangential velocity is stopped.
TEST(RoughCollision, ContactVelocityChangesByMinusOnePlusEAndMinusOnePlusBeta) {
  for (const double beta : {0.0, 0.4}) {
    RoughPair p;
    const double e = 0.7;
    const double gn = p.normal_contact_velocity();
    double gt[3], gt_after[3];
    p.tangential_contact_velocity(gt);
    rules::collide_rough_pair(p.vi, p.vj, p.mi, p.mj, p.spin_i(), p.spin_j(), p.n, e, beta);
    EXPECT_NEAR(p.normal_contact_velocity(), -e * gn, 1e-14);
    p.tangential_contact_velocity(gt_after);
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(gt_after[d], -beta * gt[d], 1e-14) << "beta " << beta;
  }
}

TEST(RoughCollision, EnergyLostIsTheNormalPlusTheTangentialLoss) {
  for (const double beta : {0.0, 0.2}) {
    RoughPair p;
    const double e = 0.85;
    const double gn = p.normal_contact_velocity();
    double gt[3];
    p.tangential_contact_velocity(gt);
    const double expected = 0.5 * (1 - e * e) * p.mu() * gn * gn + 0.5 * (1 - beta * beta) * p.mu_t() * norm2(gt);
    const double before = p.energy();
    const double reported = rules::collide_rough_pair(p.vi, p.vj, p.mi, p.mj, p.spin_i(), p.spin_j(), p.n, e, beta);
    EXPECT_NEAR(before - p.energy(), expected, 1e-14) << "beta " << beta;
    EXPECT_NEAR(reported, expected, 1e-14) << "beta " << beta;
  }
}

TEST(RoughCollision, BetaMinusOneIsTheSmoothRuleBitForBit) {
  RoughPair rough, smooth;
  double impulse_rough = 0.0, impulse_smooth = 0.0;
  const double lost_rough = rules::collide_rough_pair(rough.vi, rough.vj, rough.mi, rough.mj, rough.spin_i(),
                                                      rough.spin_j(), rough.n, 0.9, -1.0, &impulse_rough);
  const double lost_smooth = rules::collide_pair(smooth.vi, smooth.vj, smooth.mi, smooth.mj, smooth.n, 0.9,
                                                 &impulse_smooth);
  EXPECT_EQ(std::memcmp(rough.vi, smooth.vi, sizeof rough.vi), 0);
  EXPECT_EQ(std::memcmp(rough.vj, smooth.vj, sizeof rough.vj), 0);
  EXPECT_EQ(std::memcmp(rough.wi, smooth.wi, sizeof rough.wi), 0);  // spins untouched
  EXPECT_EQ(std::memcmp(rough.wj, smooth.wj, sizeof rough.wj), 0);
  EXPECT_EQ(lost_rough, lost_smooth);
  EXPECT_EQ(impulse_rough, impulse_smooth);
}

TEST(RoughCollision, BetaPlusOneReversesTheTangentialContactVelocityAndElasticConservesEnergy) {
  RoughPair p;
  double gt[3], gt_after[3];
  p.tangential_contact_velocity(gt);
  ASSERT_GT(norm2(gt), 0.1);
  const double before = p.energy();
  const double lost = rules::collide_rough_pair(p.vi, p.vj, p.mi, p.mj, p.spin_i(), p.spin_j(), p.n, 1.0, 1.0);
  p.tangential_contact_velocity(gt_after);
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(gt_after[d], -gt[d], 1e-14);
  EXPECT_NEAR(p.energy(), before, 1e-14);
  EXPECT_EQ(lost, 0.0);
}

// A wall is the pair rule's infinitely heavy partner that does not spin.
struct RoughOnWall {
  double v[3] = {0.6, -0.3, -0.8};
  double w[3] = {0.9, 1.7, -0.4};
  double m = 0.1, a = 0.5, q = 0.4;
  rules::Spin spin() { return {w, a, q}; }
  double I() const { return q * m * a * a; }
  void tangential_contact_velocity(const double* n, double* gt) const {
    // contact point at -a n from the centre: v + w x (-a n)
    double wxn[3] = {w[1] * n[2] - w[2] * n[1], w[2] * n[0] - w[0] * n[2], w[0] * n[1] - w[1] * n[0]};
    double gc[3];
    for (int d = 0; d < 3; ++d) gc[d] = v[d] - a * wxn[d];
    const double gn = gc[0] * n[0] + gc[1] * n[1] + gc[2] * n[2];
    for (int d = 0; d < 3; ++d) gt[d] = gc[d] - gn * n[d];
  }
  double energy() const { return 0.5 * m * norm2(v) + 0.5 * I() * norm2(w); }
};

TEST(RoughWall, TangentialContactVelocityIsScaledByMinusBetaAndTheLossBooked) {
  for (const double nz : {1.0, -1.0}) {  // the plate below, the lid above
    RoughOnWall s;
    const double n[3] = {0.0, 0.0, nz};
    const double beta = 0.3;
    double gt[3], gt_after[3];
    s.tangential_contact_velocity(n, gt);
    const double vz = s.v[2], before = s.energy();
    const double mu_t = s.m * s.q / (1.0 + s.q);
    const double lost = rules::collide_rough_wall_tangential(s.v, s.m, s.spin(), n, beta);
    s.tangential_contact_velocity(n, gt_after);
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(gt_after[d], -beta * gt[d], 1e-14) << "wall normal " << nz;
    EXPECT_EQ(s.v[2], vz);  // the normal part is the wall rule's
    EXPECT_NEAR(lost, 0.5 * (1 - beta * beta) * mu_t * norm2(gt), 1e-15);
    EXPECT_NEAR(before - s.energy(), lost, 1e-15);
  }
}

TEST(RoughWall, ConservesAngularMomentumAboutTheContactPoint) {
  // The wall's impulse acts at the contact point: m (c x v) + I w about a point c there stays.
  RoughOnWall s;
  const double n[3] = {0.0, 0.0, 1.0};
  const double c[3] = {0.0, 0.0, -s.a};  // contact point relative to the centre (the centre at 0)
  auto about_contact = [&](double* L) {
    const double r[3] = {-c[0], -c[1], -c[2]};  // centre relative to the contact point
    for (int d = 0; d < 3; ++d) {
      const int x = (d + 1) % 3, y = (d + 2) % 3;
      L[d] = s.m * (r[x] * s.v[y] - r[y] * s.v[x]) + s.I() * s.w[d];
    }
  };
  double L0[3], L1[3];
  about_contact(L0);
  rules::collide_rough_wall_tangential(s.v, s.m, s.spin(), n, 0.5);
  about_contact(L1);
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(L1[d], L0[d], 1e-15);
}

TEST(RoughWall, BetaMinusOneChangesNothing) {
  RoughOnWall s, before;
  const double n[3] = {0.0, 0.0, 1.0};
  EXPECT_EQ(rules::collide_rough_wall_tangential(s.v, s.m, s.spin(), n, -1.0), 0.0);
  EXPECT_EQ(std::memcmp(s.v, before.v, sizeof s.v), 0);
  EXPECT_EQ(std::memcmp(s.w, before.w, sizeof s.w), 0);
}

}  // namespace
}  // namespace granmix
