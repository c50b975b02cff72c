// Kinetic-theory reference values; see theory.hpp for conventions.
//
// Common derivation (used by the mixture rates below). Two spheres i, j with
// velocities v1, v2, relative velocity g = v1 - v2, unit vector s from j to i
// at contact. The collision rule with restitution e is
//   v1' = v1 - mu_ji (1 + e) (s.g) s,   v2' = v2 + mu_ij (1 + e) (s.g) s.
// Under molecular chaos the rate per unit volume of collisions with given
// velocities and s is n_i n_j g_ij sigma_ij^2 f_i f_j Theta(-s.g) |s.g| ds
// (the sign convention of s does not matter below: only even powers of s.g
// and products (s.g)(s.X) appear).
// For Maxwellians at T_i, T_j, g is Gaussian with variance s2 = T_i/m_i +
// T_j/m_j per component, and the centre-of-mass velocity G is correlated
// with g:  E[G | g] = c g,  c = (T_i - T_j) / ((m_i + m_j) s2).
// Needed averages (3D): int ds Theta (s.g)^k = 2 pi g^k / (k + 1), and
//   <|g|> = sqrt(8 s2 / pi),  <|g|^2> = 3 s2,  <|g|^3> = 8 sqrt(2/pi) s2^(3/2).
#include "granmix/theory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace granmix::theory {
namespace {

constexpr double kPi = std::numbers::pi;
// sqrt(pi) and sqrt(2 pi), as constants.
constexpr double kSqrtPi = 1.0 / std::numbers::inv_sqrtpi;
constexpr double kSqrt2Pi = std::numbers::sqrt2 / std::numbers::inv_sqrtpi;

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("granmix::theory: ") + what);
}

bool positive(double x) { return std::isfinite(x) && x > 0.0; }
bool non_negative(double x) { return std::isfinite(x) && x >= 0.0; }

void check_phi(double phi) {
  require(std::isfinite(phi) && phi >= 0.0 && phi < 1.0, "packing fraction must be in [0, 1)");
}

void check_restitution(double e) {
  require(std::isfinite(e) && e >= 0.0 && e <= 1.0, "restitution must be in [0, 1]");
}

void check_densities(const std::vector<double>& n, const std::vector<double>& sigma) {
  require(!n.empty(), "need at least one species");
  require(n.size() == sigma.size(), "densities and diameters differ in size");
  double total = 0.0;
  for (std::size_t i = 0; i < n.size(); ++i) {
    require(non_negative(n[i]), "number densities must be >= 0");
    require(positive(sigma[i]), "diameters must be > 0");
    total += n[i];
  }
  require(total > 0.0, "total number density must be > 0");
}

void check_symmetric(const std::vector<double>& a, std::size_t S, const char* what) {
  for (std::size_t i = 0; i < S; ++i)
    for (std::size_t j = i + 1; j < S; ++j) {
      const double x = a[i * S + j], y = a[j * S + i];
      require(std::abs(x - y) <= 1e-12 * std::max(std::abs(x), std::abs(y)), what);
    }
}

void check_mixture(const Mixture& mix) {
  check_densities(mix.number_density, mix.diameter);
  const std::size_t S = mix.species();
  require(mix.mass.size() == S, "masses: one per species");
  for (double m : mix.mass) require(positive(m), "masses must be > 0");
  require(mix.restitution.size() == S * S, "restitution must be S x S");
  for (double e : mix.restitution) check_restitution(e);
  check_symmetric(mix.restitution, S, "restitution must be symmetric");
}

void check_temperatures(const Mixture& mix, const std::vector<double>& T) {
  require(T.size() == mix.species(), "temperatures: one per species");
  for (double t : T) require(positive(t), "temperatures must be > 0");
}

void check_contacts(const Mixture& mix, const std::vector<double>& g) {
  const std::size_t S = mix.species();
  require(g.size() == S * S, "contact values must be S x S");
  for (double x : g) require(positive(x), "contact values must be > 0");
  check_symmetric(g, S, "contact values must be symmetric");
}

void check_all(const Mixture& mix, const std::vector<double>& T, const std::vector<double>& g) {
  check_mixture(mix);
  check_temperatures(mix, T);
  check_contacts(mix, g);
}

double sigma_pair(const Mixture& mix, std::size_t i, std::size_t j) {
  return 0.5 * (mix.diameter[i] + mix.diameter[j]);
}

// mu_ji = m_j / (m_i + m_j): the share of the impulse felt by i.
double mu_ji(const Mixture& mix, std::size_t i, std::size_t j) {
  return mix.mass[j] / (mix.mass[i] + mix.mass[j]);
}

// s_ij^2 = T_i/m_i + T_j/m_j, the per-component variance of g.
double rel_variance(const Mixture& mix, const std::vector<double>& T, std::size_t i,
                    std::size_t j) {
  return T[i] / mix.mass[i] + T[j] / mix.mass[j];
}

}  // namespace

// ---------------------------------------------------------------------------
// Structure and equation of state
// ---------------------------------------------------------------------------

