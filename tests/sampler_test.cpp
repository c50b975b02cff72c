// The measurements (engine/src/sampler.cpp): temperatures and their ratio,
// the Enskog cooling rate, the velocity distributions and their moments, the
// two-time VACF and the height profiles with the error of their fit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "engine.hpp"
#include "granmix/parameters.hpp"
#include "granmix/simulation.hpp"
#include "initial_state.hpp"
#include "model.hpp"
#include "sampler.hpp"
#include "serialize.hpp"
#include "granmix/statistics.hpp"
#include "granmix/theory.hpp"
#include "test_support.hpp"

namespace granmix {
namespace {

using test::periodic_gas;

TEST(Observables, TemperatureRatioIsUndefinedWhenASpeciesIsEmpty) {
  // one particle of two species: T_B has no particle to be measured on
  Simulation sim(test::vibrated_binary(1, 0.9, 8));
  EXPECT_TRUE(std::isnan(sim.samples().front().temperature_ratio));
}

TEST(Observables, TemperatureRatioIsUndefinedForOneSpecies) {
  // there is no T_B: the ratio is NaN, never a made-up 1 that figures would plot
  Spec spec = test::vibrated_binary(200, 0.9, 8);
  spec.system.species.resize(1);
  spec.system.species[0].fraction = 1.0;
  spec.system.restitution = restitution_from_like({0.9});
  Simulation sim(spec);
  EXPECT_TRUE(std::isnan(sim.samples().front().temperature_ratio));
}

// A species whose fraction rounds to no particle has no temperature: the
// Enskog rate is that of the species present, at their actual density (not
// 0 for the whole gas).
TEST(Observables, TheEnskogCoolingRateLeavesOutASpeciesWithNoParticles) {
  Spec spec = periodic_gas(200, 0.05, 0.8, 8);
  spec.system.species = {SpeciesSpec{"A", 1.0, 1.0, 0.999}, SpeciesSpec{"B", 0.1, 1.0, 0.001}};
  spec.system.restitution = restitution_from_like({0.8, 0.8});
  Simulation sim(spec);
  sim.advance_to(1.0);
  const Sample& s = sim.samples().back();
  ASSERT_EQ(s.temperature[1], 0.0);  // species B: no particle
  theory::Mixture one;
  one.number_density = {0.05};  // all 200 particles are A
  one.diameter = {1.0};
  one.mass = {1.0};
  one.restitution = {0.8};
  EXPECT_GT(s.enskog_cooling_rate, 0.0);
  EXPECT_DOUBLE_EQ(s.enskog_cooling_rate, theory::total_cooling_rate(one, {s.temperature[0]}));
}

TEST(Observables, AHeightProfileOfTwoBinsHasNoFit) {
  // a line through two points is no fit of T(z): NaN, not T0 = 0 and lambda = 0
  Spec spec = test::vibrated_binary(500, 0.9, 8);
  spec.run.profile_bins = 2;
  spec.run.relax_time = 1.0;
  spec.run.time = 10.0;
  spec.run.vacf_waiting_times = {1.0};
  Simulation sim(spec);
  sim.advance_to(spec.run.time);
  const HeightProfiles p = sim.height_profiles();
  ASSERT_GT(p.samples, 0u);
  EXPECT_TRUE(std::isnan(p.fit_lambda));
  EXPECT_TRUE(std::isnan(p.fit_t0));
}

// Segregation: each species' mean height above the plate's surface and its
// spread, and the ratio of the first two, as the snapshot at the sample's
// time gives them (the plate moving, grains riding it); none in a periodic
// box.
TEST(Observables, EachSpeciesHeightAboveThePlateIsThatOfTheSnapshot) {
  Spec spec = test::vibrated_binary(500, 0.9, 12);
  spec.system.gravity = 1.0;
  spec.system.species[1].diameter = 2.0;
  spec.system.number_density = 0.05;
  Simulation sim(spec);
  sim.advance_to(7.3);
  sim.advance_to(8.0);  // the sample at tau = 8, the plate at phase 0
  const Sample& s = sim.samples().back();
  ASSERT_EQ(s.tau, 8.0);
  const Snapshot snap = sim.snapshot();
  double sum[2] = {0, 0}, sum2[2] = {0, 0}, count[2] = {0, 0};
  for (std::size_t i = 0; i < snap.species.size(); ++i) {
    const int a = snap.species[i];
    const double h = snap.position[3 * i + 2] - snap.plate_height;
    sum[a] += h, sum2[a] += h * h, count[a] += 1;
  }
  ASSERT_EQ(s.mean_height.size(), 2u);
  for (int a = 0; a < 2; ++a) {
    const double mean = sum[a] / count[a];
    EXPECT_NEAR(s.mean_height[a], mean, 1e-12 * mean) << a;
    EXPECT_NEAR(s.height_spread[a], std::sqrt(sum2[a] / count[a] - mean * mean), 1e-9) << a;
    EXPECT_GT(s.height_spread[a], 0.1) << a;
  }
  EXPECT_NEAR(s.height_ratio, s.mean_height[0] / s.mean_height[1], 1e-15);
  const Sample& periodic = Simulation(periodic_gas(100, 0.1, 0.9, 3)).samples().front();
  EXPECT_TRUE(periodic.mean_height.empty());
  EXPECT_TRUE(std::isnan(periodic.height_ratio));
}

TEST(Vacf, StartsAtOneAndItsRawValueIsTheMeanSquareVelocity) {
  Spec spec = test::vibrated_binary(3000, 0.9, 12);
  spec.run.time = 30.0;
  spec.run.vacf_waiting_times = {10.0, 20.0};
  Simulation sim(spec);
  sim.advance_to(1e9);
  const VacfResult v = sim.vacf();
  ASSERT_EQ(v.species, 2u);
  for (std::size_t w = 0; w < 2; ++w) {
    const Sample& at_wait = sim.samples()[static_cast<std::size_t>(v.waiting_times[w] + spec.run.relax_time)];
    ASSERT_DOUBLE_EQ(at_wait.tau, v.waiting_times[w]);
    for (std::size_t a = 0; a < 2; ++a) {
      EXPECT_DOUBLE_EQ(v.at(v.normalized, w, 0, a), 1.0);
      // float storage of the origin velocities: agreement to ~1e-7
      EXPECT_NEAR(v.at(v.raw, w, 0, a) / (3.0 * at_wait.mean_square_velocity[a]), 1.0, 1e-6);
    }
  }
  // lags beyond the run are not reached for the later waiting time
  EXPECT_TRUE(std::isnan(v.at(v.raw, 1, v.lag.size() - 1, 0)));
  // the light species forgets its velocity faster than the heavy one
  EXPECT_LT(v.at(v.normalized, 0, 5, 1), v.at(v.normalized, 0, 5, 0));
}

// In a periodic box only collisions change the energy, dE/dt = -zeta E, so
// the paper form's factor exp(integral of zeta from tau_w to tau) must be
// E(tau_w) / E(tau). (It averaged the rates at the ends of each interval,
// each the rate of the interval before: 1.3% off here at tau = 10.)
TEST(Vacf, ThePaperFormsCoolingFactorIsTheEnergyRatioInAPeriodicBox) {
  Spec spec = periodic_gas(3000, 0.1, 0.8, 14);
  spec.run.time = 10.0;
  spec.run.sample_interval = 0.5;
  spec.run.vacf_waiting_times = {1.0};
  Simulation sim(spec);
  sim.advance_to(1e9);
  const VacfResult v = sim.vacf();
  const auto energy = [&](std::size_t k) { return sim.samples()[k].kinetic_energy[0]; };
  const std::size_t first = 2;  // tau = 1
  ASSERT_DOUBLE_EQ(sim.samples()[first].tau, 1.0);
  ASSERT_LT(energy(sim.samples().size() - 1), 0.6 * energy(first));  // it did cool
  for (std::size_t k = 1; k < v.lag.size(); ++k) {
    // one species: chi = 1, so paper_form / A is the cooling factor alone
    const double factor = v.at(v.paper_form, 0, k, 0) / v.at(v.normalized, 0, k, 0);
    EXPECT_NEAR(factor / (energy(first) / energy(first + k)), 1.0, 1e-3) << "lag " << v.lag[k];  // trapezoid error: 1.3e-4
  }
}

// A display that follows the run applies vacf_changes(seen) after each
// stretch of samples; with several origins per waiting time, later origins
// change lags already shown. What it holds at the end must be vacf().raw
// exactly, and each stretch's changes are in proportion to its samples.
TEST(Vacf, ChangesSinceASampleRebuildTheRawVacfExactly) {
  Spec spec = test::vibrated_binary(600, 0.9, 15);
  spec.run.time = 12.0;
  spec.run.sample_interval = 0.25;
  spec.run.vacf_waiting_times = {1.0, 4.0};
  spec.run.vacf_origins = 3;
  spec.run.vacf_origin_spacing = 0.75;
  Simulation sim(spec);
  const std::size_t lags = sim.vacf().lag.size(), W = 2, S = 2;
  std::vector<double> shown(W * lags * S, std::numeric_limits<double>::quiet_NaN());
  std::size_t seen = 0, most_changes = 0;
  for (double tau = -spec.run.relax_time; !sim.finished(); tau += 0.7) {
    sim.advance_to(tau);
    const std::vector<VacfPoint> changes = sim.vacf_changes(seen);
    const std::size_t new_samples = sim.samples().size() - seen;
    most_changes = std::max(most_changes, changes.size());
    EXPECT_LE(changes.size(), new_samples * W * 3) << "at most one value per new sample and origin";
    for (const VacfPoint& p : changes) {
      ASSERT_LT(p.waiting_time, W);
      ASSERT_LT(p.lag, lags);
      ASSERT_EQ(p.raw.size(), S);
      for (std::size_t a = 0; a < S; ++a) shown[(p.waiting_time * lags + p.lag) * S + a] = p.raw[a];
    }
    seen = sim.samples().size();
  }
  EXPECT_GT(most_changes, 0u);
  EXPECT_TRUE(sim.vacf_changes(seen).empty());
  const VacfResult v = sim.vacf();
  ASSERT_EQ(v.raw.size(), shown.size());
  std::size_t values = 0;
  for (std::size_t slot = 0; slot < shown.size(); ++slot) {
    if (std::isnan(v.raw[slot])) {
      EXPECT_TRUE(std::isnan(shown[slot])) << "slot " << slot;
    } else {
      EXPECT_EQ(shown[slot], v.raw[slot]) << "slot " << slot;
      ++values;
    }
  }
  EXPECT_GT(values, W * S * 20);
}

// The VACF's storage grows with the lags reached, not with run.time: the
// engine of a run configured 1000 times longer holds the same after the
// same simulated time.
TEST(Vacf, StorageGrowsWithTheRunNotWithItsConfiguredLength) {
  auto memory_after = [](double time) {
    Spec spec = test::vibrated_binary(500, 0.9, 16);
    spec.run.time = time;
    spec.run.sample_interval = 0.1;
    spec.run.vacf_waiting_times = {1.0, 2.0, 3.0};
    Simulation sim(spec);
    sim.advance_to(5.0);
    return sim.memory_bytes();
  };
  EXPECT_EQ(memory_after(10.0), memory_after(1e4));
}

TEST(HeightProfiles, DensityIntegratesToTheNumberDensityAndTheFitIsFinite) {
  Spec spec = test::vibrated_binary(4000, 0.9, 13);
  spec.run.time = 40.0;
  spec.run.profile_bins = 16;
  Simulation sim(spec);
  sim.advance_to(1e9);
  const HeightProfiles p = sim.height_profiles();
  ASSERT_EQ(p.z.size(), 16u);
  EXPECT_EQ(p.samples, 21u);  // tau = 20, 21, ..., 40
  double total = 0.0;
  for (double d : p.density) total += d * p.bin_width;
  const auto box = sim.box();
  EXPECT_NEAR(total / box[2], spec.system.number_density, 1e-12);
  EXPECT_TRUE(std::isfinite(p.fit_lambda));
  EXPECT_GT(p.fit_t0, 0.0);
}

// The error of lambda comes from 10 time blocks of the second half. It must
// describe the scatter of lambda between independent runs: over 6 seeds the
// run-to-run standard deviation and the mean block error agree within a
// factor of 3 (a regression error over the correlated bins of one profile
// would not have to).
TEST(HeightProfiles, TheFitErrorFromTimeBlocksMatchesTheScatterBetweenRuns) {
  std::vector<double> lambda, error;
  for (std::uint64_t seed : {21, 22, 23, 24, 25, 26}) {
    Spec spec = test::vibrated_binary(2000, 0.9, seed);
    spec.run.time = 400.0;
    spec.run.profile_bins = 16;
    Simulation sim(spec);
    sim.advance_to(1e9);
    const HeightProfiles p = sim.height_profiles();
    ASSERT_EQ(p.fit_lambda_blocks, 10u);
    ASSERT_GT(p.fit_lambda_stderr, 0.0);
    lambda.push_back(p.fit_lambda);
    error.push_back(p.fit_lambda_stderr);
  }
  const Estimate over_seeds = mean_and_error(lambda);
  const double scatter = over_seeds.error * std::sqrt(static_cast<double>(lambda.size()));  // run-to-run sd
  const double mean_error = mean_and_error(error).mean;
  std::printf("lambda over seeds: mean %.4g, run-to-run sd %.3g, mean block error %.3g\n", over_seeds.mean, scatter,
              mean_error);
  EXPECT_LT(mean_error, 3.0 * scatter);
  EXPECT_GT(mean_error, scatter / 3.0);
}

// ---- velocity distributions -------------------------------------------------------

// a2, the kurtosis and both histograms of a sample are those of the snapshot
// at its time, recomputed here from the velocities (c = v / sqrt(2 T_a/m_a)).
TEST(VelocityDistribution, MomentsAndHistogramsAreThoseOfTheSnapshot) {
  namespace vb = velocity_bins;
  Spec spec = periodic_gas(800, 0.05, 0.8, 21);
  spec.system.species = {SpeciesSpec{"A", 1.0, 1.0, 0.5}, SpeciesSpec{"B", 0.1, 1.0, 0.5}};
  spec.system.restitution = restitution_from_like({0.8, 0.8});
  Simulation sim(spec);
  sim.advance_to(5.0);
  const Sample& s = sim.samples().back();
  ASSERT_NEAR(s.tau, 5.0, 1e-12);
  const Snapshot snap = sim.snapshot();
  ASSERT_EQ(s.sonine_a2.size(), 2u);
  ASSERT_EQ(s.velocity_distribution.size(), 2u * vb::kComponentBins);
  ASSERT_EQ(s.speed_distribution.size(), 2u * vb::kSpeedBins);
  for (std::size_t a = 0; a < 2; ++a) {
    double n = 0, v2 = 0, v4 = 0, c4 = 0;
    for (std::size_t i = 0; i < snap.species.size(); ++i) {
      if (snap.species[i] != a) continue;
      const double* v = &snap.velocity[3 * i];
      const double w = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
      n += 1;
      v2 += w;
      v4 += w * w;
      for (int d = 0; d < 3; ++d) c4 += std::pow(v[d], 4);
    }
    EXPECT_NEAR(s.sonine_a2[a], 0.6 * n * v4 / (v2 * v2) - 1.0, 1e-12) << a;
    EXPECT_NEAR(s.velocity_kurtosis[a], 3.0 * n * c4 / (v2 * v2), 1e-12) << a;
    // the histograms: counts of the components and speeds in units of the thermal speed
    const double scale = std::sqrt(1.5 * n / v2);
    std::vector<double> comp(vb::kComponentBins, 0.0), speed(vb::kSpeedBins, 0.0);
    for (std::size_t i = 0; i < snap.species.size(); ++i) {
      if (snap.species[i] != a) continue;
      double c2 = 0;
      for (int d = 0; d < 3; ++d) {
        const double c = snap.velocity[3 * i + d] * scale;
        c2 += c * c;
        const auto k = static_cast<long>(std::floor((c + 5.0) / 0.2));
        if (k >= 0 && k < 50) comp[static_cast<std::size_t>(k)] += 1;
      }
      const auto k = static_cast<long>(std::floor(std::sqrt(c2) / 0.2));
      if (k < 25) speed[static_cast<std::size_t>(k)] += 1;
    }
    double integral = 0;
    for (std::size_t k = 0; k < vb::kComponentBins; ++k) {
      EXPECT_NEAR(s.velocity_distribution[a * vb::kComponentBins + k], comp[k] / (3 * n * 0.2), 1e-12) << a << " " << k;
      integral += s.velocity_distribution[a * vb::kComponentBins + k] * vb::kWidth;
    }
    EXPECT_NEAR(integral, 1.0, 1e-12);  // nothing beyond |c_x| = 5 here
    integral = 0;
    for (std::size_t k = 0; k < vb::kSpeedBins; ++k) {
      EXPECT_NEAR(s.speed_distribution[a * vb::kSpeedBins + k], speed[k] / (n * 0.2), 1e-12) << a << " " << k;
      integral += s.speed_distribution[a * vb::kSpeedBins + k] * vb::kWidth;
    }
    EXPECT_NEAR(integral, 1.0, 1e-12);
  }
}

// A species without particles has no distribution: NaN moments, empty bins.
TEST(VelocityDistribution, AnEmptySpeciesHasNaNMoments) {
  Spec spec = periodic_gas(200, 0.05, 0.8, 8);
  spec.system.species = {SpeciesSpec{"A", 1.0, 1.0, 0.999}, SpeciesSpec{"B", 0.1, 1.0, 0.001}};
  spec.system.restitution = restitution_from_like({0.8, 0.8});
  Simulation sim(spec);
  const Sample& s = sim.samples().front();
  EXPECT_TRUE(std::isnan(s.sonine_a2[1]));
  EXPECT_TRUE(std::isnan(s.velocity_kurtosis[1]));
  EXPECT_TRUE(std::isfinite(s.sonine_a2[0]));
  for (std::size_t k = 0; k < velocity_bins::kSpeedBins; ++k) EXPECT_EQ(s.speed_distribution[velocity_bins::kSpeedBins + k], 0.0);
}

// The mean of a series over consecutive blocks of samples from `first` on,
// with the standard error over the blocks (each several collision times long).
Estimate block_mean(const std::vector<Sample>& samples, std::size_t first, std::size_t blocks,
                    double (*get)(const Sample&)) {
  const std::size_t per_block = (samples.size() - first) / blocks;
  std::vector<double> means;
  for (std::size_t b = 0; b < blocks; ++b) {
    double sum = 0;
    for (std::size_t i = 0; i < per_block; ++i) sum += get(samples[first + b * per_block + i]);
    means.push_back(sum / static_cast<double>(per_block));
  }
  return mean_and_error(means);
}

// An elastic gas in equilibrium is Maxwellian: a2 = 0 and kurtosis 3 within
// 4 standard errors (12 blocks of 10 samples, a sample every ~2 collisions per
// particle), and the component density at c = 0 that of exp(-c^2)/sqrt(pi).
TEST(VelocityDistribution, AnElasticGasIsMaxwellian) {
  Spec spec = periodic_gas(2000, 0.05, 1.0, 31);
  const double nu = theory::enskog_collision_frequency(0.05, 1.0, theory::cs_contact_value(theory::packing_fraction(0.05, 1.0)), 1.0, 1.0);
  spec.run.relax_time = 20.0 / nu;
  spec.run.sample_interval = 2.0 / nu;
  spec.run.time = 120 * spec.run.sample_interval;
  Simulation sim(spec);
  sim.advance_to(spec.run.time);
  const std::vector<Sample>& samples = sim.samples();
  std::size_t first = 0;
  while (samples[first].tau < 0.5 * spec.run.sample_interval) ++first;
  const Estimate a2 = block_mean(samples, first, 12, [](const Sample& s) { return s.sonine_a2[0]; });
  const Estimate kurtosis = block_mean(samples, first, 12, [](const Sample& s) { return s.velocity_kurtosis[0]; });
  std::printf("elastic gas: a2 = %.4f +- %.4f, kurtosis = %.4f +- %.4f\n", a2.mean, a2.error, kurtosis.mean, kurtosis.error);
  EXPECT_LT(std::abs(a2.mean), 4.0 * a2.error);
  EXPECT_LT(a2.error, 0.005);
  EXPECT_LT(std::abs(kurtosis.mean - 3.0), 4.0 * kurtosis.error);
  // the two bins around c_x = 0, [-0.2, 0) and [0, 0.2): the Maxwellian's mean over each
  const Estimate centre = block_mean(samples, first, 12, [](const Sample& s) {
    return 0.5 * (s.velocity_distribution[24] + s.velocity_distribution[25]);
  });
  const double maxwellian = std::erf(0.2) / 2.0 / 0.2;  // (1/0.2) int_0^0.2 exp(-c^2)/sqrt(pi) dc
  EXPECT_LT(std::abs(centre.mean - maxwellian), 4.0 * centre.error + 1e-3) << centre.mean << " vs " << maxwellian;
}

// The homogeneous cooling state of smooth inelastic spheres at e = 0.5 has
// a2 = 16(1-e)(1-2e^2)/(81-17e+30e^2(1-e)) = 0.0525 (van Noije & Ernst,
// Granular Matter 1, 57 (1998); theory::sonine_a2), measured here once per
// collision per particle from 15 to 60 (the Maxwellian start relaxes within
// a few) in a box far below the clustering length (L / L_c ~ 0.3). The
// allowance, 0.01 besides 3 standard errors, is for what the linear first
// Sonine approximation leaves out: a2^2 terms and the third Sonine
// coefficient a3, which is of the order of a2 at strong dissipation
// (Brilliantov & Poeschel, Europhys. Lett. 74, 424 (2006)). The kurtosis is
// 3 (1 + a2) for an isotropic distribution.
TEST(VelocityDistribution, TheHomogeneousCoolingStateHasTheSonineA2OfVanNoijeAndErnst) {
  const double e = 0.5, n = 0.02;
  Spec spec = periodic_gas(2000, n, e, 41);
  const double g = theory::cs_contact_value(theory::packing_fraction(n, 1.0));
  const double nu = theory::enskog_collision_frequency(n, 1.0, g, 1.0, 1.0);
  const double zeta = theory::hcs_cooling_rate(n, 1.0, g, 1.0, 1.0, e);
  // collisions per particle by tau: (2 nu / zeta) ln(1 + zeta tau / 2); 60 of them
  const double t_end = 2.0 / zeta * std::expm1(60.0 * zeta / (2.0 * nu));
  spec.run.relax_time = 10.0 / nu;
  spec.run.time = t_end;
  spec.run.sample_interval = t_end / 4000.0;
  Simulation sim(spec);
  sim.advance_to(t_end);
  // the first sample past each whole collision per particle from 15 on (the
  // cooling gas's clock: samples a fixed time apart crowd at the end)
  std::vector<Sample> picked;
  const Sample* start = nullptr;
  double next = 15.0;
  for (const Sample& s : sim.samples()) {
    if (s.tau < -1e-12) continue;
    if (!start) start = &s;
    const double c = 2.0 * static_cast<double>(s.counters.pair_collisions - start->counters.pair_collisions) / 2000.0;
    if (c < next) continue;
    next = std::floor(c) + 1.0;
    picked.push_back(s);
  }
  ASSERT_GE(picked.size(), 40u);
  const Estimate a2 = block_mean(picked, 0, 9, [](const Sample& s) { return s.sonine_a2[0]; });
  const Estimate kurtosis = block_mean(picked, 0, 9, [](const Sample& s) { return s.velocity_kurtosis[0]; });
  const double theory_a2 = theory::sonine_a2(e);
  std::printf("HCS e = 0.5: a2 = %.4f +- %.4f (theory %.4f), kurtosis = %.4f +- %.4f, %zu samples\n", a2.mean,
              a2.error, theory_a2, kurtosis.mean, kurtosis.error, picked.size());
  EXPECT_NEAR(theory_a2, 0.0525, 5e-5);
  EXPECT_LT(std::abs(a2.mean - theory_a2), 0.01 + 3.0 * a2.error);
  EXPECT_GT(a2.mean - 4.0 * a2.error, 0.02);  // told apart from the Maxwellian
  EXPECT_LT(std::abs(kurtosis.mean - 3.0 * (1.0 + theory_a2)), 0.03 + 3.0 * kurtosis.error);
}

// ---- mean-square displacement -----------------------------------------------------

// Before the first collisions the motion is ballistic, MSD = <v^2> tau^2, and a
// particle crossing the periodic boundary does not jump: at tau = 0.05 mean
// free times (no collision yet for 95 %) the MSD is ballistic, and at 2 mean
// free times (each particle has covered about half the box side, many across
// its edge) it lies between half and all of the ballistic value, where a
// missed crossing would add a box side squared.
TEST(Displacement, BallisticAtFirstAndUnwrappedAcrossThePeriodicBoundary) {
  Spec spec = periodic_gas(2000, 0.02, 1.0, 51);
  const double g = theory::cs_contact_value(theory::packing_fraction(0.02, 1.0));
  const double nu = theory::enskog_collision_frequency(0.02, 1.0, g, 1.0, 1.0);
  spec.run.relax_time = 10.0 / nu;
  spec.run.sample_interval = 0.05 / nu;
  spec.run.time = 40 * spec.run.sample_interval;
  Simulation sim(spec);
  sim.advance_to(spec.run.time);
  const std::vector<Sample>& samples = sim.samples();
  std::size_t zero = 0;
  while (samples[zero].tau < -1e-9) ++zero;
  EXPECT_TRUE(std::isnan(samples[zero - 1].mean_square_displacement[0]));  // before tau = 0
  EXPECT_EQ(samples[zero].mean_square_displacement[0], 0.0);
  const Sample& early = samples[zero + 1];
  const double v2 = 3.0 * samples[zero].mean_square_velocity[0];
  EXPECT_NEAR(early.mean_square_displacement[0] / (v2 * early.tau * early.tau), 1.0, 0.05);
  // after two mean free times the MSD has grown less than ballistically, never by a box side
  const Sample& late = samples.back();
  EXPECT_LT(late.mean_square_displacement[0], v2 * late.tau * late.tau);
  EXPECT_GT(late.mean_square_displacement[0], 0.5 * v2 * late.tau * late.tau);
}

// An elastic dilute gas (phi = 0.01) diffuses with Chapman-Enskog's D: the
// slope of the MSD over 10-40 velocity relaxation times tau_v = m D / T,
// MSD = 6 D (tau - tau_v (1 - exp(-tau/tau_v))), against 1.019 [D]_1
// (Chapman & Cowling 1970: the first Sonine approximation is 1.9 % low for
// rigid spheres; theory::kSelfDiffusionSonineCorrection), within 1 % (what
// the theory leaves out at phi = 0.01: ring collisions, the periodic box's
// -0.2 %; see granmix validate case 3) plus 3 standard errors of one run
// of 4000 particles, sqrt(2 / (3 N)) of the MSD, about 1.3 %.
TEST(Displacement, AnElasticGasDiffusesWithChapmanEnskogsD) {
  const double n = 6.0 * 0.01 / M_PI;
  const double g = theory::cs_contact_value(0.01);
  const double D1 = theory::enskog_self_diffusion(n, 1.0, g, 1.0, 1.0), tau_v = D1;
  Spec spec = periodic_gas(4000, n, 1.0, 61);
  spec.run.relax_time = 20.0 / theory::enskog_collision_frequency(n, 1.0, g, 1.0, 1.0);
  spec.run.sample_interval = tau_v / 5.0;
  spec.run.time = 40.0 * tau_v;
  Simulation sim(spec);
  sim.advance_to(spec.run.time);
  const double D = msd_diffusion(sim.samples(), 0, 10.0 * tau_v - 1e-9, 3);
  const double T = sim.samples().back().temperature[0];
  const double expected = theory::kSelfDiffusionSonineCorrection * theory::enskog_self_diffusion(n, 1.0, g, T, 1.0);
  std::printf("D from the MSD = %.4f, Chapman-Enskog 1.019 [D]_1 = %.4f (ratio %.4f)\n", D, expected, D / expected);
  EXPECT_NEAR(D / expected, 1.0, 0.01 + 3.0 * std::sqrt(2.0 / (3.0 * 4000.0)));
}

// A sample measured on the sampler's own thread while the engine runs on is
// the one measured in place, to the last bit: every sample, the VACF and
// the profiles (the whole saved state compared byte for byte) of rough
// spheres in the vibrated box, before tau = 0 and through the VACF's origins.
TEST(Sampler, MeasuringInTheBackgroundGivesTheSameStateBitForBit) {
  Spec spec = test::vibrated_binary(600, 0.9, 21);
  spec.system.tangential_restitution = restitution_from_like({0.4, 0.4});
  spec.run.relax_time = 2.0;
  spec.run.time = 20.0;
  spec.run.sample_interval = 0.5;
  spec.run.vacf_waiting_times = {2.0, 5.0};
  spec.run.vacf_origins = 3;
  const Model model = Model::from_spec(spec);
  Engine engine(model, initial_parameters(spec.system), make_initial_state(model, spec.run));
  Sampler in_place(model, spec.run), background(model, spec.run);
  in_place.set_background(false);
  background.set_background(true);
  const double t_relax = spec.run.relax_time;
  for (int k = -4; k <= 40; ++k) {
    const double tau = 0.5 * k;
    engine.run_until(t_relax + tau);
    background.sample(engine, tau);
    in_place.sample(engine, tau);
  }
  ArchiveWriter a, b;
  in_place.save(a);
  background.save(b);
  ASSERT_GT(in_place.samples().size(), 40u);
  EXPECT_GT(in_place.samples().back().rotational_energy.at(0), 0.0);
  EXPECT_TRUE(a.bytes() == b.bytes());
}

}  // namespace
}  // namespace granmix
