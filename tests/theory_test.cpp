// Tests of granmix::theory, one behaviour per test.
//
// No published number for the mixture temperature ratio could be retrieved
// here, so the mixture formulas (pair collision rates, partial cooling
// rates, velocity persistence, collisional virial) are checked against an
// independent Monte Carlo integral over Maxwellians that uses only the
// collision rule (fixed seed; tolerance = 4 standard errors). Published
// exact numbers used: the hard-sphere virial coefficients B2 = 4, B3 = 10
// (in units of the packing fraction), which Carnahan-Starling reproduces.
#include "granmix/theory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

namespace th = granmix::theory;

namespace {

constexpr double kPi = std::numbers::pi;

// The paper's mixture: m_A = 1, m_B = 0.1, equal diameters, n = 0.02,
// equal number fractions, one restitution coefficient e.
th::Mixture paper_mixture(double e) {
  return th::binary_mixture(0.02, 0.5, 1.0, 1.0, 1.0, 0.1, e, e, e);
}

std::vector<double> ones(std::size_t S) { return std::vector<double>(S * S, 1.0); }

// Composite Simpson rule on [a, b] with an even number of intervals.
template <class F>
double simpson(F f, double a, double b, int intervals) {
  if (intervals % 2) ++intervals;
  const double h = (b - a) / intervals;
  double s = f(a) + f(b);
  for (int k = 1; k < intervals; ++k) s += (k % 2 ? 4.0 : 2.0) * f(a + k * h);
  return s * h / 3.0;
}

// Mean and standard error of a running sum.
struct Stat {
  double sum = 0.0, sum2 = 0.0;
  void add(double x) { sum += x; sum2 += x * x; }
  double mean(long n) const { return sum / n; }
  double se(long n) const {
    const double m = mean(n);
    return std::sqrt(std::max(0.0, sum2 / n - m * m) / (n - 1));
  }
};

// Collision integrals per unit n_i n_j g sigma^2 (sigma = 1, g = 1) for
// Maxwellians at (m_i, T_i), (m_j, T_j), computed by sampling v1, v2 and a
// uniformly distributed contact direction s (from j to i) and applying the
// collision rule v1' = v1 - mu_ji (1+e)(s.g) s to approaching pairs only.
// This uses no result of kinetic theory beyond molecular chaos.
struct McIntegrals {
  long samples;
  Stat rate;     // collision rate
  Stat dE_i;     // energy change of i
  Stat dE_j;     // energy change of j
  Stat persist;  // v1 . Dv1
  Stat virial;   // r . J with sigma = 1
};

McIntegrals monte_carlo(double m_i, double T_i, double m_j, double T_j, double e, long samples,
                        unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  McIntegrals out{samples, {}, {}, {}, {}, {}};
  const double si = std::sqrt(T_i / m_i), sj = std::sqrt(T_j / m_j);
  const double mu_ji = m_j / (m_i + m_j), mu_ij = m_i / (m_i + m_j);
  const double m_red = m_i * m_j / (m_i + m_j);
  for (long k = 0; k < samples; ++k) {
    double v1[3], v2[3], s[3], norm = 0.0;
    for (int a = 0; a < 3; ++a) {
      v1[a] = si * normal(rng);
      v2[a] = sj * normal(rng);
      s[a] = normal(rng);
      norm += s[a] * s[a];
    }
    norm = std::sqrt(norm);
    double gn = 0.0;
    for (int a = 0; a < 3; ++a) {
      s[a] /= norm;
      gn += s[a] * (v1[a] - v2[a]);
    }
    // int ds = 4 pi <.>_s; only approaching pairs (gn < 0) collide.
    const double w = gn < 0.0 ? 4.0 * kPi * (-gn) : 0.0;
    double e1 = 0.0, e1p = 0.0, e2 = 0.0, e2p = 0.0, p1 = 0.0;
    for (int a = 0; a < 3; ++a) {
      const double dv1 = -mu_ji * (1.0 + e) * gn * s[a];
      const double dv2 = mu_ij * (1.0 + e) * gn * s[a];
      e1 += v1[a] * v1[a];
      e1p += (v1[a] + dv1) * (v1[a] + dv1);
      e2 += v2[a] * v2[a];
      e2p += (v2[a] + dv2) * (v2[a] + dv2);
      p1 += v1[a] * dv1;
    }
    out.rate.add(w);
    out.dE_i.add(w * 0.5 * m_i * (e1p - e1));
    out.dE_j.add(w * 0.5 * m_j * (e2p - e2));
    out.persist.add(w * p1);
    out.virial.add(w * m_red * (1.0 + e) * std::abs(gn));
  }
  return out;
}

// Unequal temperatures and masses, chosen so that no partial rate nearly cancels.
constexpr double kMi = 1.0, kTi = 3.0, kMj = 0.1, kTj = 0.5, kE = 0.7;
constexpr long kSamples = 2'000'000;

const McIntegrals& mc_reference() {
  static const McIntegrals mc = monte_carlo(kMi, kTi, kMj, kTj, kE, kSamples, 20240611u);
  return mc;
}

// Mixture with only species j present (species i is a tracer) or the reverse.
th::Mixture tracer_pair(bool i_present, bool j_present) {
  th::Mixture mix;
  mix.number_density = {i_present ? 1.0 : 0.0, j_present ? 1.0 : 0.0};
  mix.diameter = {1.0, 1.0};
  mix.mass = {kMi, kMj};
  mix.restitution = {kE, kE, kE, kE};
  return mix;
}

void expect_within_se(double theory, const Stat& st, long n, double scale, const char* what) {
  const double mc = scale * st.mean(n), se = std::abs(scale) * st.se(n);
  EXPECT_LT(se, 0.01 * std::abs(mc)) << what << ": Monte Carlo not precise enough";
  EXPECT_NEAR(theory, mc, 4.0 * se) << what;
}

}  // namespace