// phi = (pi/6) n sigma^3 (definition).
double packing_fraction(double n, double sigma) {
  require(non_negative(n), "number density must be >= 0");
  require(positive(sigma), "diameter must be > 0");
  return kPi / 6.0 * n * sigma * sigma * sigma;
}

// phi = (pi/6) sum_i n_i sigma_i^3 (definition).
double packing_fraction(const std::vector<double>& n, const std::vector<double>& sigma) {
  check_densities(n, sigma);
  double phi = 0.0;
  for (std::size_t i = 0; i < n.size(); ++i) phi += n[i] * sigma[i] * sigma[i] * sigma[i];
  return kPi / 6.0 * phi;
}

// Carnahan & Starling, J. Chem. Phys. 51, 635 (1969): g = (1 - phi/2)/(1 - phi)^3,
// the contact value consistent with their Z through Z = 1 + 4 phi g.
double cs_contact_value(double phi) {
  check_phi(phi);
  const double q = 1.0 - phi;
  return (1.0 - 0.5 * phi) / (q * q * q);
}

// Boublik, J. Chem. Phys. 53, 471 (1970); Mansoori, Carnahan, Starling &
// Leland, J. Chem. Phys. 54, 1523 (1971):
//   g_ij = 1/(1 - xi3) + (3/2) D_ij xi2/(1 - xi3)^2 + (1/2) D_ij^2 xi2^2/(1 - xi3)^3,
//   xi_k = (pi/6) sum_l n_l sigma_l^k,  D_ij = sigma_i sigma_j / sigma_ij.
// Equal diameters: xi2 = phi/sigma, D = sigma, and the sum collapses to
// (1 - phi/2)/(1 - phi)^3 (Carnahan-Starling).
std::vector<double> bmcsl_contact_values(const std::vector<double>& n,
                                         const std::vector<double>& sigma) {
  check_densities(n, sigma);
  const std::size_t S = n.size();
  double xi2 = 0.0, xi3 = 0.0;
  for (std::size_t l = 0; l < S; ++l) {
    xi2 += n[l] * sigma[l] * sigma[l];
    xi3 += n[l] * sigma[l] * sigma[l] * sigma[l];
  }
  xi2 *= kPi / 6.0;
  xi3 *= kPi / 6.0;
  check_phi(xi3);
  const double q = 1.0 - xi3;
  std::vector<double> g(S * S);
  for (std::size_t i = 0; i < S; ++i)
    for (std::size_t j = 0; j < S; ++j) {
      const double sij = 0.5 * (sigma[i] + sigma[j]);
      const double D = sigma[i] * sigma[j] / sij;
      g[i * S + j] = 1.0 / q + 1.5 * D * xi2 / (q * q) + 0.5 * D * D * xi2 * xi2 / (q * q * q);
    }
  return g;
}

// Carnahan & Starling (1969): Z = (1 + phi + phi^2 - phi^3)/(1 - phi)^3.
double cs_compressibility(double phi) {
  check_phi(phi);
  const double q = 1.0 - phi;
  return (1.0 + phi + phi * phi - phi * phi * phi) / (q * q * q);
}

// Hard-sphere virial theorem: p = n T [1 + (2 pi/3) n sigma^3 g] = n T (1 + 4 phi g).
// This is what the engine's collision virial sum (1/3V t) sum r.J measures
// in an elastic run.
double virial_compressibility(double phi, double g) {
  check_phi(phi);
  require(positive(g), "contact value must be > 0");
  return 1.0 + 4.0 * phi * g;
}

// Boublik (1970); Mansoori et al. (1971):
//   p/T = (6/pi) [xi0/(1 - xi3) + 3 xi1 xi2/(1 - xi3)^2 + (3 - xi3) xi2^3/(1 - xi3)^3].
double bmcsl_compressibility(const std::vector<double>& n, const std::vector<double>& sigma) {
  check_densities(n, sigma);
  double xi[4] = {0.0, 0.0, 0.0, 0.0};
  for (std::size_t l = 0; l < n.size(); ++l) {
    double p = 1.0;
    for (int k = 0; k < 4; ++k) {
      xi[k] += n[l] * p;
      p *= sigma[l];
    }
  }
  for (double& x : xi) x *= kPi / 6.0;
  check_phi(xi[3]);
  const double q = 1.0 - xi[3];
  const double bracket =
      xi[0] / q + 3.0 * xi[1] * xi[2] / (q * q) + (3.0 - xi[3]) * xi[2] * xi[2] * xi[2] / (q * q * q);
  return bracket / xi[0];
}

