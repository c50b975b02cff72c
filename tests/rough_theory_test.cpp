// The kinetic theory of rough spheres and viscoelastic restitution
// (engine/src/rough_theory.cpp): its limits (Garzo & Dufty's smooth mixture,
// Huthmann & Zippelius's one species), energy conservation where the rule
// conserves it, and a Monte Carlo integral over Maxwellians that applies the
// engine's own collision rule to random pairs.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "collision_rules.hpp"
#include "granmix/rough_theory.hpp"
#include "viscoelastic.hpp"

namespace granmix {
namespace {

namespace th = theory;

std::vector<double> ones(std::size_t n) { return std::vector<double>(n, 1.0); }

th::Mixture unequal_pair() {
  return th::binary_mixture(0.05, 0.4, 1.0, 1.6, 1.0, 0.3, 0.8, 0.9, 0.85);
}

th::Contacts rough(const std::vector<double>& q, const std::vector<double>& beta) { return {q, beta, {}}; }

TEST(RoughTheory, BetaMinusOneIsGarzoDuftysSmoothMixture) {
  const th::Mixture mix = unequal_pair();
  const std::vector<double> T = {1.3, 0.7}, g = th::contact_values(mix);
  const std::vector<double> zeta = th::partial_cooling_rates(mix, T, g);
  for (const th::Contacts& c : {th::Contacts{}, rough({0.4, 0.3}, {-1, -1, -1, -1})}) {
    const th::TemperatureRates r = th::temperature_rates(mix, c, T, {0.5, 2.0}, g);
    for (std::size_t i = 0; i < 2; ++i) EXPECT_NEAR(r.translational[i], -zeta[i] * T[i], 1e-14);
    if (!c.inertia.empty()) {
      EXPECT_EQ(r.rotational[0], 0.0);  // no tangential impulse: the spins keep their energy
      EXPECT_EQ(r.rotational[1], 0.0);
    }
  }
}

// One species: dT/dt = -(4 nu/3)(A T - B T_rot), dT_rot/dt = (4 nu/3)(B T - C T_rot)
// (Huthmann & Zippelius, PRE 56, R6275 (1997); Luding et al., PRE 58, 3416 (1998)).
TEST(RoughTheory, OneSpeciesIsHuthmannAndZippelius) {
  const double e = 0.8, beta = 0.3, q = 0.4, T = 1.7, T_rot = 0.6, n = 0.03;
  const th::Mixture mix = th::single_species(n, 1.0, 1.0, e);
  const std::vector<double> g = th::contact_values(mix);
  const th::TemperatureRates r = th::temperature_rates(mix, rough({q}, {beta}), {T}, {T_rot}, g);
  const double eta = q * (1 + beta) / (2 * (1 + q));
  const double A = (1 - e * e) / 4 + eta * (1 - eta), B = eta * eta / q, C = eta / q * (1 - eta / q);
  const double nu = th::enskog_collision_frequency(n, 1.0, g[0], T, 1.0);
  EXPECT_NEAR(r.translational[0], -4 * nu / 3 * (A * T - B * T_rot), 1e-14);
  EXPECT_NEAR(r.rotational[0], 4 * nu / 3 * (B * T - C * T_rot), 1e-14);
}

TEST(RoughTheory, TheHcsSolverGivesTheClosedFormRatio) {
  for (const double e : {0.7, 0.9, 1.0})
    for (const double beta : {-0.5, 0.0, 0.5, 1.0}) {
      if (e == 1.0 && beta == 1.0) continue;  // no cooling: any state is stationary
      const th::Mixture mix = th::single_species(0.02, 1.0, 1.0, e);
      const th::HcsTemperatures t = th::rough_hcs_temperatures(mix, rough({0.4}, {beta}));
      EXPECT_NEAR(t.translational[0], 1.0, 1e-12);
      EXPECT_NEAR(t.rotational[0], th::rough_hcs_rotation_ratio(e, beta, 0.4), 1e-9) << e << " " << beta;
    }
  EXPECT_NEAR(th::rough_hcs_rotation_ratio(1.0, 1.0, 0.4), 1.0, 1e-15);  // elastic, perfectly rough: equipartition
}

// e = 1 and beta = +1 conserve energy collision by collision, and beta = -1
// with e = 1 too: the rates must add up to zero at any temperatures.
TEST(RoughTheory, ElasticRulesConserveTheTotalEnergy) {
  th::Mixture mix = unequal_pair();
  mix.restitution = {1, 1, 1, 1};
  for (const double beta : {-1.0, 1.0}) {
    const th::TemperatureRates r =
        th::temperature_rates(mix, rough({0.4, 0.25}, {beta, beta, beta, beta}), {1.3, 0.7}, {0.4, 2.2},
                              th::contact_values(mix));
    double total = 0.0, scale = 0.0;
    for (std::size_t i = 0; i < 2; ++i) {
      total += mix.number_density[i] * (r.translational[i] + r.rotational[i]);
      scale += mix.number_density[i] * std::abs(r.translational[i]);
    }
    EXPECT_GT(scale, 0.0);
    EXPECT_NEAR(total, 0.0, 1e-14 * scale) << beta;
  }
}

// The total loss is the sum over collisions of (1 - e^2) mu g_n^2 / 2 +
// (1 - beta^2) mu_t |g_t|^2 / 2, whose Maxwellian averages are
// (1 - e^2) mu s2 and (1 - beta^2) mu_t (s2 + r2): an identity the
// per-species rates must satisfy.
TEST(RoughTheory, TheSpeciesRatesAddUpToTheCollisionalLoss) {
  const th::Mixture mix = unequal_pair();
  const std::vector<double> q = {0.4, 0.25}, beta = {0.2, -0.3, -0.3, 0.6}, T = {1.3, 0.7}, T_rot = {0.4, 2.2};
  const std::vector<double> g = th::contact_values(mix);
  const th::TemperatureRates r = th::temperature_rates(mix, rough(q, beta), T, T_rot, g);
  double change = 0.0, loss = 0.0;
  for (std::size_t i = 0; i < 2; ++i) {
    change += 1.5 * mix.number_density[i] * (r.translational[i] + r.rotational[i]);
    for (std::size_t j = i; j < 2; ++j) {
      const double mi = mix.mass[i], mj = mix.mass[j], mu = mi * mj / (mi + mj);
      const double mu_t = 1.0 / (1.0 / mu + 1.0 / (q[i] * mi) + 1.0 / (q[j] * mj));
      const double s2 = T[i] / mi + T[j] / mj, r2 = T_rot[i] / (q[i] * mi) + T_rot[j] / (q[j] * mj);
      const double sigma = 0.5 * (mix.diameter[i] + mix.diameter[j]);
      const double rate = th::pair_collision_rate_density(mix.number_density[i], mix.number_density[j], sigma,
                                                          g[i * 2 + j], T[i], mi, T[j], mj, i == j);
      const double e = mix.restitution[i * 2 + j], b = beta[i * 2 + j];
      loss += rate * ((1 - e * e) * mu * s2 + (1 - b * b) * mu_t * (s2 + r2));
    }
  }
  EXPECT_NEAR(change, -loss, 1e-13 * loss);
}

// Random pairs drawn from Maxwellians (velocities and spins), each put
// through rules::collide_rough_pair, weighted by the approach speed |g_n|:
// the mean energy changes of i are the theory's per-collision averages.
TEST(RoughTheory, PerCollisionAveragesMatchMonteCarloWithTheEngineRule) {
  const double mi = 1.0, mj = 0.3, ai = 0.5, aj = 0.8, qi = 0.4, qj = 0.25, e = 0.8, beta = 0.3;
  const double Ti = 1.3, Tj = 0.7, Ri = 0.4, Rj = 2.2;  // translational and rotational temperatures
  const double Ii = qi * mi * ai * ai, Ij = qj * mj * aj * aj;
  std::mt19937_64 rng(20261222u);
  std::normal_distribution<double> normal(0.0, 1.0);
  double weight = 0.0, tr = 0.0, rot = 0.0, tr2 = 0.0, rot2 = 0.0;
  const long samples = 2'000'000;
  for (long k = 0; k < samples; ++k) {
    double vi[3], vj[3], wi[3], wj[3], n[3], norm = 0.0;
    for (int d = 0; d < 3; ++d) {
      vi[d] = std::sqrt(Ti / mi) * normal(rng);
      vj[d] = std::sqrt(Tj / mj) * normal(rng);
      wi[d] = std::sqrt(Ri / Ii) * normal(rng);
      wj[d] = std::sqrt(Rj / Ij) * normal(rng);
      n[d] = normal(rng);
      norm += n[d] * n[d];
    }
    double gn = 0.0;
    for (int d = 0; d < 3; ++d) {
      n[d] /= std::sqrt(norm);
      gn += n[d] * (vi[d] - vj[d]);
    }
    if (gn >= 0.0) continue;  // separating: no collision
    auto energies = [&](double& translation, double& rotation) {
      translation = 0.5 * mi * (vi[0] * vi[0] + vi[1] * vi[1] + vi[2] * vi[2]);
      rotation = 0.5 * Ii * (wi[0] * wi[0] + wi[1] * wi[1] + wi[2] * wi[2]);
    };
    double t0, r0, t1, r1;
    energies(t0, r0);
    rules::collide_rough_pair(vi, vj, mi, mj, {wi, ai, qi}, {wj, aj, qj}, n, e, beta);
    energies(t1, r1);
    const double w = -gn;
    weight += w;
    tr += w * (t1 - t0);
    rot += w * (r1 - r0);
    tr2 += w * w * (t1 - t0) * (t1 - t0);
    rot2 += w * w * (r1 - r0) * (r1 - r0);
  }
  // the theory's per-collision means: (3/2) dT_i/dt divided by the rate nu_ij
  th::Mixture mix;
  mix.number_density = {0.0, 1.0};  // i a tracer among j
  mix.diameter = {2 * ai, 2 * aj};
  mix.mass = {mi, mj};
  mix.restitution = {e, e, e, e};
  const double sigma = ai + aj, s2 = Ti / mi + Tj / mj;
  const double nu = sigma * sigma * std::sqrt(8 * M_PI * s2);  // n_j = 1, g = 1
  const th::TemperatureRates r =
      th::temperature_rates(mix, rough({qi, qj}, {beta, beta, beta, beta}), {Ti, Tj}, {Ri, Rj}, ones(4));
  const double theory_tr = 1.5 * r.translational[0] / nu, theory_rot = 1.5 * r.rotational[0] / nu;
  const double mc_tr = tr / weight, mc_rot = rot / weight;
  // standard errors of a ratio of sums, from the second moments (good enough at 10^6 samples)
  const double pairs = 0.5 * samples;
  const double se_tr = std::sqrt(tr2 / weight / weight - mc_tr * mc_tr / pairs);
  const double se_rot = std::sqrt(rot2 / weight / weight - mc_rot * mc_rot / pairs);
  EXPECT_LT(se_tr, 0.02 * std::abs(mc_tr));
  EXPECT_LT(se_rot, 0.02 * std::abs(mc_rot));
  EXPECT_NEAR(theory_tr, mc_tr, 4 * se_tr);
  EXPECT_NEAR(theory_rot, mc_rot, 4 * se_rot);
}

TEST(RoughTheory, TheViscoelasticMomentsAreThoseOfAnElasticGasAtDeltaZeroAndFallToFirstOrder) {
  EXPECT_NEAR(th::viscoelastic_moment(0.0, 2.0, 1), 2.0, 1e-6);
  EXPECT_NEAR(th::viscoelastic_moment(0.0, 2.0, 2), 4.0, 1e-5);
  // to second order in delta: 1 + e = 2 - C1 delta g^(1/5) + C2 delta^2 g^(2/5),
  // and <g^p g^2> / <g^2> = (2 s2)^(p/2) Gamma(2 + p/2) for this weight
  const double delta = 1e-4, s2 = 2.0;
  const double expected = 2.0 - viscoelastic::c1() * delta * std::pow(2 * s2, 0.1) * std::tgamma(2.1) +
                          viscoelastic::c2() * delta * delta * std::pow(2 * s2, 0.2) * std::tgamma(2.2);
  EXPECT_NEAR(th::viscoelastic_moment(delta, s2, 1), expected, 3e-9);
}

TEST(RoughTheory, AViscoelasticGasCoolsAsTToTheThreeFifths) {
  // zeta ~ delta T^(1/10) T^(1/2) to first order in delta (Schwager & Poeschel, PRE 57, 650 (1998))
  th::Mixture mix = th::single_species(0.02, 1.0, 1.0, 1.0);
  const th::Contacts c{{}, {}, {1e-3}};
  const double z1 = th::energy_cooling_rate(mix, c, {1.0}, {}), z2 = th::energy_cooling_rate(mix, c, {0.01}, {});
  EXPECT_NEAR(std::log(z1 / z2) / std::log(100.0), 0.6, 1e-3);
  EXPECT_NEAR(th::energy_cooling_rate(th::single_species(0.02, 1.0, 1.0, 0.9), {}, {1.0}, {}),
              th::total_cooling_rate(th::single_species(0.02, 1.0, 1.0, 0.9), {1.0}), 1e-15);
}

}  // namespace
}  // namespace granmix