// ---------------------------------------------------------------------------
// Structure and equation of state
// ---------------------------------------------------------------------------

TEST(TheoryStructure, PackingFractionOfMixtureSumsSpecies) {
  EXPECT_DOUBLE_EQ(th::packing_fraction(6.0 / kPi, 1.0), 1.0);
  const double phi = th::packing_fraction({0.1, 0.02}, {1.0, 2.0});
  EXPECT_NEAR(phi, th::packing_fraction(0.1, 1.0) + th::packing_fraction(0.02, 2.0), 1e-15);
}

TEST(TheoryStructure, CarnahanStarlingContactIsOneAtZeroDensity) {
  EXPECT_DOUBLE_EQ(th::cs_contact_value(0.0), 1.0);
  // First virial correction g = 1 + (5/2) phi + ... (exact for hard spheres).
  const double phi = 1e-6;
  EXPECT_NEAR((th::cs_contact_value(phi) - 1.0) / phi, 2.5, 1e-4);
}

TEST(TheoryStructure, CarnahanStarlingContactAtPhiPointThree) {
  EXPECT_NEAR(th::cs_contact_value(0.3), 0.85 / (0.7 * 0.7 * 0.7), 1e-14);
}

TEST(TheoryStructure, ZFromVirialMatchesCsEquationOfState) {
  for (double phi : {0.0, 0.01, 0.1, 0.3, 0.49}) {
    EXPECT_NEAR(th::virial_compressibility(phi, th::cs_contact_value(phi)),
                th::cs_compressibility(phi), 1e-12 * th::cs_compressibility(phi))
        << "phi = " << phi;
  }
}

TEST(TheoryStructure, CarnahanStarlingReproducesExactSecondAndThirdVirialCoefficients) {
  // Z = 1 + B2 phi + B3 phi^2 + ..., exact hard-sphere values B2 = 4, B3 = 10.
  const double phi = 1e-4;
  const double Z = th::cs_compressibility(phi);
  EXPECT_NEAR((Z - 1.0) / phi, 4.0, 1e-2);
  EXPECT_NEAR((Z - 1.0 - 4.0 * phi) / (phi * phi), 10.0, 1e-2);
}

TEST(TheoryStructure, MixtureContactReducesToCsForEqualDiameters) {
  const std::vector<double> n = {0.3, 0.5, 0.1};
  const std::vector<double> sigma = {1.0, 1.0, 1.0};
  const double g = th::cs_contact_value(th::packing_fraction(n, sigma));
  for (double gij : th::bmcsl_contact_values(n, sigma)) EXPECT_NEAR(gij, g, 1e-13);
}

TEST(TheoryStructure, MixtureContactIsLargestBetweenBigSpheres) {
  const auto g = th::bmcsl_contact_values({0.2, 0.05}, {1.0, 2.0});
  EXPECT_DOUBLE_EQ(g[1], g[2]);
  EXPECT_LT(g[0], g[1]);  // small-small < small-big < big-big
  EXPECT_LT(g[1], g[3]);
}

TEST(TheoryStructure, MixtureVirialWithBoublikContactsMatchesBmcslEquationOfState) {
  const std::vector<double> n = {0.2, 0.03, 0.01};
  const std::vector<double> sigma = {1.0, 1.7, 2.5};
  const double Z = th::bmcsl_compressibility(n, sigma);
  EXPECT_NEAR(th::mixture_virial_compressibility(n, sigma, th::bmcsl_contact_values(n, sigma)), Z,
              1e-12 * Z);
}