// Mixture virial theorem (elastic): Z = 1 + (2 pi/(3 n)) sum_ij n_i n_j sigma_ij^3 g_ij.
// With the BMCSL g_ij this reproduces the BMCSL Z identically (the xi0,
// xi1 xi2 and xi2^3 terms match one by one).
double mixture_virial_compressibility(const std::vector<double>& n,
                                      const std::vector<double>& sigma,
                                      const std::vector<double>& g) {
  check_densities(n, sigma);
  const std::size_t S = n.size();
  require(g.size() == S * S, "contact values must be S x S");
  double total = 0.0, sum = 0.0;
  for (std::size_t i = 0; i < S; ++i) {
    total += n[i];
    for (std::size_t j = 0; j < S; ++j) {
      require(positive(g[i * S + j]), "contact values must be > 0");
      const double sij = 0.5 * (sigma[i] + sigma[j]);
      sum += n[i] * n[j] * sij * sij * sij * g[i * S + j];
    }
  }
  return 1.0 + 2.0 * kPi / 3.0 * sum / total;
}

// ---------------------------------------------------------------------------
// Mixtures
// ---------------------------------------------------------------------------

Mixture binary_mixture(double n_total, double x1, double sigma1, double sigma2, double m1,
                       double m2, double e11, double e22, double e12) {
  require(positive(n_total), "total number density must be > 0");
  require(std::isfinite(x1) && x1 >= 0.0 && x1 <= 1.0, "number fraction must be in [0, 1]");
  Mixture mix;
  mix.number_density = {x1 * n_total, (1.0 - x1) * n_total};
  mix.diameter = {sigma1, sigma2};
  mix.mass = {m1, m2};
  mix.restitution = {e11, e12, e12, e22};
  check_mixture(mix);
  return mix;
}

Mixture single_species(double n, double sigma, double m, double e) {
  Mixture mix;
  mix.number_density = {n};
  mix.diameter = {sigma};
  mix.mass = {m};
  mix.restitution = {e};
  check_mixture(mix);
  return mix;
}

std::vector<double> contact_values(const Mixture& mix) {
  check_mixture(mix);
  return bmcsl_contact_values(mix.number_density, mix.diameter);
}

// T = sum_i x_i T_i (Garzo & Dufty, PRE 60, 5706 (1999)).
double mixture_temperature(const Mixture& mix, const std::vector<double>& T) {
  check_mixture(mix);
  check_temperatures(mix, T);
  double nT = 0.0, n = 0.0;
  for (std::size_t i = 0; i < mix.species(); ++i) {
    nT += mix.number_density[i] * T[i];
    n += mix.number_density[i];
  }
  return nT / n;
}

// Collisional virial. The impulse on i in a collision is
// J = -m_i mu_ji (1 + e)(s.g) s and r_ij = sigma_ij s, so r.J has magnitude
// sigma_ij m_i mu_ji (1 + e)|s.g|. p_c = (1/3) sum over collisions per unit
// time and volume of r.J:
//   p_c(i,j) = (1/3) n_i n_j g sigma^3 m_i mu_ji (1 + e) (2 pi/3) <|g|^2>
//            = (2 pi/3) n_i n_j g sigma^3 (1 + e) (mu_ji T_i + mu_ij T_j)    (i != j),
// using m_i mu_ji s2 = mu_ji T_i + mu_ij T_j; 1/2 of that for i == j. Summing
// over ordered pairs and symmetrising:
//   p = sum_i n_i T_i + (2 pi/3) sum_ij mu_ji (1 + e_ij) sigma_ij^3 g_ij n_i n_j T_i,
// as in Garzo, Hrenya & Dufty, PRE 76, 031303 (2007). One species:
// p = n T [1 + 2 (1 + e) phi g]; e = 1 gives 1 + 4 phi g.
double enskog_pressure(const Mixture& mix, const std::vector<double>& T,
                       const std::vector<double>& g) {
  check_all(mix, T, g);
  const std::size_t S = mix.species();
  double kinetic = 0.0, collisional = 0.0;
  for (std::size_t i = 0; i < S; ++i) {
    kinetic += mix.number_density[i] * T[i];
    for (std::size_t j = 0; j < S; ++j) {
      const double sij = sigma_pair(mix, i, j);
      collisional += mu_ji(mix, i, j) * (1.0 + mix.restitution[i * S + j]) * sij * sij * sij *
                     g[i * S + j] * mix.number_density[i] * mix.number_density[j] * T[i];
    }
  }
  return kinetic + 2.0 * kPi / 3.0 * collisional;
}

// ---------------------------------------------------------------------------
// Collision rates and mean free path
// ---------------------------------------------------------------------------

// Chapman & Cowling (1970), Ch. 5 and 16: nu = n pi sigma^2 g <|g|>, with
// <|g|> = sqrt(16 T/(pi m)) for two Maxwellians at T: nu = 4 sqrt(pi) n sigma^2 g sqrt(T/m).
double enskog_collision_frequency(double n, double sigma, double g, double T, double m) {
  require(non_negative(n), "number density must be >= 0");
  require(positive(sigma) && positive(g) && positive(T) && positive(m),
          "sigma, g, T, m must be > 0");
  return 4.0 * kSqrtPi * n * sigma * sigma * g * std::sqrt(T / m);
}

