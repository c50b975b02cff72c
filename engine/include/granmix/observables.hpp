// What the engine measures. Everything here is plain data (no files), filled
// by the Simulation at every sampling time and read by the writers, the
// viewer and the tests.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

namespace granmix {

// The fixed bins of a sample's velocity distributions (docs/model.md,
// Velocity distributions). Velocities are scaled by each species' thermal
// speed, c = v / sqrt(2 T_a / m_a) (van Noije & Ernst, Granular Matter 1, 57
// (1998)), in which the Maxwellian is pi^(-3/2) exp(-c^2): a component's
// density pi^(-1/2) exp(-c_x^2), the speed's (4/sqrt(pi)) c^2 exp(-c^2).
namespace velocity_bins {
inline constexpr std::size_t kComponentBins = 50;  // c_x, c_y and c_z pooled, on [-5, 5]
inline constexpr double kComponentMax = 5.0;
inline constexpr std::size_t kSpeedBins = 25;  // |c| on [0, 5]
inline constexpr double kSpeedMax = 5.0;
inline constexpr double kWidth = 0.2;  // of every bin: 2 kComponentMax / kComponentBins = kSpeedMax / kSpeedBins
}  // namespace velocity_bins

// Cumulative event counts and energy bookkeeping since the start of the run
// (relaxation included). Energy balance, exact up to round-off:
//   E(t) - E(0) = energy_injected - energy_dissipated.
struct Counters {
  std::uint64_t events = 0;               // every event popped, stale ones included
  std::uint64_t pair_collisions = 0;
  std::vector<std::uint64_t> pair_collisions_by_species;  // S x S, symmetric
  std::uint64_t cell_crossings = 0;
  std::uint64_t plate_contacts = 0;
  std::uint64_t lid_contacts = 0;
  std::uint64_t tc_activations = 0;       // collisions made elastic by the TC model
  std::uint64_t tc_wall_activations = 0;  // the part of them at the plate and the lid
  std::uint64_t kick_reversals = 0;       // velocity-kick contacts that would point into the plate
  std::uint64_t rides = 0;                // rides on the plate: a grain that came to rest on it (one may ride often)
  std::uint64_t takeoffs = 0;             // rides ended by the plate pulling away faster than gravity
  std::uint64_t stale_events = 0;         // invalidated events discarded
  double energy_injected = 0.0;  // work done by the plate (impulse . v_b, and carrying riding grains)
  double energy_dissipated = 0.0;  // lost in inelastic pair and wall collisions
  double pair_energy_dissipated = 0.0;  // the part lost in pair collisions
  // Collision virial sum_c sigma_ij |J_c| over pair collisions (J the impulse);
  // the pressure is p = n T + virial / (3 V t) (elastic gas).
  double virial = 0.0;
};

// One sampling time.
struct Sample {
  double tau = 0.0;                     // time since the start of the inelastic phase
  std::vector<double> kinetic_energy;   // per species, sum of m v^2 / 2
  std::vector<double> temperature;      // per species, T_a = m_a <v^2>_a / 3
  std::vector<double> mean_square_velocity;  // per species, <v^2>_a / 3 (the paper's T)
  // Rough spheres only (empty for smooth ones): per species, sum of I w^2 / 2
  // and the rotational temperature T_rot,a = I_a <w^2>_a / 3.
  std::vector<double> rotational_energy;
  std::vector<double> rotational_temperature;
  std::array<double, 3> momentum{};     // total
  double potential_energy = 0.0;        // sum m g z (0 without gravity)
  double temperature_ratio = std::numeric_limits<double>::quiet_NaN();  // T_0 / T_1 (first two species);
                                        // NaN with one species, when a species is empty, or T_1 = 0
  // Collisional cooling rate measured from the energy dissipated in pair
  // collisions since the previous sample: zeta = (dE_diss/dt) / E, E the
  // kinetic energy (with rough spheres, translational plus rotational).
  double cooling_rate = 0.0;
  // Enskog cooling rate of the mixture at the current T_a (Garzo & Dufty,
  // PRE 60, 5706 (1999), Maxwellian approximation, Carnahan-Starling/
  // Boublik contact values), of the species that have particles, each at its
  // mean density in the box.
  double enskog_cooling_rate = 0.0;
  // Segregation, vibrated box only (empty otherwise): per species, the mean
  // height of the centres above the plate's surface, <z - z_b>_a (the
  // species' centre-of-mass height), and its spread, the standard deviation
  // of z - z_b over the species' particles (NaN for an empty species).
  std::vector<double> mean_height;
  std::vector<double> height_spread;
  // <z - z_b>_0 / <z - z_b>_1, the ratio of the first two species'
  // centre-of-mass heights (> 1: the first sits higher; Brazil-nut
  // segregation when the first is the larger); NaN as temperature_ratio is.
  double height_ratio = std::numeric_limits<double>::quiet_NaN();
  // The shape of each species' velocity distribution (docs/model.md), with
  // v the velocity in the box's frame (as in T_a): the Sonine coefficient
  // a2 = (3/5) <v^4>_a / <v^2>_a^2 - 1 (0 for a Maxwellian) and the
  // components' kurtosis <v_d^4>_a / <v_d^2>_a^2 over the three components
  // pooled (3 for a Maxwellian; 3 (1 + a2) when isotropic); NaN for a species
  // without particles or at rest.
  std::vector<double> sonine_a2;
  std::vector<double> velocity_kurtosis;
  // Probability densities on velocity_bins, [a * bins + k]: of a component
  // c_d (the three pooled) and of the speed |c|, c = v / sqrt(2 T_a / m_a);
  // a velocity beyond the last bin is counted in none (0 for an empty species).
  std::vector<double> velocity_distribution;
  std::vector<double> speed_distribution;
  // Per species, the mean-square displacement since tau = 0 of the
  // unwrapped positions, <|r_i(tau) - r_i(0)|^2>_a (docs/model.md): over the
  // three axes in a periodic box, over x and y (the periodic, horizontal
  // axes) in a vibrated box; NaN before tau = 0 and for an empty species.
  std::vector<double> mean_square_displacement;
  Counters counters;
  std::uint64_t riding = 0;             // grains riding the plate
  double plate_height = 0.0;
  double plate_velocity = 0.0;