TEST(TheoryStructure, BmcslReducesToCarnahanStarlingForOneSpecies) {
  const double n = 0.5;
  EXPECT_NEAR(th::bmcsl_compressibility({n}, {1.0}),
              th::cs_compressibility(th::packing_fraction(n, 1.0)), 1e-13);
}

TEST(TheoryStructure, EnskogPressureOfOneSpeciesIsOnePlusTwoOnePlusEPhiG) {
  const double n = 0.4, T = 1.7, e = 0.8;
  const double phi = th::packing_fraction(n, 1.0), g = th::cs_contact_value(phi);
  const auto elastic = th::single_species(n, 1.0, 2.0, 1.0);
  EXPECT_NEAR(th::enskog_pressure(elastic, {T}, {g}) / (n * T), th::virial_compressibility(phi, g),
              1e-13);
  const auto inelastic = th::single_species(n, 1.0, 2.0, e);
  EXPECT_NEAR(th::enskog_pressure(inelastic, {T}, {g}) / (n * T), 1.0 + 2.0 * (1.0 + e) * phi * g,
              1e-13);
}

TEST(TheoryStructure, EnskogPressureOfElasticMixtureMatchesBmcsl) {
  const auto mix = th::binary_mixture(0.3, 0.4, 1.0, 1.5, 1.0, 3.0, 1.0, 1.0, 1.0);
  const double T = 0.9;
  const double p = th::enskog_pressure(mix, {T, T}, th::contact_values(mix));
  EXPECT_NEAR(p / (0.3 * T), th::bmcsl_compressibility(mix.number_density, mix.diameter), 1e-12);
}

TEST(TheoryStructure, CollisionalVirialMatchesMonteCarlo) {
  // p_c(i != j) per unit n_i n_j g sigma^3 = (1/3) <w r.J>; compare with
  // enskog_pressure minus the kinetic part for a dilute pair with g = 1.
  const McIntegrals& mc = mc_reference();
  const double a = 1e-3;  // both densities
  th::Mixture mix = tracer_pair(true, true);
  mix.number_density = {a, a};
  // Collisional part of p; the i-i and j-j parts are removed with the
  // one-species pressures at the same density.
  auto pc = [](const th::Mixture& m, const std::vector<double>& t) {
    double kin = 0.0;
    for (std::size_t s = 0; s < m.species(); ++s) kin += m.number_density[s] * t[s];
    return th::enskog_pressure(m, t, ones(m.species())) - kin;
  };
  const double cross = pc(mix, {kTi, kTj}) - pc(th::single_species(a, 1.0, kMi, kE), {kTi}) -
                       pc(th::single_species(a, 1.0, kMj, kE), {kTj});
  expect_within_se(cross / (a * a), mc.virial, mc.samples, 1.0 / 3.0, "cross virial");
}

// ---------------------------------------------------------------------------
// Collision rates
// ---------------------------------------------------------------------------

TEST(TheoryCollisions, FrequencyTimesMeanFreePathIsMeanSpeed) {
  const double n = 0.05, g = 1.2, T = 2.0, m = 0.5;
  const double nu = th::enskog_collision_frequency(n, 1.0, g, T, m);
  EXPECT_NEAR(nu * th::enskog_mean_free_path(n, 1.0, g), std::sqrt(8.0 * T / (kPi * m)), 1e-13);
}

TEST(TheoryCollisions, OneSpeciesPairRateIsHalfDensityTimesFrequency) {
  const double n = 0.02, g = 1.05, T = 1.3, m = 1.0;
  const double R = th::pair_collision_rate_density(n, n, 1.0, g, T, m, T, m, true);
  EXPECT_NEAR(R, 0.5 * n * th::enskog_collision_frequency(n, 1.0, g, T, m), 1e-15);
}

TEST(TheoryCollisions, PairCollisionRateMatchesMonteCarloOverMaxwellians) {
  const McIntegrals& mc = mc_reference();
  const double R = th::pair_collision_rate_density(1.0, 1.0, 1.0, 1.0, kTi, kMi, kTj, kMj, false);
  expect_within_se(R, mc.rate, mc.samples, 1.0, "R_ij");
}

