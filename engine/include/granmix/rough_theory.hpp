// Kinetic theory of rough spheres and of velocity-dependent restitution, in
// the same approximation as theory.hpp: molecular chaos, Maxwellian
// translational and rotational velocities at the species' temperatures,
// uncorrelated, with the Enskog contact values as factors on the rates.
//
// The collision rule is that of engine/src/collision_rules.hpp (Luding,
// Huthmann, McNamara & Zippelius, PRE 58, 3416 (1998), for unequal masses,
// diameters and moments of inertia). The rates below are derived in
// rough_theory.cpp; for one species they are those of Huthmann & Zippelius,
// PRE 56, R6275 (1997) and Luding et al. (1998), for smooth mixtures those of
// Garzo & Dufty, PRE 60, 5706 (1999) (checked in tests/rough_theory_test.cpp),
// and for rough mixtures they are the Maxwellian energy production rates of
// Santos, Kremer & Garzo, Prog. Theor. Phys. Suppl. 184, 31 (2010), derived
// here independently.
//
// Known limits of the Maxwellian approximation: the velocity distribution
// of a cooling gas is not Gaussian (its Sonine corrections) and, for rough
// spheres, translational and angular velocities become correlated
// (Brilliantov, Poeschel, Kranz & Zippelius, PRL 98, 128001 (2007)); both
// move T_rot/T_tr by up to a few percent, most near the smooth limit
// beta -> -1 (docs/validation.md quotes what the simulations show).
#pragma once

#include <vector>

#include "granmix/theory.hpp"

namespace granmix::theory {

/// What rough spheres and viscoelastic restitution add to a Mixture.
struct Contacts {
  std::vector<double> inertia;                 ///< q_i of I_i = q_i m_i (sigma_i/2)^2; empty: smooth spheres
  std::vector<double> tangential_restitution;  ///< beta_ij, S x S; empty: -1 (smooth)
  /// delta_ij of e = e(delta_ij g_n^(1/5)) (engine/src/viscoelastic.hpp), S x S;
  /// empty: the Mixture's constant restitution.
  std::vector<double> viscoelastic_delta;
};

/// dT_i/dt and dT_i^rot/dt of each species (T^rot_i = I_i <w^2>_i / 3).
struct TemperatureRates {
  std::vector<double> translational;
  std::vector<double> rotational;
};

/// The collisional rates of change at temperatures T (translational) and
/// T_rot (rotational; ignored for smooth spheres), contact values g.
TemperatureRates temperature_rates(const Mixture& mix, const Contacts& contacts, const std::vector<double>& T,
                                   const std::vector<double>& T_rot, const std::vector<double>& g);

/// The cooling rate of the kinetic energy, translational plus rotational:
/// -(dE/dt) / E with E = sum_i (3/2) n_i (T_i + T^rot_i); BMCSL contact values.
double energy_cooling_rate(const Mixture& mix, const Contacts& contacts, const std::vector<double>& T,
                           const std::vector<double>& T_rot);

/// T_rot / T_tr of the homogeneous cooling state of one species of rough
/// spheres with constant e and beta, moment of inertia factor q (Huthmann &
/// Zippelius 1997; Luding et al. 1998): the positive root of
/// B r^2 + (C - A) r - B = 0 with eta = q (1 + beta) / (2 (1 + q)),
/// A = (1 - e^2)/4 + eta (1 - eta), B = eta^2 / q, C = (eta / q)(1 - eta / q).
/// Undefined (infinite) for beta = -1, where the spins keep their energy.
double rough_hcs_rotation_ratio(double e, double beta, double q);

/// The homogeneous cooling state of an S-species rough mixture: T_i / T and
/// T^rot_i / T (T = sum_i x_i T_i), at which every translational and
/// rotational temperature decays at the same rate. Constant restitution only.
/// Smooth spheres (no inertia, or beta = -1 for every pair): the spins
/// keep their energy and take no part; only T_i / T is found (rotational
/// empty), Garzo & Dufty's HCS.
struct HcsTemperatures {
  std::vector<double> translational;
  std::vector<double> rotational;
};
HcsTemperatures rough_hcs_temperatures(const Mixture& mix, const Contacts& contacts, const std::vector<double>& g);
HcsTemperatures rough_hcs_temperatures(const Mixture& mix, const Contacts& contacts);

/// The energy production rates of Santos, Kremer & Garzo (2010) pair by
/// pair, in their notation: xi_ij^tr = -(dT_i/dt)_j / T_i and xi_ij^rot =
/// -(dT^rot_i/dt)_j / T^rot_i, the rates of change of species i's
/// translational and rotational temperatures by its collisions with j
/// (S x S, row i). Constant restitution, rough spheres; the closed forms
/// (R1)-(R2) are in rough_theory.cpp. The species' rates are the row sums.
struct ProductionRates {
  std::vector<double> translational;  ///< xi_ij^tr, [i * S + j]
  std::vector<double> rotational;     ///< xi_ij^rot, [i * S + j]
};
ProductionRates production_rates(const Mixture& mix, const Contacts& contacts, const std::vector<double>& T,
                                 const std::vector<double>& T_rot, const std::vector<double>& g);

/// The HCS of a binary rough mixture as Santos, Kremer & Garzo (2010) state
/// it: T_1/T_2 (translational) and theta_i = T^rot_i / T_i, at which the four
/// production rates xi_1^tr = xi_2^tr = xi_1^rot = xi_2^rot (R3), with the
/// production rates of (R1)-(R2); BMCSL contact values.
struct BinaryRoughHcs {
  double temperature_ratio = 0;  ///< T_1 / T_2
  double rotation_ratio[2]{};    ///< T^rot_i / T_i
  double cooling_rate = 0;       ///< the common rate at T = sum_i x_i T_i = 1
};
BinaryRoughHcs binary_rough_hcs(const Mixture& mix, const Contacts& contacts);

/// The Maxwellian average of (1 + e)^power over the normal relative
/// velocities g_n of colliding pairs, weighted by g_n^2 (the weight of the
/// energy and momentum exchanged), for viscoelastic e(delta g_n^(1/5)) and
/// relative velocity variance s2 per component: <(1 + e)^p g_n^2> / <g_n^2>.
double viscoelastic_moment(double delta, double s2, int power);

}  // namespace granmix::theory