// lambda = <|v|>/nu with <|v|> = sqrt(8 T/(pi m)): 1/(sqrt(2) pi n sigma^2 g)
// (Chapman & Cowling (1970), Ch. 5; Enskog factor g, Ch. 16).
double enskog_mean_free_path(double n, double sigma, double g) {
  require(positive(n) && positive(sigma) && positive(g), "n, sigma, g must be > 0");
  return 1.0 / (std::numbers::sqrt2 * kPi * n * sigma * sigma * g);
}

// R_ij = n_i n_j g sigma^2 int ds Theta |s.g| averaged = n_i n_j g sigma^2 pi <|g|>
//      = n_i n_j sigma_ij^2 g_ij sqrt(8 pi s2),  s2 = T_i/m_i + T_j/m_j,
// and 1/2 of it for i == j (each unordered pair once). NB: this is twice
// n_i n_j sigma^2 g sqrt(2 pi s2); the one-species limit, n nu / 2 =
// 2 sqrt(pi) n^2 sigma^2 g sqrt(T/m), fixes the factor.
double pair_collision_rate_density(double n_i, double n_j, double sigma_ij, double g_ij,
                                   double T_i, double m_i, double T_j, double m_j,
                                   bool same_species) {
  require(non_negative(n_i) && non_negative(n_j), "number densities must be >= 0");
  require(positive(sigma_ij) && positive(g_ij), "sigma_ij and g_ij must be > 0");
  require(positive(T_i) && positive(T_j) && positive(m_i) && positive(m_j),
          "temperatures and masses must be > 0");
  const double s2 = T_i / m_i + T_j / m_j;
  const double r = n_i * n_j * sigma_ij * sigma_ij * g_ij * std::sqrt(8.0 * kPi * s2);
  return same_species ? 0.5 * r : r;
}

std::vector<double> pair_collision_rate_densities(const Mixture& mix,
                                                  const std::vector<double>& T,
                                                  const std::vector<double>& g) {
  check_all(mix, T, g);
  const std::size_t S = mix.species();
  std::vector<double> R(S * S);
  for (std::size_t i = 0; i < S; ++i)
    for (std::size_t j = 0; j < S; ++j)
      R[i * S + j] = pair_collision_rate_density(
          mix.number_density[i], mix.number_density[j], sigma_pair(mix, i, j), g[i * S + j],
          T[i], mix.mass[i], T[j], mix.mass[j], i == j);
  return R;
}

// nu_i = sum_j n_j pi sigma_ij^2 g_ij <|g_ij|> = sum_j 2 sqrt(2 pi) n_j sigma_ij^2 g_ij s_ij
// (well defined also for a tracer species with n_i = 0).
std::vector<double> species_collision_frequencies(const Mixture& mix,
                                                  const std::vector<double>& T,
                                                  const std::vector<double>& g) {
  check_all(mix, T, g);
  const std::size_t S = mix.species();
  std::vector<double> nu(S, 0.0);
  for (std::size_t i = 0; i < S; ++i)
    for (std::size_t j = 0; j < S; ++j) {
      const double sij = sigma_pair(mix, i, j);
      nu[i] += 2.0 * kSqrt2Pi * mix.number_density[j] * sij * sij * g[i * S + j] *
               std::sqrt(rel_variance(mix, T, i, j));
    }
  return nu;
}

// ---------------------------------------------------------------------------
// HCS, one species
// ---------------------------------------------------------------------------

// Energy lost per collision (1 - e^2)(m/4)(s.g)^2; rate per volume
// (1/2) n^2 g sigma^2 (pi/2)<|g|^3> (1 - e^2) m/4 with s2 = 2T/m, divided by
// (3/2) n T: zeta0 = (4 sqrt(pi)/3)(1 - e^2) n sigma^2 g sqrt(T/m). Same as
// Brilliantov & Poeschel, Kinetic Theory of Granular Gases (OUP 2004), and
// Garzo & Dufty, PRE 59, 5895 (1999) at a2 = 0; the S = 1 case of
// partial_cooling_rates.
double hcs_cooling_rate(double n, double sigma, double g, double T, double m, double e) {
  require(non_negative(n), "number density must be >= 0");
  require(positive(sigma) && positive(g) && positive(T) && positive(m),
          "sigma, g, T, m must be > 0");
  check_restitution(e);
  return 4.0 * kSqrtPi / 3.0 * (1.0 - e * e) * n * sigma * sigma * g * std::sqrt(T / m);
}

// van Noije & Ernst, Granular Matter 1, 57 (1998), linearised in a2, general d:
//   a2 = 16(1 - e)(1 - 2e^2) / (9 + 24 d - (41 - 8 d) e + 30 (1 - e) e^2);
// d = 3 gives the denominator 81 - 17 e + 30 e^2 (1 - e). a2 changes sign at
// e = 1/sqrt(2).
double sonine_a2(double e) {
  check_restitution(e);
  return 16.0 * (1.0 - e) * (1.0 - 2.0 * e * e) / (81.0 - 17.0 * e + 30.0 * e * e * (1.0 - e));
}

// van Noije & Ernst (1998): zeta = zeta0 (1 + 3 a2/16) to first order in a2.
double hcs_cooling_rate_sonine(double n, double sigma, double g, double T, double m, double e) {
  return hcs_cooling_rate(n, sigma, g, T, m, e) * (1.0 + 3.0 * sonine_a2(e) / 16.0);
}