TEST(TheoryCollisions, SpeciesFrequenciesCountEachCollisionForBothPartners) {
  const auto mix = th::binary_mixture(0.1, 0.3, 1.0, 2.0, 1.0, 4.0, 0.9, 0.8, 0.7);
  const std::vector<double> T = {1.0, 2.5};
  const auto g = th::contact_values(mix);
  const auto R = th::pair_collision_rate_densities(mix, T, g);
  const auto nu = th::species_collision_frequencies(mix, T, g);
  EXPECT_DOUBLE_EQ(R[1], R[2]);
  EXPECT_NEAR(mix.number_density[0] * nu[0], 2.0 * R[0] + R[1], 1e-14);
  EXPECT_NEAR(mix.number_density[1] * nu[1], 2.0 * R[3] + R[2], 1e-14);
}

// ---------------------------------------------------------------------------
// HCS, one species
// ---------------------------------------------------------------------------

TEST(TheoryHcs, CoolingRateVanishesForElasticCollisions) {
  EXPECT_EQ(th::hcs_cooling_rate(0.1, 1.0, 1.1, 2.0, 1.0, 1.0), 0.0);
  EXPECT_EQ(th::hcs_cooling_rate_sonine(0.1, 1.0, 1.1, 2.0, 1.0, 1.0), 0.0);
  const auto mix = paper_mixture(1.0);
  EXPECT_NEAR(th::total_cooling_rate(mix, {1.0, 1.0}), 0.0, 1e-16);
}

TEST(TheoryHcs, MixtureCoolingRateReducesToOneSpeciesFormula) {
  const double n = 0.2, T = 1.4, m = 2.0, e = 0.85;
  const double g = th::cs_contact_value(th::packing_fraction(n, 1.0));
  const double zeta0 = th::hcs_cooling_rate(n, 1.0, g, T, m, e);
  EXPECT_NEAR(th::partial_cooling_rates(th::single_species(n, 1.0, m, e), {T})[0], zeta0,
              1e-14 * zeta0);
  // Two labels of the same particles behave as one species.
  const auto same = th::binary_mixture(n, 0.3, 1.0, 1.0, m, m, e, e, e);
  for (double z : th::partial_cooling_rates(same, {T, T})) EXPECT_NEAR(z, zeta0, 1e-14 * zeta0);
}

TEST(TheoryHcs, SonineA2VanishesWhenElasticAndAtInverseSqrtTwo) {
  EXPECT_EQ(th::sonine_a2(1.0), 0.0);
  EXPECT_NEAR(th::sonine_a2(1.0 / std::sqrt(2.0)), 0.0, 1e-16);
  EXPECT_GT(th::sonine_a2(0.5), 0.0);
}

TEST(TheoryHcs, SonineA2IsSmallAndNegativeAtEPointEight) {
  // 16 * 0.2 * (1 - 1.28) / (81 - 13.6 + 3.84) = -0.896 / 71.24.
  EXPECT_NEAR(th::sonine_a2(0.8), -0.896 / 71.24, 1e-15);
  const double ratio = th::hcs_cooling_rate_sonine(0.1, 1.0, 1.0, 1.0, 1.0, 0.8) /
                       th::hcs_cooling_rate(0.1, 1.0, 1.0, 1.0, 1.0, 0.8);
  EXPECT_NEAR(ratio, 1.0 + 3.0 * (-0.896 / 71.24) / 16.0, 1e-15);  // a 0.24% reduction
}

TEST(TheoryHcs, HaffLawStartsAtT0AndDecaysAsTMinusTwo) {
  const double T0 = 2.0, zeta0 = 0.3;
  EXPECT_DOUBLE_EQ(th::haff_temperature(0.0, T0, zeta0), T0);
  const double h = 1e-6;
  EXPECT_NEAR((th::haff_temperature(h, T0, zeta0) - T0) / h, -zeta0 * T0, 1e-5);
  const double t = 1e7;
  EXPECT_NEAR(t * t * th::haff_temperature(t, T0, zeta0), 4.0 * T0 / (zeta0 * zeta0),
              1e-5 * 4.0 * T0 / (zeta0 * zeta0));
}

