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

// The production rates in Santos, Kremer & Garzo's notation (R1)-(R2) are
// the rates of temperature_rates divided by -T_i and -T^rot_i, pair by pair:
// two writings of the same averages.
TEST(RoughTheory, TheProductionRatesAreTheTemperatureRatesPairByPair) {
  const th::Mixture mix = unequal_pair();
  const std::vector<double> q = {0.4, 0.25}, beta = {0.2, -0.3, -0.3, 0.6}, T = {1.3, 0.7}, T_rot = {0.4, 2.2};
  const std::vector<double> g = th::contact_values(mix);
  const th::ProductionRates xi = th::production_rates(mix, rough(q, beta), T, T_rot, g);
  for (std::size_t i = 0; i < 2; ++i)
    for (std::size_t j = 0; j < 2; ++j) {
      th::Mixture only_j = mix;  // the rates of i due to j alone: every other species absent
      for (std::size_t k = 0; k < 2; ++k)
        if (k != j) only_j.number_density[k] = 0.0;
      const th::TemperatureRates r = th::temperature_rates(only_j, rough(q, beta), T, T_rot, g);
      EXPECT_NEAR(xi.translational[i * 2 + j], -r.translational[i] / T[i], 1e-14) << i << j;
      EXPECT_NEAR(xi.rotational[i * 2 + j], -r.rotational[i] / T_rot[i], 1e-14) << i << j;
    }
}

// Two species that differ only in name: their HCS is the one-species HCS.
TEST(RoughTheory, TheBinaryHcsOfTwoEqualSpeciesIsTheMonodisperseOne) {
  for (const double beta : {0.0, 0.5, 1.0}) {
    const th::Mixture mix = th::binary_mixture(0.02, 0.3, 1.0, 1.0, 1.0, 1.0, 0.9, 0.9, 0.9);
    const th::BinaryRoughHcs h = th::binary_rough_hcs(mix, rough({0.4, 0.4}, {beta, beta, beta, beta}));
    const double r = th::rough_hcs_rotation_ratio(0.9, beta, 0.4);
    EXPECT_NEAR(h.temperature_ratio, 1.0, 1e-10) << beta;
    EXPECT_NEAR(h.rotation_ratio[0], r, 1e-9) << beta;
    EXPECT_NEAR(h.rotation_ratio[1], r, 1e-9) << beta;
    // the common rate: Huthmann & Zippelius's (4 nu/3)(A - B r) at T = 1
    const th::Mixture one = th::single_species(0.02, 1.0, 1.0, 0.9);
    const double zeta = -th::temperature_rates(one, rough({0.4}, {beta}), {1.0}, {r}, th::contact_values(one))
                             .translational[0];
    EXPECT_NEAR(h.cooling_rate, zeta, 1e-9 * zeta) << beta;
  }
}

// At the rough HCS the four production rates (R1)-(R2), summed over the
// partners, are equal (R3): the solver (temperature_rates) and the closed
// forms agree on the state, for unequal masses, sizes and inertias.
TEST(RoughTheory, AtTheBinaryHcsTheFourProductionRatesAreEqual) {
  const th::Mixture mix = th::binary_mixture(0.02, 0.5, 1.0, 1.5, 1.0, 0.5, 0.9, 0.9, 0.9);
  const th::Contacts c = rough({0.4, 0.25}, {0.0, 0.0, 0.0, 0.0});
  const th::BinaryRoughHcs h = th::binary_rough_hcs(mix, c);
  const th::HcsTemperatures t = th::rough_hcs_temperatures(mix, c);
  const th::ProductionRates xi = th::production_rates(mix, c, t.translational, t.rotational, th::contact_values(mix));
  for (const double x : {xi.translational[2] + xi.translational[3], xi.rotational[0] + xi.rotational[1],
                         xi.rotational[2] + xi.rotational[3]})
    EXPECT_NEAR(x, h.cooling_rate, 1e-10 * h.cooling_rate);
  EXPECT_NE(h.temperature_ratio, 1.0);
}