// Haff, J. Fluid Mech. 134, 401 (1983): dT/dt = -zeta0 (T/T0)^(1/2) T.
double haff_temperature(double t, double T0, double zeta0) {
  require(non_negative(t), "time must be >= 0");
  require(positive(T0), "T0 must be > 0");
  require(non_negative(zeta0), "cooling rate must be >= 0");
  const double tau = 1.0 + 0.5 * zeta0 * t;
  return T0 / (tau * tau);
}

// dC/dt = nu0 sqrt(T/T0) = nu0 / (1 + zeta0 t/2).
double haff_collisions_per_particle(double t, double nu0, double zeta0) {
  require(non_negative(t), "time must be >= 0");
  require(non_negative(nu0) && non_negative(zeta0), "rates must be >= 0");
  if (zeta0 == 0.0) return nu0 * t;
  return 2.0 * nu0 / zeta0 * std::log1p(0.5 * zeta0 * t);
}

// ---------------------------------------------------------------------------
// HCS, mixtures
// ---------------------------------------------------------------------------

// Energy change of i in one collision, with v1 = G + mu_ji g:
//   dE_i = -m_i mu_ji (1 + e)(s.g)[(s.G) + mu_ji (1 - e)(s.g)/2].
// Averaging with E[G|g] = c g and int ds Theta |s.g|^3 = pi g^3/2:
//   dE_i/dt|_j = -n_i n_j g sigma^2 m_i mu_ji (1 + e)[c + mu_ji (1 - e)/2] 4 sqrt(2 pi) s2^(3/2),
// and with zeta_ij = -(dE_i/dt|_j)/((3/2) n_i T_i), after using
// c + mu_ji (1 - e)/2 = (T_i/(2 m_i s2))[2 - mu_ji (1 + e) m_i s2/T_i]:
//   zeta_ij = (4 sqrt(2 pi)/3) n_j g_ij sigma_ij^2 mu_ji (1 + e_ij) s_ij
//             [2 - mu_ji (1 + e_ij)(1 + m_i T_j/(m_j T_i))].
// Writing s_ij = v0 sqrt((theta_i + theta_j)/(2 theta_i theta_j)) with
// theta_i = m_i T/(m T_i) and v0 = sqrt(2T/m) this is Garzo & Dufty, PRE 60,
// 5706 (1999) (Maxwellian approximation) and Garzo, Hrenya & Dufty, PRE 76,
// 031303 (2007) (Enskog contact values). Checked against Monte Carlo in the tests.
std::vector<double> partial_cooling_rates(const Mixture& mix, const std::vector<double>& T,
                                          const std::vector<double>& g) {
  check_all(mix, T, g);
  const std::size_t S = mix.species();
  std::vector<double> zeta(S, 0.0);
  for (std::size_t i = 0; i < S; ++i)
    for (std::size_t j = 0; j < S; ++j) {
      const double sij = sigma_pair(mix, i, j);
      const double mu = mu_ji(mix, i, j);
      const double ep = 1.0 + mix.restitution[i * S + j];
      const double s2 = rel_variance(mix, T, i, j);
      const double bracket = 2.0 - mu * ep * mix.mass[i] * s2 / T[i];
      zeta[i] += 4.0 * kSqrt2Pi / 3.0 * mix.number_density[j] * g[i * S + j] * sij * sij * mu *
                 ep * std::sqrt(s2) * bracket;
    }
  return zeta;
}

std::vector<double> partial_cooling_rates(const Mixture& mix, const std::vector<double>& T) {
  return partial_cooling_rates(mix, T, contact_values(mix));
}

// (3/2) n T zeta = sum_i (3/2) n_i T_i zeta_i, i.e. zeta = sum_i x_i T_i zeta_i / T
// (Garzo & Dufty 1999).
double total_cooling_rate(const Mixture& mix, const std::vector<double>& T,
                          const std::vector<double>& g) {
  const std::vector<double> zeta = partial_cooling_rates(mix, T, g);
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < mix.species(); ++i) {
    num += mix.number_density[i] * T[i] * zeta[i];
    den += mix.number_density[i] * T[i];
  }
  return num / den;
}

double total_cooling_rate(const Mixture& mix, const std::vector<double>& T) {
  return total_cooling_rate(mix, T, contact_values(mix));
}

