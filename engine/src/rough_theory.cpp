// Rough spheres and velocity-dependent restitution; see rough_theory.hpp.
//
// Derivation. Spheres i, j (masses m, radii a, I = q m a^2), contact normal
// n, relative velocity g = v_i - v_j, g_n = n.g. The rule
// (collision_rules.hpp) is the impulse P = -(1 + e) mu g_n n - (1 + beta)
// mu_t g_t on i, mu = m_i m_j / (m_i + m_j), 1/mu_t = 1/mu + 1/(q_i m_i) +
// 1/(q_j m_j), with g_t = (g - g_n n) - w, w = (a_i w_i + a_j w_j) x n, and
// spin changes dw_i = (1 + beta) mu_t (n x g_t) / (q_i m_i a_i).
// Per collision, for i:
//   dE_tr,i  = v_i.P + |P|^2 / (2 m_i),
//   dE_rot,i = I_i w_i.dw_i + I_i |dw_i|^2 / 2.
// Under molecular chaos with Maxwellians (translational variance T_i/m_i,
// angular T^rot_i/I_i per component, all independent), collisions are
// weighted by |g_n|; then E[v_i | g] = (T_i / (m_i s2)) g with s2 = T_i/m_i +
// T_j/m_j, the two tangential components of g are unweighted, and
//   <g_n^2> = <|g_t - g_n n|^2> = 2 s2,  <|w|^2> = 2 r2,
//   r2 = T^rot_i/(q_i m_i) + T^rot_j/(q_j m_j),  <g_t . (w_i x n)> = -2 a_i T^rot_i / I_i.
// With M1 = <(1 + e) g_n^2> / <g_n^2> and M2 = <(1 + e)^2 g_n^2> / <g_n^2>
// (1 + e and (1 + e)^2 for a constant e):
//   <dE_tr,i>  = -2 (T_i/m_i) [M1 mu + (1 + beta) mu_t] + [M2 mu^2 s2 + (1 + beta)^2 mu_t^2 (s2 + r2)] / m_i,
//   <dE_rot,i> = [-2 (1 + beta) mu_t T^rot_i + (1 + beta)^2 mu_t^2 (s2 + r2)] / (q_i m_i).
// An i sphere meets j spheres at the rate nu_ij = n_j sigma_ij^2 g_ij
// sqrt(8 pi s2), and (3/2) dT_i/dt = sum_j nu_ij <dE_tr,i>, the same for
// rotation. For beta = -1 and constant e this is Garzo & Dufty's partial
// cooling rate (theory.cpp); for one species it gives
//   dT/dt = -(4 nu/3) [A T - B T_rot],  dT_rot/dt = (4 nu/3) [B T - C T_rot]
// with nu = 4 sqrt(pi) n sigma^2 g sqrt(T/m) and A, B, C of
// rough_hcs_rotation_ratio (Huthmann & Zippelius 1997, Luding et al. 1998).
//
// The same rates in the notation of Santos, Kremer & Garzo (2010): with
// mu_ij = m_i / (m_i + m_j), kappa_i = q_i, theta_i = T^rot_i / T_i,
// a = (1 + e_ij) / 2 and b = (1 + beta_ij) / 2 * mu_t / mu, i.e.
// b = (1 + beta_ij)/2 * kappa_i kappa_j / (kappa_i kappa_j + kappa_i mu_ij + kappa_j mu_ji)
// (mu / m_i = mu_ji, mu / m_j = mu_ij), the averages above divided by -T_i
// and -T^rot_i give the production rates
//  (R1) xi_ij^tr  = (8/3) nu_ij mu_ji [a (1 - mu_ji a) + b (1 - mu_ji b) - (a^2 + b^2) mu_ij T_j / T_i
//                                      - b^2 (mu_ji theta_i / kappa_i + mu_ij theta_j T_j / (kappa_j T_i))],
//  (R2) xi_ij^rot = (8/3) nu_ij mu_ji (b / kappa_i) [1 - mu_ji b / kappa_i
//                                      - b (mu_ji T_i + mu_ij T_j (1 + theta_j / kappa_j)) / T^rot_i],
// and the homogeneous cooling state is where the 2 S species rates
// xi_i^tr = sum_j xi_ij^tr and xi_i^rot = sum_j xi_ij^rot are all equal:
//  (R3) xi_1^tr = xi_2^tr = xi_1^rot = xi_2^rot (binary), the common value the
//       cooling rate zeta of every temperature.
// For one species (mu_ij = 1/2) R1 and R2 are Huthmann & Zippelius's rates
// (4 nu/3)(A - B theta) and (4 nu/3)(C - B/theta), in the form Santos,
// Kremer & dos Santos, Phys. Fluids 23, 030604 (2011) write them; for
// beta_ij = -1 (b = 0) R1 is Garzo & Dufty's partial cooling rate. These
// are the Maxwellian rates of Santos, Kremer & Garzo, Prog. Theor. Phys.
// Suppl. 184, 31 (2010), derived here from the engine's collision rule; their
// published equations were not at hand to compare term by term, so the
// labels R1-R3 are this file's, and the checks are the limits above and a
// Monte Carlo of the engine's rule (tests/rough_theory_test.cpp).
#include "granmix/rough_theory.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "viscoelastic.hpp"

