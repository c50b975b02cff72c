// Kinetic-theory reference values that granmix compares its simulations with.
//
// Units and conventions (everything 3D):
//   * lengths in units of the diameter, masses in units of the mass, k_B = 1;
//   * T_a = m_a <v^2>_a / 3 is the temperature of species a, an energy (the
//     paper's "T = <v^2>/d" is T_a / m_a, i.e. Sample::mean_square_velocity);
//   * n is a number density, phi = (pi/6) sum_a n_a sigma_a^3 the packing
//     fraction, g (or g_ij) the pair correlation at contact;
//   * e_ij is the normal coefficient of restitution of an i-j collision;
//   * S x S matrices (restitution, contact values, rates) are flat row-major
//     std::vector<double> of size S*S, [i * S + j], as in Counters.
//   * mu_ij = m_i / (m_i + m_j), sigma_ij = (sigma_i + sigma_j) / 2.
//
// All functions are pure and throw std::invalid_argument on input that is
// out of their domain (negative densities, phi >= 1, e outside [0, 1],
// mismatched sizes, ...).
//
// Approximations. Everything except the equations of state assumes molecular
// chaos with Maxwellian velocity distributions at the species temperatures
// (the "Maxwellian approximation" of Garzo & Dufty 1999), i.e. the Enskog
// equation to leading Sonine order. The one-species cooling rate also comes
// with its first Sonine correction (van Noije & Ernst 1998). Velocity
// correlations (ring collisions), the long-time tail of the VACF and the
// clustering of a large freely cooling box are NOT in these numbers; the
// shear-mode threshold below says when the last one is to be expected.
//
// What was left out, and why:
//   * Sonine corrections for mixtures (the c_i of Garzo & Dufty 1999): that
//     paper reports them small for moderate inelasticity; not implemented.
//   * Enskog (dense) shear viscosity with collisional transfer in the
//     shear-mode threshold: only the kinetic part, with the contact value
//     as a factor on the collision frequencies, is used (see the function);
//     its error is O(phi), fine for the paper's phi ~ 0.01.
//   * The heat (clustering) mode threshold: for smooth spheres the shear
//     mode goes unstable first as the box grows (Brey, Ruiz-Montero &
//     Cubero, PRE 60, 3150 (1999); Garzo, PRE 72, 021106 (2005)), so only
//     k_perp is given.
#pragma once

#include <cstddef>
#include <vector>