// Energy lost per collision (1 - e^2) m_i mu_ji (s.g)^2/2 (reduced mass
// m_i mu_ji); with int ds Theta |s.g|^3 = pi g^3/2 and <|g|^3>:
//   W_ij = 2 sqrt(2 pi) n_i n_j g sigma^2 m_i mu_ji (1 - e^2) s2^(3/2),  1/2 for i == j.
std::vector<double> pair_dissipation_rate_densities(const Mixture& mix,
                                                    const std::vector<double>& T,
                                                    const std::vector<double>& g) {
  check_all(mix, T, g);
  const std::size_t S = mix.species();
  std::vector<double> W(S * S);
  for (std::size_t i = 0; i < S; ++i)
    for (std::size_t j = 0; j < S; ++j) {
      const double sij = sigma_pair(mix, i, j);
      const double e = mix.restitution[i * S + j];
      const double s2 = rel_variance(mix, T, i, j);
      double w = 2.0 * kSqrt2Pi * mix.number_density[i] * mix.number_density[j] *
                 g[i * S + j] * sij * sij * mix.mass[i] * mu_ji(mix, i, j) * (1.0 - e * e) * s2 *
                 std::sqrt(s2);
      if (i == j) w *= 0.5;
      W[i * S + j] = w;
    }
  return W;
}

// Garzo & Dufty (1999): in the HCS all T_i decay at one rate, so
// zeta_1(T_1, T_2) = zeta_2(T_1, T_2). zeta_i is homogeneous of degree 1/2 in
// the temperatures, so only gamma = T_1/T_2 matters; we set T_2 = 1.
// f(u) = zeta_1 - zeta_2 at T_1 = e^u goes to -inf as u -> -inf (the cold
// species 1 gains energy from species 2 without bound) and to +inf as
// u -> +inf, so a bracket exists; it is found by widening [-1, 1] and the
// root by bisection to full double precision (about 60 halvings).
double hcs_temperature_ratio(const Mixture& mix, const std::vector<double>& g) {
  check_mixture(mix);
  require(mix.species() == 2, "hcs_temperature_ratio needs exactly two species");
  check_contacts(mix, g);
  auto f = [&](double u) {
    const std::vector<double> z = partial_cooling_rates(mix, {std::exp(u), 1.0}, g);
    return z[0] - z[1];
  };
  double lo = -1.0, hi = 1.0;
  double flo = f(lo), fhi = f(hi);
  constexpr double kMaxLog = 80.0;  // gamma within e^(+-80)
  while (flo > 0.0 && lo > -kMaxLog) {
    hi = lo;
    fhi = flo;
    lo *= 2.0;
    flo = f(lo);
  }
  while (fhi < 0.0 && hi < kMaxLog) {
    lo = hi;
    flo = fhi;
    hi *= 2.0;
    fhi = f(hi);
  }
  if (flo == 0.0) return std::exp(lo);
  if (fhi == 0.0) return std::exp(hi);
  if (!(flo < 0.0 && fhi > 0.0))
    throw std::runtime_error("granmix::theory: no HCS temperature ratio in [e^-80, e^80]");
  for (int it = 0; it < 200 && hi - lo > 4.0 * std::numeric_limits<double>::epsilon() *
                                                 std::max(1.0, std::abs(lo));
       ++it) {
    const double mid = 0.5 * (lo + hi);
    const double fm = f(mid);
    if (fm == 0.0) return std::exp(mid);
    if (fm < 0.0)
      lo = mid;
    else
      hi = mid;
  }
  return std::exp(0.5 * (lo + hi));
}

double hcs_temperature_ratio(const Mixture& mix) {
  return hcs_temperature_ratio(mix, contact_values(mix));
}

// S species: integrate d ln(T_i/T)/dt = -(zeta_i - zeta) (explicit Euler,
// step 0.25/max_i nu_i) from equipartition until max_i |zeta_i - zeta| <
// 1e-12 max_i nu_i. The HCS is the attracting fixed point of these
// equations; since zeta_i are homogeneous of degree 1/2, T is kept at 1.
std::vector<double> hcs_temperature_fractions(const Mixture& mix, const std::vector<double>& g) {
  check_mixture(mix);
  check_contacts(mix, g);
  const std::size_t S = mix.species();
  double ntot = 0.0;
  for (double n : mix.number_density) ntot += n;
  std::vector<double> theta(S, 1.0);
  constexpr long kMaxSteps = 20'000'000;
  for (long step = 0; step < kMaxSteps; ++step) {
    const std::vector<double> z = partial_cooling_rates(mix, theta, g);
    const std::vector<double> nu = species_collision_frequencies(mix, theta, g);
    double num = 0.0, den = 0.0;
    for (std::size_t i = 0; i < S; ++i) {
      num += mix.number_density[i] * theta[i] * z[i];
      den += mix.number_density[i] * theta[i];
    }
    const double zeta = num / den;
    const double numax = *std::max_element(nu.begin(), nu.end());
    double resid = 0.0;
    for (std::size_t i = 0; i < S; ++i) resid = std::max(resid, std::abs(z[i] - zeta));
    if (resid <= 1e-12 * numax) return theta;
    const double h = 0.25 / numax;
    double norm = 0.0;
    for (std::size_t i = 0; i < S; ++i) {
      theta[i] *= std::exp(-h * (z[i] - zeta));
      norm += mix.number_density[i] * theta[i];
    }
    norm /= ntot;
    for (double& t : theta) t /= norm;
  }
  throw std::runtime_error("granmix::theory: HCS temperature fractions did not converge");
}

std::vector<double> hcs_temperature_fractions(const Mixture& mix) {
  return hcs_temperature_fractions(mix, contact_values(mix));
}