namespace granmix::theory {
namespace {

constexpr double kSqrt8Pi = 2.0 * std::numbers::sqrt2 / std::numbers::inv_sqrtpi;

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("granmix::theory: ") + what);
}

double beta_of(const Contacts& c, std::size_t S, std::size_t i, std::size_t j) {
  return c.tangential_restitution.empty() ? -1.0 : c.tangential_restitution[i * S + j];
}

void check_contacts(const Mixture& mix, const Contacts& c) {
  const std::size_t S = mix.species();
  require(c.inertia.empty() || c.inertia.size() == S, "inertia: one per species");
  for (double q : c.inertia) require(std::isfinite(q) && q > 0.0, "inertia must be > 0");
  require(c.tangential_restitution.empty() || c.tangential_restitution.size() == S * S,
          "tangential restitution must be S x S");
  require(c.tangential_restitution.empty() || !c.inertia.empty(), "rough spheres need their inertia");
  for (double b : c.tangential_restitution) require(b >= -1.0 && b <= 1.0, "tangential restitution must be in [-1, 1]");
  require(c.viscoelastic_delta.empty() || c.viscoelastic_delta.size() == S * S, "viscoelastic delta must be S x S");
  require(mix.mass.size() == S && mix.diameter.size() == S && mix.restitution.size() == S * S,
          "a mixture needs masses, diameters and an S x S restitution");
}

}  // namespace

// With y = g_n^2 / (2 s2) the weight g_n^3 exp(-g_n^2 / (2 s2)) dg_n is
// y exp(-y) dy; with y = u^2 the integrand 2 u^3 exp(-u^2) f is smooth
// enough near 0 (e - 1 goes as g_n^(1/5)) for Simpson's rule on [0, 8].
double viscoelastic_moment(double delta, double s2, int power) {
  require(std::isfinite(delta) && delta >= 0.0 && std::isfinite(s2) && s2 > 0.0, "delta >= 0 and s2 > 0 required");
  constexpr int kIntervals = 800;
  constexpr double kEnd = 8.0;
  const double h = kEnd / kIntervals;
  double sum = 0.0;
  for (int k = 0; k <= kIntervals; ++k) {
    const double u = k * h;
    const double g = std::sqrt(2.0 * s2) * u;
    const double e = viscoelastic::restitution(viscoelastic::scaled_speed(delta, g));
    const double weight = (k == 0 || k == kIntervals) ? 1.0 : (k % 2 ? 4.0 : 2.0);
    sum += weight * 2.0 * u * u * u * std::exp(-u * u) * std::pow(1.0 + e, power);
  }
  return sum * h / 3.0;
}