TEST(TheoryHcs, HaffLawSolvesTheEnskogCoolingEquation) {
  // RK4 integration of dT/dt = -zeta0(T) T with the Enskog rate.
  const double n = 0.02, m = 1.0, e = 0.8, T0 = 1.0;
  const double g = th::cs_contact_value(th::packing_fraction(n, 1.0));
  auto rhs = [&](double T) { return -th::hcs_cooling_rate(n, 1.0, g, T, m, e) * T; };
  const double zeta0 = th::hcs_cooling_rate(n, 1.0, g, T0, m, e);
  double T = T0;
  const double dt = 0.01, t_end = 500.0;
  for (double t = 0.0; t < t_end - 0.5 * dt; t += dt) {
    const double k1 = rhs(T), k2 = rhs(T + 0.5 * dt * k1), k3 = rhs(T + 0.5 * dt * k2),
                 k4 = rhs(T + dt * k3);
    T += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  const double haff = th::haff_temperature(t_end, T0, zeta0);
  EXPECT_NEAR(T, haff, 1e-9 * haff);
}

TEST(TheoryHcs, CollisionsPerParticleIntegrateTheCollisionFrequency) {
  const double n = 0.02, m = 1.0, e = 0.8, T0 = 1.0, g = 1.0, t = 300.0;
  const double zeta0 = th::hcs_cooling_rate(n, 1.0, g, T0, m, e);
  const double nu0 = th::enskog_collision_frequency(n, 1.0, g, T0, m);
  const double integral = simpson(
      [&](double s) {
        return th::enskog_collision_frequency(n, 1.0, g, th::haff_temperature(s, T0, zeta0), m);
      },
      0.0, t, 20000);
  EXPECT_NEAR(th::haff_collisions_per_particle(t, nu0, zeta0), integral, 1e-9 * integral);
  EXPECT_DOUBLE_EQ(th::haff_collisions_per_particle(t, nu0, 0.0), nu0 * t);
}

// ---------------------------------------------------------------------------
// HCS, mixtures (Garzo & Dufty 1999)
// ---------------------------------------------------------------------------

TEST(TheoryMixtureHcs, GarzoDuftyRatioIsOneForEqualMasses) {
  const auto mix = th::binary_mixture(0.05, 0.3, 1.0, 1.0, 2.0, 2.0, 0.8, 0.8, 0.8);
  EXPECT_NEAR(th::hcs_temperature_ratio(mix), 1.0, 1e-13);
}

TEST(TheoryMixtureHcs, GarzoDuftyRatioIsOneWhenElastic) {
  const auto mix = th::binary_mixture(0.05, 0.3, 1.0, 2.0, 1.0, 10.0, 1.0, 1.0, 1.0);
  EXPECT_NEAR(th::hcs_temperature_ratio(mix), 1.0, 1e-13);
}

TEST(TheoryMixtureHcs, GarzoDuftyHeavySpeciesIsHotter) {
  // The paper's mixture: m_B / m_A = 0.1, e = 0.8; species 0 is A (heavy).
  EXPECT_GT(th::hcs_temperature_ratio(paper_mixture(0.8)), 1.0);
}

TEST(TheoryMixtureHcs, GarzoDuftyRatioInvertsWhenSpeciesAreSwapped) {
  const double gamma = th::hcs_temperature_ratio(paper_mixture(0.8));
  const auto swapped = th::binary_mixture(0.02, 0.5, 1.0, 1.0, 0.1, 1.0, 0.8, 0.8, 0.8);
  EXPECT_NEAR(th::hcs_temperature_ratio(swapped), 1.0 / gamma, 1e-12);
}

TEST(TheoryMixtureHcs, GarzoDuftyNonEquipartitionGrowsWithInelasticity) {
  double previous = 1.0;
  for (double e : {0.95, 0.9, 0.85, 0.8}) {
    const double gamma = th::hcs_temperature_ratio(paper_mixture(e));
    EXPECT_GT(gamma, previous) << "e = " << e;
    previous = gamma;
  }
}

TEST(TheoryMixtureHcs, GarzoDuftyPartialRatesEqualAtSolution) {
  const auto mix = th::binary_mixture(0.3, 0.25, 1.0, 1.6, 1.0, 5.0, 0.75, 0.9, 0.8);
  const auto g = th::contact_values(mix);
  const double gamma = th::hcs_temperature_ratio(mix, g);
  const auto z = th::partial_cooling_rates(mix, {gamma * 0.7, 0.7}, g);
  EXPECT_NEAR(z[0], z[1], 1e-12 * std::abs(z[1]));
  EXPECT_GT(z[1], 0.0);
}

TEST(TheoryMixtureHcs, GarzoDuftyHandlesTracerLimit) {
  const auto mix = th::binary_mixture(0.02, 0.0, 1.0, 1.0, 10.0, 1.0, 0.8, 0.8, 0.8);
  const double gamma = th::hcs_temperature_ratio(mix);
  EXPECT_GT(gamma, 1.0);
  EXPECT_TRUE(std::isfinite(gamma));
  const auto z = th::partial_cooling_rates(mix, {gamma, 1.0});
  EXPECT_NEAR(z[0], z[1], 1e-12 * z[1]);
}

TEST(TheoryMixtureHcs, PartialCoolingRatesMatchMonteCarloAtUnequalTemperatures) {
  const McIntegrals& mc = mc_reference();
  const std::vector<double> T = {kTi, kTj};
  // zeta_ij alone: species i as a tracer in j, and the reverse (g = 1).
  const double zeta_ij = th::partial_cooling_rates(tracer_pair(false, true), T, ones(2))[0];
  const double zeta_ji = th::partial_cooling_rates(tracer_pair(true, false), T, ones(2))[1];
  expect_within_se(zeta_ij, mc.dE_i, mc.samples, -1.0 / (1.5 * kTi), "zeta_ij");
  expect_within_se(zeta_ji, mc.dE_j, mc.samples, -1.0 / (1.5 * kTj), "zeta_ji");
}

TEST(TheoryMixtureHcs, DissipationMatrixSumsToTotalCoolingPower) {
  const auto mix = th::binary_mixture(0.2, 0.4, 1.0, 1.3, 1.0, 0.3, 0.7, 0.9, 0.8);
  const std::vector<double> T = {1.2, 0.6};
  const auto g = th::contact_values(mix);
  const auto W = th::pair_dissipation_rate_densities(mix, T, g);
  const double loss = W[0] + W[1] + W[3];  // i <= j
  const double zeta = th::total_cooling_rate(mix, T, g);
  const double thermal = 1.5 * (mix.number_density[0] * T[0] + mix.number_density[1] * T[1]);
  EXPECT_NEAR(loss, zeta * thermal, 1e-13 * loss);
}

TEST(TheoryMixtureHcs, ElasticExchangeConservesEnergyAndCoolsTheHotterSpecies) {
  const auto mix = th::binary_mixture(0.1, 0.5, 1.0, 1.0, 1.0, 0.1, 1.0, 1.0, 1.0);
  const std::vector<double> T = {2.0, 1.0};
  const auto z = th::partial_cooling_rates(mix, T);
  EXPECT_GT(z[0], 0.0);
  EXPECT_LT(z[1], 0.0);
  EXPECT_NEAR(th::total_cooling_rate(mix, T), 0.0, 1e-15);
}

TEST(TheoryMixtureHcs, RelaxationSolverAgreesWithBisectionForTwoSpecies) {
  const auto mix = paper_mixture(0.8);
  const auto g = th::contact_values(mix);
  const auto theta = th::hcs_temperature_fractions(mix, g);
  EXPECT_NEAR(theta[0] / theta[1], th::hcs_temperature_ratio(mix, g), 1e-9);
  EXPECT_NEAR(0.5 * theta[0] + 0.5 * theta[1], 1.0, 1e-12);
}

TEST(TheoryMixtureHcs, ThreeSpeciesHcsHasEqualPartialCoolingRates) {
  th::Mixture mix;
  mix.number_density = {0.01, 0.02, 0.005};
  mix.diameter = {1.0, 1.2, 0.8};
  mix.mass = {1.0, 0.3, 3.0};
  mix.restitution = {0.8, 0.85, 0.9, 0.85, 0.9, 0.75, 0.9, 0.75, 0.95};
  const auto g = th::contact_values(mix);
  const auto theta = th::hcs_temperature_fractions(mix, g);
  const auto z = th::partial_cooling_rates(mix, theta, g);
  EXPECT_NEAR(z[0], z[1], 1e-9 * z[1]);
  EXPECT_NEAR(z[2], z[1], 1e-9 * z[1]);
}

// ---------------------------------------------------------------------------
// Diffusion and VACF
// ---------------------------------------------------------------------------

TEST(TheoryDiffusion, DiffusionScalesAsSqrtTOverM) {
  const double D = th::enskog_self_diffusion(0.1, 1.0, 1.2, 1.0, 1.0);
  EXPECT_NEAR(th::enskog_self_diffusion(0.1, 1.0, 1.2, 4.0, 1.0), 2.0 * D, 1e-14);
  EXPECT_NEAR(th::enskog_self_diffusion(0.1, 1.0, 1.2, 1.0, 4.0), 0.5 * D, 1e-14);
  EXPECT_NEAR(th::enskog_self_diffusion(0.1, 1.0, 1.2, 3.0, 3.0), D, 1e-14);
}

TEST(TheoryDiffusion, DiffusionIsInverseInDensitySigmaSquaredAndContact) {
  const double D = th::enskog_self_diffusion(0.1, 1.0, 1.0, 1.0, 1.0);
  EXPECT_NEAR(D, 3.0 / (8.0 * 0.1) / std::sqrt(kPi), 1e-14);
  EXPECT_NEAR(th::enskog_self_diffusion(0.2, 1.0, 1.5, 1.0, 1.0), D / 3.0, 1e-14);
  EXPECT_NEAR(th::enskog_self_diffusion(0.1, 2.0, 1.0, 1.0, 1.0), D / 4.0, 1e-14);
}

TEST(TheoryDiffusion, GreenKuboIntegralOfVacfGivesDiffusion) {
  const double T = 1.3, m = 0.7, D = th::enskog_self_diffusion(0.05, 1.0, 1.1, T, m);
  const double tau = th::velocity_relaxation_time(D, T, m);
  const double integral =
      simpson([&](double t) { return th::enskog_vacf(t, T, m, D); }, 0.0, 60.0 * tau, 20000);
  EXPECT_NEAR(integral / 3.0, D, 1e-10 * D);
  EXPECT_DOUBLE_EQ(th::enskog_vacf(0.0, T, m, D), 3.0 * T / m);
}

TEST(TheoryDiffusion, PersistenceRateOfElasticGasIsInverseRelaxationTime) {
  const double n = 0.1, T = 1.7, m = 0.4;
  const double g = th::cs_contact_value(th::packing_fraction(n, 1.0));
  const double nu =
      th::species_velocity_persistence_rates(th::single_species(n, 1.0, m, 1.0), {T}, {g})[0];
  const double D = th::enskog_self_diffusion(n, 1.0, g, T, m);
  EXPECT_NEAR(nu, 1.0 / th::velocity_relaxation_time(D, T, m), 1e-13 * nu);
}

TEST(TheoryDiffusion, ElasticMixtureDiffusionObeysBlancLaw) {
  const auto mix = th::binary_mixture(0.1, 0.3, 1.0, 1.8, 1.0, 6.0, 1.0, 1.0, 1.0);
  const double T = 1.1;
  const auto g = th::contact_values(mix);
  const auto D = th::species_self_diffusion(mix, {T, T}, g);
  const double n = 0.1;
  const std::size_t S = 2;
  for (std::size_t i = 0; i < S; ++i) {
    double inv = 0.0;
    for (std::size_t j = 0; j < S; ++j) {
      const double sij = 0.5 * (mix.diameter[i] + mix.diameter[j]);
      const double mred = mix.mass[i] * mix.mass[j] / (mix.mass[i] + mix.mass[j]);
      // First Chapman-Enskog binary diffusion coefficient (Chapman & Cowling).
      const double Dij = 3.0 / (8.0 * n * sij * sij * g[i * S + j]) * std::sqrt(T / (2 * kPi * mred));
      inv += mix.number_density[j] / n / Dij;
    }
    EXPECT_NEAR(D[i], 1.0 / inv, 1e-13 * D[i]);
  }
}

TEST(TheoryDiffusion, PersistenceRateMatchesMonteCarlo) {
  const McIntegrals& mc = mc_reference();
  const double nu_ij = th::species_velocity_persistence_rates(tracer_pair(false, true),
                                                              {kTi, kTj}, ones(2))[0];
  expect_within_se(nu_ij, mc.persist, mc.samples, -1.0 / (3.0 * kTi / kMi), "nu_ij");
}

TEST(TheoryDiffusion, HcsVacfReducesToExponentialWithoutCooling) {
  EXPECT_NEAR(th::hcs_vacf(2.0, 5.0, 1.5, 0.5, 0.4, 0.0), 3.0 * 1.5 / 0.5 * std::exp(-0.4 * 3.0),
              1e-14);
  // Small cooling rate: continuous limit.
  EXPECT_NEAR(th::hcs_vacf(2.0, 5.0, 1.5, 0.5, 0.4, 1e-9), th::hcs_vacf(2.0, 5.0, 1.5, 0.5, 0.4, 0.0),
              1e-7);
}

TEST(TheoryDiffusion, HcsVacfIntegralGivesHcsDiffusionAtLongTimes) {
  const double n = 0.02, m = 1.0, e = 0.8, T0 = 1.0;
  const auto mix = th::single_species(n, 1.0, m, e);
  const auto g = th::contact_values(mix);
  const double zeta0 = th::total_cooling_rate(mix, {T0}, g);
  const double nu0 = th::species_velocity_persistence_rates(mix, {T0}, g)[0];
  const double t = 20.0 / zeta0;
  const double integral = simpson([&](double s) { return th::hcs_vacf(s, t, T0, m, nu0, zeta0); },
                                  0.0, t, 400000);
  const double D = th::hcs_species_self_diffusion(mix, {th::haff_temperature(t, T0, zeta0)}, g)[0];
  EXPECT_NEAR(integral / 3.0, D, 1e-6 * D);
}

TEST(TheoryDiffusion, HcsDiffusionOfOneSpeciesIsFourOverOnePlusESquaredTimesEnskog) {
  const double n = 0.1, m = 1.0, e = 0.7, T = 2.0;
  const double g = th::cs_contact_value(th::packing_fraction(n, 1.0));
  const double D = th::hcs_species_self_diffusion(th::single_species(n, 1.0, m, e), {T}, {g})[0];
  EXPECT_NEAR(D, 4.0 / ((1 + e) * (1 + e)) * th::enskog_self_diffusion(n, 1.0, g, T, m), 1e-13 * D);
}

// ---------------------------------------------------------------------------
// Shear-mode instability
// ---------------------------------------------------------------------------

TEST(TheoryShearMode, ElasticGasIsStableInAnyBox) {
  EXPECT_EQ(th::shear_mode_critical_wavenumber(0.02, 1.0, 1.0), 0.0);
  EXPECT_TRUE(std::isinf(th::shear_mode_critical_length(0.02, 1.0, 1.0)));
  EXPECT_TRUE(th::box_is_shear_stable(1e9, 0.02, 1.0, 1.0));
}

TEST(TheoryShearMode, CriticalLengthShrinksWithInelasticity) {
  double previous = th::shear_mode_critical_length(0.02, 1.0, 0.99);
  for (double e : {0.95, 0.9, 0.85, 0.8}) {
    const double L = th::shear_mode_critical_length(0.02, 1.0, e);
    EXPECT_LT(L, previous) << "e = " << e;
    previous = L;
  }
}

TEST(TheoryShearMode, CriticalLengthScalesWithMeanFreePath) {
  const double L1 = th::shear_mode_critical_length(0.02, 1.0, 0.9);
  EXPECT_NEAR(th::shear_mode_critical_length(0.04, 1.0, 0.9), 0.5 * L1, 1e-12 * L1);
  EXPECT_NEAR(th::shear_mode_critical_length(0.02, 1.0, 0.9, 1.1), L1 / 1.1, 1e-12 * L1);
  EXPECT_TRUE(th::box_is_shear_stable(0.99 * L1, 0.02, 1.0, 0.9));
  EXPECT_FALSE(th::box_is_shear_stable(1.01 * L1, 0.02, 1.0, 0.9));
}

TEST(TheoryShearMode, AmplificationIsOneAtThresholdAndGrowsBelowIt) {
  const double k = th::shear_mode_critical_wavenumber(0.02, 1.0, 0.8);
  const double zeta0 = 0.01, t = 1000.0;
  EXPECT_DOUBLE_EQ(th::shear_mode_amplification(t, zeta0, k, k), 1.0);
  EXPECT_GT(th::shear_mode_amplification(t, zeta0, 0.5 * k, k), 1.0);
  EXPECT_LT(th::shear_mode_amplification(t, zeta0, 2.0 * k, k), 1.0);
  // k -> 0: the scaled amplitude grows like 1/sqrt(T) (momentum conserved).
  EXPECT_NEAR(th::shear_mode_amplification(t, zeta0, 0.0, k), 1.0 + 0.5 * zeta0 * t, 1e-12);
}

// ---------------------------------------------------------------------------
// Input checking
// ---------------------------------------------------------------------------

TEST(TheoryInput, OutOfDomainInputThrows) {
  EXPECT_THROW(th::cs_contact_value(1.0), std::invalid_argument);
  EXPECT_THROW(th::cs_contact_value(-0.1), std::invalid_argument);
  EXPECT_THROW(th::sonine_a2(1.1), std::invalid_argument);
  EXPECT_THROW(th::packing_fraction({0.1}, {1.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(th::binary_mixture(0.1, 1.5, 1, 1, 1, 1, 1, 1, 1), std::invalid_argument);
  const auto mix = paper_mixture(0.8);
  EXPECT_THROW(th::partial_cooling_rates(mix, {1.0}), std::invalid_argument);
  EXPECT_THROW(th::partial_cooling_rates(mix, {1.0, -1.0}), std::invalid_argument);
  th::Mixture asym = mix;
  asym.restitution = {0.8, 0.7, 0.9, 0.8};
  EXPECT_THROW(th::total_cooling_rate(asym, {1.0, 1.0}), std::invalid_argument);
  th::Mixture three = mix;
  three.number_density.push_back(0.01);
  three.diameter.push_back(1.0);
  three.mass.push_back(1.0);
  three.restitution.assign(9, 0.8);
  EXPECT_THROW(th::hcs_temperature_ratio(three), std::invalid_argument);
}