// ---------------------------------------------------------------------------
// Self-diffusion and velocity autocorrelation
// ---------------------------------------------------------------------------

// Chapman & Cowling (1970), Ch. 10: [D]_1 = 3/(8 n sigma^2) sqrt(T/(pi m)) for
// rigid elastic spheres; Enskog (Ch. 16) divides by g. Higher Sonine orders
// raise D by ~1.9% in the dilute limit (kSelfDiffusionSonineCorrection).
// Beyond Enskog (uncorrelated binary collisions), correlated recollisions
// and the hydrodynamic long-time tail <v(0).v(t)> ~ t^(-3/2) (Alder, Gass &
// Wainwright, J. Chem. Phys. 53, 3813 (1970)) make the MD value exceed the
// Enskog one at intermediate densities (roughly by 10-25% in their data)
// and fall below it near freezing (caging); at phi ~ 0.01 both effects are
// negligible next to the 1.9% Sonine correction.
// Green-Kubo: D = (1/3) int_0^inf <v(0).v(t)> dt.
double enskog_self_diffusion(double n, double sigma, double g, double T, double m) {
  require(positive(n) && positive(sigma) && positive(g) && positive(T) && positive(m),
          "n, sigma, g, T, m must be > 0");
  return 3.0 / (8.0 * n * sigma * sigma * g) * std::sqrt(T / (kPi * m));
}

double velocity_relaxation_time(double D, double T, double m) {
  require(positive(D) && positive(T) && positive(m), "D, T, m must be > 0");
  return D * m / T;
}

// Exponential VACF of the Enskog (single relaxation time) approximation;
// (1/3) int_0^inf (3T/m) e^(-t/tau_v) dt = T tau_v/m = D.
double enskog_vacf(double t, double T, double m, double D) {
  require(std::isfinite(t), "time must be finite");
  return 3.0 * T / m * std::exp(-std::abs(t) / velocity_relaxation_time(D, T, m));
}

// Velocity persistence (Enskog / first Sonine: the collisional change of v1
// projected on v1). With Dv1 = -mu_ji (1 + e)(s.g) s and
// E[s.v1 | g, s] = (c + mu_ji)(s.g) = (T_i/(m_i s2)) (s.g),
//   <v1.Dv1> per unit time from j = -mu_ji (1 + e) n_j g sigma^2 (T_i/(m_i s2)) (pi/2) <|g|^3>
//                                  = -mu_ji (1 + e) n_j g sigma^2 (T_i/m_i) 4 sqrt(2 pi) s2^(1/2),
// and dividing by <v1^2> = 3 T_i/m_i:
//   nu_ij = (4 sqrt(2 pi)/3) n_j g_ij sigma_ij^2 mu_ji (1 + e_ij) s_ij.
// One species, e = 1: nu = (8 sqrt(pi)/3) n sigma^2 g sqrt(T/m) = T/(m D_Enskog).
// Elastic mixture at common T: T/(m_i nu_ij) = [D_ij]_1 / x_j, i.e. Blanc's law.
std::vector<double> species_velocity_persistence_rates(const Mixture& mix,
                                                       const std::vector<double>& T,
                                                       const std::vector<double>& g) {
  check_all(mix, T, g);
  const std::size_t S = mix.species();
  std::vector<double> nu(S, 0.0);
  for (std::size_t i = 0; i < S; ++i)
    for (std::size_t j = 0; j < S; ++j) {
      const double sij = sigma_pair(mix, i, j);
      nu[i] += 4.0 * kSqrt2Pi / 3.0 * mix.number_density[j] * g[i * S + j] * sij * sij *
               mu_ji(mix, i, j) * (1.0 + mix.restitution[i * S + j]) *
               std::sqrt(rel_variance(mix, T, i, j));
    }
  return nu;
}

std::vector<double> species_self_diffusion(const Mixture& mix, const std::vector<double>& T,
                                           const std::vector<double>& g) {
  const std::vector<double> nu = species_velocity_persistence_rates(mix, T, g);
  std::vector<double> D(mix.species());
  for (std::size_t i = 0; i < D.size(); ++i) D[i] = T[i] / (mix.mass[i] * nu[i]);
  return D;
}