TemperatureRates temperature_rates(const Mixture& mix, const Contacts& c, const std::vector<double>& T,
                                   const std::vector<double>& T_rot, const std::vector<double>& g) {
  check_contacts(mix, c);
  const std::size_t S = mix.species();
  const bool rough = !c.inertia.empty();
  require(T.size() == S && g.size() == S * S && (!rough || T_rot.size() == S), "one temperature per species");
  TemperatureRates out{std::vector<double>(S, 0.0), std::vector<double>(S, 0.0)};
  for (std::size_t i = 0; i < S; ++i) {
    const double mi = mix.mass[i];
    const double qi = rough ? c.inertia[i] : 1.0;
    for (std::size_t j = 0; j < S; ++j) {
      const double mj = mix.mass[j];
      const double qj = rough ? c.inertia[j] : 1.0;
      const double s2 = T[i] / mi + T[j] / mj;
      const double r2 = rough ? T_rot[i] / (qi * mi) + T_rot[j] / (qj * mj) : 0.0;
      const double mu = mi * mj / (mi + mj);
      const double mu_t = rough ? 1.0 / (1.0 / mu + 1.0 / (qi * mi) + 1.0 / (qj * mj)) : 0.0;
      const double bp = 1.0 + beta_of(c, S, i, j);
      const double e = mix.restitution[i * S + j];
      const double m1 = c.viscoelastic_delta.empty() ? 1.0 + e : viscoelastic_moment(c.viscoelastic_delta[i * S + j], s2, 1);
      const double m2 = c.viscoelastic_delta.empty() ? (1.0 + e) * (1.0 + e)
                                                      : viscoelastic_moment(c.viscoelastic_delta[i * S + j], s2, 2);
      const double sigma = 0.5 * (mix.diameter[i] + mix.diameter[j]);
      const double nu = mix.number_density[j] * sigma * sigma * g[i * S + j] * kSqrt8Pi * std::sqrt(s2);
      const double tangential = bp * bp * mu_t * mu_t * (s2 + r2);
      const double d_tr = -2.0 * T[i] / mi * (m1 * mu + bp * mu_t) + (m2 * mu * mu * s2 + tangential) / mi;
      out.translational[i] += 2.0 / 3.0 * nu * d_tr;
      if (rough) out.rotational[i] += 2.0 / 3.0 * nu * (-2.0 * bp * mu_t * T_rot[i] + tangential) / (qi * mi);
    }
  }
  return out;
}

double energy_cooling_rate(const Mixture& mix, const Contacts& contacts, const std::vector<double>& T,
                           const std::vector<double>& T_rot) {
  const TemperatureRates rates = temperature_rates(mix, contacts, T, T_rot, contact_values(mix));
  const bool rough = !contacts.inertia.empty();
  double change = 0.0, energy = 0.0;
  for (std::size_t i = 0; i < mix.species(); ++i) {
    const double n = mix.number_density[i];
    change += n * (rates.translational[i] + (rough ? rates.rotational[i] : 0.0));
    energy += n * (T[i] + (rough ? T_rot[i] : 0.0));
  }
  return -change / energy;
}

ProductionRates production_rates(const Mixture& mix, const Contacts& c, const std::vector<double>& T,
                                 const std::vector<double>& T_rot, const std::vector<double>& g) {
  check_contacts(mix, c);
  require(!c.inertia.empty() && c.viscoelastic_delta.empty(), "production rates need rough spheres, constant e");
  const std::size_t S = mix.species();
  require(T.size() == S && T_rot.size() == S && g.size() == S * S, "one temperature per species");
  for (std::size_t i = 0; i < S; ++i) require(T[i] > 0.0 && T_rot[i] > 0.0, "temperatures must be > 0");
  ProductionRates xi{std::vector<double>(S * S), std::vector<double>(S * S)};
  for (std::size_t i = 0; i < S; ++i)
    for (std::size_t j = 0; j < S; ++j) {
      const double mu_ij = mix.mass[i] / (mix.mass[i] + mix.mass[j]), mu_ji = 1.0 - mu_ij;
      const double ki = c.inertia[i], kj = c.inertia[j];
      const double a = 0.5 * (1.0 + mix.restitution[i * S + j]);
      const double b = 0.5 * (1.0 + beta_of(c, S, i, j)) * ki * kj / (ki * kj + ki * mu_ij + kj * mu_ji);
      const double theta_i = T_rot[i] / T[i], theta_j = T_rot[j] / T[j], tji = T[j] / T[i];
      const double sigma = 0.5 * (mix.diameter[i] + mix.diameter[j]);
      const double nu = mix.number_density[j] * sigma * sigma * g[i * S + j] * kSqrt8Pi *
                        std::sqrt(T[i] / mix.mass[i] + T[j] / mix.mass[j]);
      const double pre = 8.0 / 3.0 * nu * mu_ji;
      xi.translational[i * S + j] =  // (R1)
          pre * (a * (1.0 - mu_ji * a) + b * (1.0 - mu_ji * b) - (a * a + b * b) * mu_ij * tji -
                 b * b * (mu_ji * theta_i / ki + mu_ij * theta_j * tji / kj));
      xi.rotational[i * S + j] =  // (R2)
          pre * b / ki * (1.0 - mu_ji * b / ki - b * (mu_ji * T[i] + mu_ij * T[j] * (1.0 + theta_j / kj)) / T_rot[i]);
    }
  return xi;
}