// beta = -1 for every pair: the spins take no part and the HCS is Garzo &
// Dufty's smooth one (theory.cpp's hcs_temperature_fractions), found here by
// the rough solver from temperature_rates.
TEST(RoughTheory, TheSmoothLimitOfTheHcsIsGarzoDuftys) {
  const th::Mixture mix = unequal_pair();
  const std::vector<double> gd = th::hcs_temperature_fractions(mix);
  for (const th::Contacts& c : {th::Contacts{}, rough({0.4, 0.3}, {-1, -1, -1, -1})}) {
    const th::HcsTemperatures t = th::rough_hcs_temperatures(mix, c);
    EXPECT_TRUE(t.rotational.empty());
    for (std::size_t i = 0; i < 2; ++i) EXPECT_NEAR(t.translational[i], gd[i], 1e-9);
  }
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

// The homogeneous Boltzmann equation solved by direct simulation Monte
// Carlo (Bird's scheme without space: random pairs and random contact
// normals, accepted with probability |g_n| / g_max for approaching pairs),
// each accepted pair put through rules::collide_rough_pair: molecular chaos
// exactly, no Maxwellian assumption. Its HCS ratio T_rot/T_tr, averaged
// over collisions per particle [60, 160) (the HCS is reached after 8
// relaxation times, 51 collisions per particle at beta = 0), against the
// Maxwellian theory. The scale is reset to T_tr = 1 every 5 collisions per
// particle (the HCS is self-similar for constant e and beta), with the
// total momentum zero (collisions conserve it; the rescaling would blow up
// any remainder until it held the whole "temperature").
double dsmc_rotation_ratio(double e, double beta, std::uint64_t seed) {
  constexpr int N = 4000;
  constexpr double q = 0.4, a = 0.5, I = q * a * a;  // unit mass and diameter
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::uniform_int_distribution<int> pick(0, N - 1);
  std::vector<double> v(3 * N), w(3 * N);
  for (int k = 0; k < 3 * N; ++k) {
    v[k] = normal(rng);
    w[k] = normal(rng) / std::sqrt(I);  // T_rot = T_tr = 1
  }
  for (int d = 0; d < 3; ++d) {  // zero total momentum: the rescaling would otherwise blow it up
    double mean = 0.0;
    for (int i = 0; i < N; ++i) mean += v[3 * i + d] / N;
    for (int i = 0; i < N; ++i) v[3 * i + d] -= mean;
  }
  auto temperatures = [&](double& tr, double& rot) {
    tr = rot = 0.0;
    for (int k = 0; k < 3 * N; ++k) {
      tr += v[k] * v[k] / (3.0 * N);
      rot += I * w[k] * w[k] / (3.0 * N);
    }
  };
  double g_max = 12.0, sum = 0.0;  // g_max: a bound on |g_n|, raised if ever exceeded
  long collisions = 0, samples = 0;
  for (long next_rescale = 0, next_sample = 0; collisions < 80L * N;) {
    const int i = pick(rng), j = pick(rng);
    if (i == j) continue;
    double n[3], norm = 0.0;
    for (double& x : n) {
      x = normal(rng);
      norm += x * x;
    }
    double gn = 0.0;
    for (int d = 0; d < 3; ++d) {
      n[d] /= std::sqrt(norm);
      gn += n[d] * (v[3 * i + d] - v[3 * j + d]);
    }
    g_max = std::max(g_max, -gn);
    if (gn >= 0.0 || uniform(rng) * g_max > -gn) continue;
    rules::collide_rough_pair(&v[3 * i], &v[3 * j], 1.0, 1.0, {&w[3 * i], a, q}, {&w[3 * j], a, q}, n, e, beta);
    ++collisions;
    if (collisions >= next_rescale) {  // back to T_tr = 1
      double tr, rot;
      temperatures(tr, rot);
      const double s = 1.0 / std::sqrt(tr);
      for (int k = 0; k < 3 * N; ++k) {
        v[k] *= s;
        w[k] *= s;
      }
      g_max = 12.0;  // 8.5 standard deviations of g_n at T_tr = 1
      next_rescale += 5L * N / 2;
    }
    if (collisions >= 30L * N && collisions >= next_sample) {  // from 60 collisions per particle
      double tr, rot;
      temperatures(tr, rot);
      sum += rot / tr;
      ++samples;
      next_sample = collisions + N / 4;  // every half collision per particle
    }
  }
  return sum / static_cast<double>(samples);
}

// At beta = 1 the Boltzmann equation's ratio is the Maxwellian one within
// 1%; at beta = 0 it lies below it (-4.8% with N = 20000, -4.3% in the
// engine's MD of validate case 7): the Maxwellian approximation's error at
// small roughness, made by the kinetic equation itself, not by the engine.
TEST(RoughTheory, DsmcOfTheBoltzmannEquationPutsTheBetaZeroRatioBelowTheMaxwellian) {
  const double r1 = dsmc_rotation_ratio(0.9, 1.0, 20261222u) / th::rough_hcs_rotation_ratio(0.9, 1.0, 0.4);
  EXPECT_NEAR(r1, 1.0, 0.01);
  const double r0 = dsmc_rotation_ratio(0.9, 0.0, 20261223u) / th::rough_hcs_rotation_ratio(0.9, 0.0, 0.4);
  EXPECT_GT(r0, 0.93);
  EXPECT_LT(r0, 0.98);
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