// In the HCS T_i(t) = T_i0/tau^2, nu_i(t) = nu_i0/tau with tau = 1 + zeta0 t/2,
// and the Enskog VACF is hcs_vacf below. Then
//   (1/3) int_0^t <v_i(t).v_i(t')> dt' -> T_i(t)/(m_i (nu_i(t) - zeta(t)/2))
// for zeta0 t >> 1 (exact integral of the power law), which defines D_i in
// the HCS. One species: nu - zeta/2 = (1 + e)^2/4 times the elastic
// (8 sqrt(pi)/3) n sigma^2 g sqrt(T/m), i.e. D = 4/(1 + e)^2 D_Enskog. The
// same structure (a nu - zeta/2 denominator) is the Maxwellian limit of the
// Chapman-Enskog HCS self-diffusion (Brey, Ruiz-Montero, Cubero & Garcia-Rojo,
// Phys. Fluids 12, 876 (2000); Brilliantov & Poeschel, PRE 61, 1716 (2000));
// their Sonine (a2) corrections are not included here.
std::vector<double> hcs_species_self_diffusion(const Mixture& mix, const std::vector<double>& T,
                                               const std::vector<double>& g) {
  const std::vector<double> nu = species_velocity_persistence_rates(mix, T, g);
  const double zeta = total_cooling_rate(mix, T, g);
  std::vector<double> D(mix.species());
  for (std::size_t i = 0; i < D.size(); ++i) {
    const double rate = nu[i] - 0.5 * zeta;
    if (!(rate > 0.0))
      throw std::domain_error("granmix::theory: nu_i <= zeta/2, no HCS diffusion coefficient");
    D[i] = T[i] / (mix.mass[i] * rate);
  }
  return D;
}

// d<v(t_w).v(t)>/dt = -nu(t) <v(t_w).v(t)> with nu(t) = nu0/tau(t):
// integral = (2 nu0/zeta0) ln(tau(t)/tau(t_w)).
double hcs_vacf(double t_w, double t, double T_i0, double m_i, double nu_i0, double zeta0) {
  require(non_negative(t_w) && std::isfinite(t) && t >= t_w, "need 0 <= t_w <= t");
  require(positive(T_i0) && positive(m_i), "T_i0 and m_i must be > 0");
  require(non_negative(nu_i0) && non_negative(zeta0), "rates must be >= 0");
  const double T_w = haff_temperature(t_w, T_i0, zeta0);
  double decay;
  if (zeta0 == 0.0)
    decay = std::exp(-nu_i0 * (t - t_w));
  else
    decay = std::exp(-2.0 * nu_i0 / zeta0 *
                     (std::log1p(0.5 * zeta0 * t) - std::log1p(0.5 * zeta0 * t_w)));
  return 3.0 * T_w / m_i * decay;
}

// ---------------------------------------------------------------------------
// Shear-mode instability
// ---------------------------------------------------------------------------

// Transverse velocity u_perp obeys rho du/dt = -eta k^2 u (it decouples from
// the other modes); scaled by the thermal speed, which decays at zeta/2,
// u*(t) grows iff zeta/2 > eta k^2/rho, i.e. k < k_perp = sqrt(rho zeta/(2 eta))
// (Brey, Ruiz-Montero & Cubero, PRE 60, 3150 (1999); Garzo, PRE 72, 021106
// (2005)). Dilute Navier-Stokes viscosity, first Sonine with a2 = 0
// (Brey, Dufty, Kim & Santos, PRE 58, 4638 (1998); Garzo & Dufty, PRE 59,
// 5895 (1999)): eta = eta0/(nu_eta* - zeta*/2), eta0 = (5/(16 sigma^2)) sqrt(m T/pi),
// nu_eta* = (3 - e)(1 + e)/4, zeta* = zeta0/(n T/eta0) = (5/12)(1 - e^2).
// Then rho zeta/(2 eta) = (256 pi/25) n^2 sigma^4 zeta*(nu_eta* - zeta*/2)/2.
// The contact value g multiplies both collision frequencies (kinetic part
// of the Enskog viscosity); collisional transfer (O(phi)) is neglected.
double shear_mode_critical_wavenumber(double n, double sigma, double e, double g) {
  require(non_negative(n) && positive(sigma) && positive(g), "need n >= 0, sigma > 0, g > 0");
  check_restitution(e);
  const double zeta_star = 5.0 / 12.0 * (1.0 - e * e);
  const double nu_eta_star = (3.0 - e) * (1.0 + e) / 4.0;
  return g * 16.0 * kSqrtPi / 5.0 * n * sigma * sigma *
         std::sqrt(0.5 * zeta_star * (nu_eta_star - 0.5 * zeta_star));
}

double shear_mode_critical_length(double n, double sigma, double e, double g) {
  const double k = shear_mode_critical_wavenumber(n, sigma, e, g);
  if (k == 0.0) return std::numeric_limits<double>::infinity();
  return 2.0 * kPi / k;
}

bool box_is_shear_stable(double L, double n, double sigma, double e, double g) {
  require(positive(L), "box side must be > 0");
  return L < shear_mode_critical_length(n, sigma, e, g);
}

// ln a(t) = int (zeta/2 - eta k^2/rho) dt, both rates proportional to
// 1/tau(t): exponent (2/zeta0)(zeta0/2 - nu_k0 k^2) ln tau = (1 - k^2/k_perp^2) ln tau.
double shear_mode_amplification(double t, double zeta0, double k, double k_perp) {
  require(non_negative(t) && non_negative(zeta0), "need t >= 0, zeta0 >= 0");
  require(non_negative(k) && positive(k_perp), "need k >= 0, k_perp > 0");
  const double r = k / k_perp;
  return std::pow(1.0 + 0.5 * zeta0 * t, 1.0 - r * r);
}

}  // namespace granmix::theory