BinaryRoughHcs binary_rough_hcs(const Mixture& mix, const Contacts& contacts) {
  require(mix.species() == 2, "a binary mixture");
  const std::vector<double> g = contact_values(mix);
  const HcsTemperatures t = rough_hcs_temperatures(mix, contacts, g);
  require(!t.rotational.empty(), "the binary rough HCS needs beta > -1 for some pair");
  BinaryRoughHcs out;
  out.temperature_ratio = t.translational[0] / t.translational[1];
  for (std::size_t i = 0; i < 2; ++i) out.rotation_ratio[i] = t.rotational[i] / t.translational[i];
  const ProductionRates xi = production_rates(mix, contacts, t.translational, t.rotational, g);
  out.cooling_rate = xi.translational[0] + xi.translational[1];  // (R3): any of the four
  return out;
}

double rough_hcs_rotation_ratio(double e, double beta, double q) {
  require(e >= 0.0 && e <= 1.0 && beta > -1.0 && beta <= 1.0 && q > 0.0, "e in [0, 1], beta in (-1, 1], q > 0");
  const double eta = q * (1.0 + beta) / (2.0 * (1.0 + q));
  const double a = 0.25 * (1.0 - e * e) + eta * (1.0 - eta);
  const double b = eta * eta / q;
  const double c = eta / q * (1.0 - eta / q);
  return ((a - c) + std::sqrt((a - c) * (a - c) + 4.0 * b * b)) / (2.0 * b);
}

// The scaled temperatures relax to the state where every one of the
// temperatures taking part (S translational, S rotational unless the
// spheres are smooth) decays at the common rate: each is multiplied by
// exp(-h (its rate - the mean rate)) and the set rescaled to T = 1, as
// theory.cpp's hcs_temperature_fractions does for smooth mixtures.
HcsTemperatures rough_hcs_temperatures(const Mixture& mix, const Contacts& contacts, const std::vector<double>& g) {
  require(contacts.viscoelastic_delta.empty(), "the HCS needs constant restitution");
  check_contacts(mix, contacts);
  const std::size_t S = mix.species();
  const bool spins = std::any_of(contacts.tangential_restitution.begin(), contacts.tangential_restitution.end(),
                                 [](double b) { return b > -1.0; });
  const std::size_t K = spins ? 2 * S : S;  // the temperatures taking part
  double ntot = 0.0;
  for (double n : mix.number_density) ntot += n;
  std::vector<double> t(K, 1.0);  // T_i, then T^rot_i
  const std::vector<double> nu = species_collision_frequencies(mix, std::vector<double>(S, 1.0), g);
  const double h = 0.1 / *std::max_element(nu.begin(), nu.end());
  constexpr long kMaxSteps = 10'000'000;
  for (long step = 0; step < kMaxSteps; ++step) {
    const std::vector<double> T(t.begin(), t.begin() + static_cast<long>(S));
    const std::vector<double> T_rot = spins ? std::vector<double>(t.begin() + static_cast<long>(S), t.end()) : T;
    const TemperatureRates r = temperature_rates(mix, spins ? contacts : Contacts{}, T, T_rot, g);
    std::vector<double> rate(K);  // -d ln T / dt of each temperature
    double mean = 0.0;
    for (std::size_t k = 0; k < K; ++k) {
      rate[k] = k < S ? -r.translational[k] / t[k] : -r.rotational[k - S] / t[k];
      mean += rate[k] / static_cast<double>(K);
    }
    double resid = 0.0;
    for (double x : rate) resid = std::max(resid, std::abs(x - mean));
    if (resid <= 1e-12 * std::abs(mean)) {
      HcsTemperatures out{T, {}};
      if (spins) out.rotational = T_rot;
      return out;
    }
    double norm = 0.0;
    for (std::size_t k = 0; k < K; ++k) t[k] *= std::exp(-h * (rate[k] - mean));
    for (std::size_t i = 0; i < S; ++i) norm += mix.number_density[i] * t[i];
    norm /= ntot;
    for (double& x : t) x /= norm;
  }
  throw std::runtime_error("granmix::theory: the rough HCS temperatures did not converge");
}

HcsTemperatures rough_hcs_temperatures(const Mixture& mix, const Contacts& contacts) {
  return rough_hcs_temperatures(mix, contacts, contact_values(mix));
}

}  // namespace granmix::theory