  // Sum over the species of kinetic_energy (translational).
  double total_kinetic_energy() const {
    double e = 0.0;
    for (double k : kinetic_energy) e += k;
    return e;
  }
  // Sum over the species of rotational_energy (0 for smooth spheres).
  double total_rotational_energy() const {
    double e = 0.0;
    for (double k : rotational_energy) e += k;
    return e;
  }
  // Translational plus rotational kinetic energy: what the energy balance
  // and the collisional cooling rate count.
  double total_energy_of_motion() const { return total_kinetic_energy() + total_rotational_energy(); }
  // T_rot,a / T_a of species a: NaN without rotation or when T_a = 0.
  double rotation_ratio(std::size_t a) const {
    if (a >= rotational_temperature.size() || !(temperature[a] > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    return rotational_temperature[a] / temperature[a];
  }
};

// The self-diffusion coefficient of species a from the samples' mean-square
// displacement: the slope of a straight line fitted to MSD_a(tau) over the
// samples at tau >= from, over 2 * axes (MSD = 2 d D tau at long times;
// axes = 3 in a periodic box, 2 in a vibrated one). NaN with fewer than two
// such samples.
double msd_diffusion(const std::vector<Sample>& samples, std::size_t a, double from, int axes);

// Height profiles over the inelastic phase (vibrated box), averaged over the
// samples in the second half of the run (the steady part), plus the last
// instantaneous one.
struct HeightProfiles {
  std::vector<double> z;            // bin centres
  double bin_width = 0.0;
  std::vector<double> density;      // [bin * S + species], time average
  std::vector<double> temperature;  // [bin * S + species], T_a(z), time average
  std::vector<double> temperature_total;  // [bin], number-weighted mean of T_a
  std::uint64_t samples = 0;
  // Least-squares fit of ln T(z) = ln T0 - lambda z over the populated bins
  // (weights: particles per bin). The error is the standard error of lambda
  // over fit_lambda_blocks time blocks of the second half, each fitted on its
  // own (NaN with fewer than two); blocks shorter than the profile's
  // correlation time underestimate it (docs/model.md).
  double fit_t0 = std::numeric_limits<double>::quiet_NaN();      // NaN: no fit (fewer than 3 bins with particles)
  double fit_lambda = std::numeric_limits<double>::quiet_NaN();
  double fit_lambda_stderr = 0.0;
  std::size_t fit_lambda_blocks = 0;
};

// Two-time velocity autocorrelation per species.
// raw[w][k][a] = C_a(tau_w, tau_w + lag_k) = <v_i(tau_w) . v_i(tau_w + lag_k)>_a
// normalized[w][k][a] = raw[w][k][a] / raw[w][0][a]. Lags that the run does
// not reach are NaN.
struct VacfResult {
  std::vector<double> waiting_times;
  std::vector<double> lag;
  std::vector<double> raw;         // [w][k][a] flattened
  std::vector<double> normalized;  // [w][k][a] flattened
  // The paper's form, its Eq. (20) (its Eq. (14) without the unpublished
  // coefficients): chi_a(tau_w) * normalized * exp(int_{tau_w}^{tau} zeta ds),
  // with chi_a = T_a / T and zeta the measured collisional cooling rate.
  std::vector<double> paper_form;  // [w][k][a] flattened
  std::vector<std::uint64_t> origins_used;  // per waiting time
  std::size_t species = 0;
  double at(const std::vector<double>& v, std::size_t w, std::size_t k, std::size_t a) const {
    return v[(w * lag.size() + k) * species + a];
  }
};

// One value of the VACF as it stands, for a display that follows the run
// (Simulation::vacf_changes): raw[a] = C_a(tau_w, tau_w + lag k), the mean
// over the origins that reached it so far, NaN where none did.
struct VacfPoint {
  std::size_t waiting_time = 0;  // index into the waiting times
  std::size_t lag = 0;           // k: the lag k * sample_interval
  std::vector<double> raw;       // per species
};

}  // namespace granmix