namespace granmix::theory {

// ---------------------------------------------------------------------------
// Structure and equation of state
// ---------------------------------------------------------------------------

/// Packing fraction phi = (pi/6) n sigma^3 of a one-species gas.
double packing_fraction(double n, double sigma);

/// Packing fraction phi = (pi/6) sum_i n_i sigma_i^3 of a mixture.
double packing_fraction(const std::vector<double>& n, const std::vector<double>& sigma);

/// Carnahan-Starling contact value g(sigma) = (1 - phi/2) / (1 - phi)^3.
// Ref: N. F. Carnahan & K. E. Starling, J. Chem. Phys. 51, 635 (1969).
double cs_contact_value(double phi);

/// Boublik / Mansoori et al. (BMCSL) contact values g_ij, S x S row-major.
// Ref: T. Boublik, J. Chem. Phys. 53, 471 (1970); G. A. Mansoori,
// N. F. Carnahan, K. E. Starling & T. W. Leland, J. Chem. Phys. 54, 1523 (1971).
std::vector<double> bmcsl_contact_values(const std::vector<double>& n,
                                         const std::vector<double>& sigma);

/// Carnahan-Starling compressibility factor Z = p/(n T) = (1+phi+phi^2-phi^3)/(1-phi)^3.
// Ref: Carnahan & Starling (1969).
double cs_compressibility(double phi);

/// Virial (collision) route Z = 1 + 4 phi g of an elastic one-species hard-sphere fluid.
// Ref: e.g. Hansen & McDonald, Theory of Simple Liquids, hard-sphere virial theorem.
double virial_compressibility(double phi, double g);

/// BMCSL compressibility factor of a hard-sphere mixture, Z = p / (n T).
// Ref: Boublik (1970); Mansoori et al. (1971).
double bmcsl_compressibility(const std::vector<double>& n, const std::vector<double>& sigma);

/// Elastic mixture virial route Z = 1 + (2 pi / 3 n) sum_ij n_i n_j sigma_ij^3 g_ij.
// Ref: hard-sphere mixture virial theorem; with the BMCSL g_ij it equals
// bmcsl_compressibility exactly (checked in the tests).
double mixture_virial_compressibility(const std::vector<double>& n,
                                      const std::vector<double>& sigma,
                                      const std::vector<double>& g);

// ---------------------------------------------------------------------------
// A mixture of S species (S >= 1)
// ---------------------------------------------------------------------------

/// Composition and mechanics of an S-species inelastic hard-sphere mixture.
struct Mixture {
  std::vector<double> number_density;  ///< n_i, size S
  std::vector<double> diameter;        ///< sigma_i, size S
  std::vector<double> mass;            ///< m_i, size S
  std::vector<double> restitution;     ///< e_ij, S x S row-major, symmetric
  /// Number of species S.
  std::size_t species() const { return number_density.size(); }
};

/// Two-species mixture from total density, number fraction x_1 of species 1 and e_11, e_22, e_12.
Mixture binary_mixture(double n_total, double x1, double sigma1, double sigma2, double m1,
                       double m2, double e11, double e22, double e12);

/// One-species "mixture" (S = 1).
Mixture single_species(double n, double sigma, double m, double e);

/// BMCSL contact values of a Mixture, S x S row-major.
std::vector<double> contact_values(const Mixture& mix);

/// Mixture temperature T = sum_i x_i T_i (x_i = n_i / n).
double mixture_temperature(const Mixture& mix, const std::vector<double>& T);

/// Enskog pressure p = sum_i n_i T_i + (2 pi/3) sum_ij mu_ji (1+e_ij) sigma_ij^3 g_ij n_i n_j T_i.
// Ref: Garzo, Hrenya & Dufty, PRE 76, 031303 (2007), hydrostatic pressure in
// the Maxwellian approximation; derivation of the collisional virial in theory.cpp.
double enskog_pressure(const Mixture& mix, const std::vector<double>& T,
                       const std::vector<double>& g);

// ---------------------------------------------------------------------------
// Collision rates and mean free path
// ---------------------------------------------------------------------------

/// Enskog collision frequency per particle, one species: nu = 4 sqrt(pi) n sigma^2 g sqrt(T/m).
// Ref: S. Chapman & T. G. Cowling, The Mathematical Theory of Non-Uniform
// Gases (CUP, 3rd ed. 1970), Ch. 5 (collision frequency) and Ch. 16 (Enskog g).
double enskog_collision_frequency(double n, double sigma, double g, double T, double m);

/// Enskog mean free path lambda = 1 / (sqrt(2) pi n sigma^2 g) = <|v|> / nu.
// Ref: Chapman & Cowling (1970), Ch. 5 and Ch. 16.
double enskog_mean_free_path(double n, double sigma, double g);

/// Rate per unit volume of i-j collisions for Maxwellians at T_i, T_j (each collision once).
// R_ij = n_i n_j sigma_ij^2 g_ij sqrt(8 pi (T_i/m_i + T_j/m_j)), times 1/2 if
// same_species. Derivation in theory.cpp (standard; cf. Chapman & Cowling
// Ch. 5 for equal temperatures).
double pair_collision_rate_density(double n_i, double n_j, double sigma_ij, double g_ij,
                                   double T_i, double m_i, double T_j, double m_j,
                                   bool same_species);

/// Matrix R_ij of pair_collision_rate_density for a mixture (symmetric, S x S row-major).
std::vector<double> pair_collision_rate_densities(const Mixture& mix,
                                                  const std::vector<double>& T,
                                                  const std::vector<double>& g);

/// Collision frequency per particle of each species, nu_i = sum_j (1 + delta_ij) R_ij / n_i.
std::vector<double> species_collision_frequencies(const Mixture& mix,
                                                  const std::vector<double>& T,
                                                  const std::vector<double>& g);

// ---------------------------------------------------------------------------
// Homogeneous cooling state (HCS), one species
// ---------------------------------------------------------------------------

/// Maxwellian Enskog cooling rate zeta0 = (4 sqrt(pi)/3)(1 - e^2) n sigma^2 g sqrt(T/m).
// Ref: N. V. Brilliantov & T. Poeschel, Kinetic Theory of Granular Gases
// (OUP 2004); Garzo & Dufty, PRE 59, 5895 (1999), with a2 = 0.
double hcs_cooling_rate(double n, double sigma, double g, double T, double m, double e);

/// Second Sonine coefficient of the HCS, a2 = 16(1-e)(1-2e^2)/(81 - 17e + 30e^2(1-e)).
// Ref: T. P. C. van Noije & M. H. Ernst, Granular Matter 1, 57 (1998), d = 3.
double sonine_a2(double e);

/// Cooling rate with the first Sonine correction, zeta0 (1 + 3 a2(e) / 16).
// Ref: van Noije & Ernst (1998); Brilliantov & Poeschel (2004).
double hcs_cooling_rate_sonine(double n, double sigma, double g, double T, double m, double e);

/// Haff's law T(t) = T0 / (1 + zeta0(T0) t / 2)^2.
// Ref: P. K. Haff, J. Fluid Mech. 134, 401 (1983).
double haff_temperature(double t, double T0, double zeta0);

/// Collisions per particle up to time t in the HCS, (2 nu0 / zeta0) ln(1 + zeta0 t / 2).
double haff_collisions_per_particle(double t, double nu0, double zeta0);

// ---------------------------------------------------------------------------
// Homogeneous cooling state, S-species mixture (Garzo & Dufty 1999)
// ---------------------------------------------------------------------------

/// Partial cooling rates zeta_i (dT_i/dt = -zeta_i T_i) at given T_i, Maxwellian approximation.
// Ref: V. Garzo & J. W. Dufty, PRE 60, 5706 (1999) (Maxwellian approximation);
// Garzo, Hrenya & Dufty, PRE 76, 031303 (2007) (polydisperse, Enskog g_ij).
std::vector<double> partial_cooling_rates(const Mixture& mix, const std::vector<double>& T,
                                          const std::vector<double>& g);

/// partial_cooling_rates with BMCSL contact values.
std::vector<double> partial_cooling_rates(const Mixture& mix, const std::vector<double>& T);

/// Total cooling rate zeta = sum_i x_i T_i zeta_i / T with T = sum_i x_i T_i.
// Ref: Garzo & Dufty (1999).
double total_cooling_rate(const Mixture& mix, const std::vector<double>& T,
                          const std::vector<double>& g);

/// total_cooling_rate with BMCSL contact values (what the engine reports per sample).
double total_cooling_rate(const Mixture& mix, const std::vector<double>& T);

/// Energy dissipated per unit time and volume in i-j collisions (symmetric, S x S row-major).
// W_ij = 2 sqrt(2 pi) n_i n_j sigma_ij^2 g_ij m_i mu_ji (1 - e_ij^2) s_ij^3,
// s_ij^2 = T_i/m_i + T_j/m_j, times 1/2 for i == j; sum_{i<=j} W_ij =
// (3/2) sum_i n_i T_i zeta_i.
std::vector<double> pair_dissipation_rate_densities(const Mixture& mix,
                                                    const std::vector<double>& T,
                                                    const std::vector<double>& g);

/// HCS temperature ratio T_1 / T_2 of a binary mixture (species 0 over species 1, as given).
// Solves zeta_1(T_1, T_2) = zeta_2(T_1, T_2) by bracketing + Brent in
// ln(T_1/T_2). Ref: Garzo & Dufty (1999).
double hcs_temperature_ratio(const Mixture& mix, const std::vector<double>& g);

/// hcs_temperature_ratio with BMCSL contact values.
double hcs_temperature_ratio(const Mixture& mix);

/// HCS temperature fractions T_i / T (sum_i x_i T_i / T = 1) of an S-species mixture.
// All zeta_i equal; found by relaxing the scaled Enskog temperature equations.
std::vector<double> hcs_temperature_fractions(const Mixture& mix, const std::vector<double>& g);

/// hcs_temperature_fractions with BMCSL contact values.
std::vector<double> hcs_temperature_fractions(const Mixture& mix);

// ---------------------------------------------------------------------------
// Self-diffusion and velocity autocorrelation
// ---------------------------------------------------------------------------

/// Chapman-Enskog first Sonine self-diffusion, elastic dense gas: D = 3/(8 n sigma^2 g) sqrt(T/(pi m)).
// Ref: Chapman & Cowling (1970), Ch. 10 (rigid spheres) and Ch. 16 (Enskog g).
double enskog_self_diffusion(double n, double sigma, double g, double T, double m);

/// Higher-Sonine correction [D]_inf / [D]_1 ~ 1.019 for dilute elastic hard spheres.
// Ref: Chapman & Cowling (1970), Ch. 10 (rigid elastic spheres).
inline constexpr double kSelfDiffusionSonineCorrection = 1.019;

/// Velocity relaxation time tau_v = D m / T of the exponential (Enskog) VACF.
double velocity_relaxation_time(double D, double T, double m);

/// Enskog VACF <v(0).v(t)> = (3T/m) exp(-t/tau_v), tau_v = D m / T (D = (1/3) int VACF).
// Ref: Enskog/Boltzmann single-collision-time VACF, e.g. Hansen & McDonald;
// Alder, Gass & Wainwright, J. Chem. Phys. 53, 3813 (1970) for the departures.
double enskog_vacf(double t, double T, double m, double D);

/// Velocity-persistence rate nu_i of a tagged particle of species i (VACF ~ exp(-nu_i t)).
// nu_i = sum_j (4 sqrt(2 pi)/3) n_j g_ij sigma_ij^2 mu_ji (1 + e_ij) s_ij,
// s_ij^2 = T_i/m_i + T_j/m_j; derived in theory.cpp.
std::vector<double> species_velocity_persistence_rates(const Mixture& mix,
                                                       const std::vector<double>& T,
                                                       const std::vector<double>& g);

/// Self-diffusion of each species in a steady (driven) state, D_i = T_i / (m_i nu_i).
// Elastic limit: Blanc's law 1/D_i = sum_j x_j / [D_ij]_1 with the first
// Chapman-Enskog binary coefficient [D_ij]_1 (Chapman & Cowling Ch. 10).
std::vector<double> species_self_diffusion(const Mixture& mix, const std::vector<double>& T,
                                           const std::vector<double>& g);

/// Self-diffusion of each species in the HCS, D_i = T_i / (m_i (nu_i - zeta / 2)).
// One species: D = 4/(1+e)^2 times enskog_self_diffusion. T must be at the
// HCS ratios for this to be meaningful. Derived in theory.cpp.
std::vector<double> hcs_species_self_diffusion(const Mixture& mix, const std::vector<double>& T,
                                               const std::vector<double>& g);

/// HCS (Haff) VACF <v_i(t_w).v_i(t)> of one species, from its values at t = 0.
// = (3 T_i(t_w)/m_i) [(1 + zeta0 t/2)/(1 + zeta0 t_w/2)]^(-2 nu_i0/zeta0), with
// T_i(t_w) from Haff's law, nu_i0 = velocity-persistence rate and zeta0 = total
// cooling rate at t = 0; reduces to exp(-nu_i0 (t - t_w)) as zeta0 -> 0.
double hcs_vacf(double t_w, double t, double T_i0, double m_i, double nu_i0, double zeta0);

// ---------------------------------------------------------------------------
// Linear (shear-mode) instability of the HCS: when does a box cluster?
// ---------------------------------------------------------------------------

/// Critical wave number k_perp below which the HCS shear mode grows (one species).
// k_perp = sqrt(rho zeta / (2 eta)) = g (16 sqrt(pi)/5) n sigma^2 sqrt(zeta*(nu_eta* - zeta*/2)/2),
// zeta* = (5/12)(1 - e^2), nu_eta* = (3 - e)(1 + e)/4. Ref: Brey, Ruiz-Montero &
// Cubero, PRE 60, 3150 (1999); Garzo, PRE 72, 021106 (2005) (dilute limit);
// eta* from Brey, Dufty, Kim & Santos, PRE 58, 4638 (1998) / Garzo & Dufty,
// PRE 59, 5895 (1999) with a2 = 0. g = 1 gives the Boltzmann (dilute) value.
double shear_mode_critical_wavenumber(double n, double sigma, double e, double g = 1.0);

/// Largest periodic box side L_c = 2 pi / k_perp that stays free of vortices.
double shear_mode_critical_length(double n, double sigma, double e, double g = 1.0);

/// True when a cubic periodic box of side L is linearly stable (2 pi / L > k_perp).
bool box_is_shear_stable(double L, double n, double sigma, double e, double g = 1.0);

/// Growth of the scaled shear mode of wave number k by time t in the HCS: (1 + zeta0 t/2)^(1 - k^2/k_perp^2).
double shear_mode_amplification(double t, double zeta0, double k, double k_perp);

}  // namespace granmix::theory
