// What happens at a contact: the velocity changes. Kept apart from the motion
// between contacts (motion.hpp), so the rules hold with or without gravity.
#pragma once

namespace granmix::rules {

// Smooth inelastic hard spheres with unequal masses. With n the unit vector
// from j to i and g = v_i - v_j, the normal relative velocity g_n = n.g (< 0
// when approaching) is reversed and scaled by e:
//   v_i' = v_i - (1 + e) m_j / (m_i + m_j) g_n n
//   v_j' = v_j + (1 + e) m_i / (m_i + m_j) g_n n
// This conserves momentum for any masses. (The paper's Eqs. (4)-(9) use the
// factor (1 + e)/2 for every pair, which holds only for m_i = m_j: with
// m_A = 10 m_B it would create momentum.) The kinetic energy lost is
//   (1 - e^2) mu g_n^2 / 2,   mu = m_i m_j / (m_i + m_j).
// Returns the energy lost; `impulse` receives |J| = (1 + e) mu |g_n|.
inline double collide_pair(double* vi, double* vj, double mi, double mj, const double* n, double e,
                           double* impulse = nullptr) {
  const double gn = n[0] * (vi[0] - vj[0]) + n[1] * (vi[1] - vj[1]) + n[2] * (vi[2] - vj[2]);
  const double inv_total = 1.0 / (mi + mj);
  const double ki = (1.0 + e) * mj * inv_total * gn;
  const double kj = (1.0 + e) * mi * inv_total * gn;
  for (int d = 0; d < 3; ++d) {
    vi[d] -= ki * n[d];
    vj[d] += kj * n[d];
  }
  const double mu = mi * mj * inv_total;
  if (impulse) *impulse = (1.0 + e) * mu * (gn < 0 ? -gn : gn);
  return 0.5 * (1.0 - e * e) * mu * gn * gn;
}

// Rough spheres: the tangential part of a collision (Walton's rule with
// constant tangential restitution; Luding, Huthmann, McNamara & Zippelius,
// Phys. Rev. E 58, 3416 (1998), Eqs. (1)-(5), here for unequal masses,
// diameters and moments of inertia; O. R. Walton in "Particulate Two-Phase
// Flow", Butterworth-Heinemann 1993, for the general form).
//
// Spheres i and j with masses m, radii a, moments of inertia I = q m a^2
// and angular velocities w touch at the point r_i - a_i n = r_j + a_j n
// (n the unit vector from j to i). The velocity of that point on i relative
// to j is
//   g_c = v_i - v_j - (a_i w_i + a_j w_j) x n,
// with normal part g_n = n.g_c = n.g and tangential part g_t = g_c - g_n n.
// An impulse P on i (-P on j) at the contact changes
//   v_i += P / m_i,  v_j -= P / m_j,  w_i -= n x P / (q_i m_i a_i),  w_j -= n x P / (q_j m_j a_j),
// which conserves linear momentum and the angular momentum about the contact
// point (hence the total, orbital plus spin). Its normal part changes g_n by
// P_n / mu, mu = m_i m_j / (m_i + m_j), its tangential part g_t by P_t / mu_t,
//   1 / mu_t = 1 / m_i + 1 / m_j + 1 / (q_i m_i) + 1 / (q_j m_j),
// and neither touches the other's component: the rule is the smooth rule
// above for g_n -> -e g_n plus, independently, g_t -> -beta g_t:
//   P_t = -(1 + beta) mu_t g_t.
// beta = -1 is the smooth sphere (no tangential impulse), beta = +1 the
// perfectly rough one (g_t reversed; energy conserved when e = 1). The
// kinetic energy, translational plus rotational, drops by
//   (1 - e^2) mu g_n^2 / 2 + (1 - beta^2) mu_t |g_t|^2 / 2.
struct Spin {
  double* w;      // angular velocity, changed in place
  double radius;  // a = sigma / 2
  double q;       // I = q m a^2 (2/5 for a solid sphere)
};

namespace detail {
inline void cross(const double* a, const double* b, double* out) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}
}  // namespace detail

// The tangential impulse of a contact with tangential contact velocity g_t
// (perpendicular to n), reduced mass mu_t and tangential restitution beta,
// and the energy it dissipates: P_t = -(1 + beta) mu_t g_t.
inline double tangential_impulse(const double* gt, double mu_t, double beta, double* pt) {
  const double k = -(1.0 + beta) * mu_t;
  for (int d = 0; d < 3; ++d) pt[d] = k * gt[d];
  return 0.5 * (1.0 - beta * beta) * mu_t * (gt[0] * gt[0] + gt[1] * gt[1] + gt[2] * gt[2]);
}

// The whole rule for two rough spheres: the smooth normal rule, then the
// tangential impulse computed from the velocities before the collision.
// beta = -1 gives a zero tangential impulse, and then the same bits as
// collide_pair. Returns the energy lost (normal and tangential parts);
// `impulse` receives the normal part's |J|, as collide_pair's.
inline double collide_rough_pair(double* vi, double* vj, double mi, double mj, Spin si, Spin sj, const double* n,
                                 double e, double beta, double* impulse = nullptr) {
  // g_t = (g - g_n n) - (a_i w_i + a_j w_j) x n
  const double gn = n[0] * (vi[0] - vj[0]) + n[1] * (vi[1] - vj[1]) + n[2] * (vi[2] - vj[2]);
  double s[3], sxn[3], gt[3];
  for (int d = 0; d < 3; ++d) s[d] = si.radius * si.w[d] + sj.radius * sj.w[d];
  detail::cross(s, n, sxn);
  for (int d = 0; d < 3; ++d) gt[d] = (vi[d] - vj[d]) - gn * n[d] - sxn[d];
  const double mu_t = 1.0 / (1.0 / mi + 1.0 / mj + 1.0 / (si.q * mi) + 1.0 / (sj.q * mj));
  double pt[3], nxp[3];
  const double lost_tangential = tangential_impulse(gt, mu_t, beta, pt);
  const double lost = collide_pair(vi, vj, mi, mj, n, e, impulse);
  detail::cross(n, pt, nxp);
  const double ki = 1.0 / (si.q * mi * si.radius), kj = 1.0 / (sj.q * mj * sj.radius);
  for (int d = 0; d < 3; ++d) {
    vi[d] += pt[d] / mi;
    vj[d] -= pt[d] / mj;
    si.w[d] -= ki * nxp[d];
    sj.w[d] -= kj * nxp[d];
  }
  return lost + lost_tangential;
}

// The tangential part of a rough sphere's contact with a flat wall that
// moves only along its normal (the plate, the lid): the pair rule with an
// infinitely heavy partner that does not spin, so 1 / mu_t = (1 + 1/q) / m
// and the wall does no work tangentially. n is the wall's unit normal
// towards the sphere. Changes v and the spin; returns the energy lost.
inline double collide_rough_wall_tangential(double* v, double m, Spin spin, const double* n, double beta) {
  const double vn = n[0] * v[0] + n[1] * v[1] + n[2] * v[2];
  double s[3], sxn[3], gt[3];
  for (int d = 0; d < 3; ++d) s[d] = spin.radius * spin.w[d];
  detail::cross(s, n, sxn);
  for (int d = 0; d < 3; ++d) gt[d] = v[d] - vn * n[d] - sxn[d];
  const double mu_t = 1.0 / (1.0 / m + 1.0 / (spin.q * m));
  double pt[3], nxp[3];
  const double lost = tangential_impulse(gt, mu_t, beta, pt);
  detail::cross(n, pt, nxp);
  const double k = 1.0 / (spin.q * m * spin.radius);
  for (int d = 0; d < 3; ++d) {
    v[d] += pt[d] / m;
    spin.w[d] -= k * nxp[d];
  }
  return lost;
}

// A pair collision in which one sphere rides the plate and is pushed into it
// (held_i: i is, n_z < 0; held_j: j is, n_z > 0). The plate holds it: its
// vertical velocity stays the plate's and the plate takes the vertical part
// of its impulse, while horizontally it recoils with its own mass. Along n
// its inverse mass is then (1 - n_z^2) / m, and with w_i, w_j the two
// inverse masses the impulse P n on i (and -P n on j) is
//   P = -(1 + e) g_n / (w_i + w_j),
// which again reverses g_n and scales it by e. The horizontal momentum is
// conserved; the energy lost is (1 - e^2) g_n^2 / (2 (w_i + w_j)) in the
// plate's frame, and `held_impulse` receives the plate's vertical impulse on
// the held sphere (its work is held_impulse times the plate's velocity).
// Returns the energy lost; `impulse` receives |P|.
inline double collide_pair_held(double* vi, double* vj, double mi, double mj, const double* n, double e,
                                bool held_i, bool held_j, double* impulse, double* held_impulse) {
  const double gn = n[0] * (vi[0] - vj[0]) + n[1] * (vi[1] - vj[1]) + n[2] * (vi[2] - vj[2]);
  const double horizontal = 1.0 - n[2] * n[2];
  const double wi = (held_i ? horizontal : 1.0) / mi;
  const double wj = (held_j ? horizontal : 1.0) / mj;
  const double p = -(1.0 + e) * gn / (wi + wj);
  for (int d = 0; d < 2; ++d) {
    vi[d] += p * n[d] / mi;
    vj[d] -= p * n[d] / mj;
  }
  if (!held_i) vi[2] += p * n[2] / mi;
  if (!held_j) vj[2] -= p * n[2] / mj;
  *impulse = p < 0 ? -p : p;
  *held_impulse = held_i ? -p * n[2] : held_j ? p * n[2] : 0.0;
  return 0.5 * (1.0 - e * e) * gn * gn / (wi + wj);
}

// Energy bookkeeping of one wall contact of a particle of mass m: the work
// done by the wall, J v_wall with J = m (v_z' - v_z), and the energy lost in
// the wall's frame, m (1 - e^2) u^2 / 2 with u = v_z - v_wall. Their
// difference is the change of kinetic energy for the moving-wall rule.
struct WallExchange {
  double work = 0.0;
  double dissipated = 0.0;
};

// The true moving wall: the restitution law in the wall's frame,
//   v_z' - v_w = -e (v_z - v_w).
inline WallExchange collide_moving_wall(double& vz, double m, double v_wall, double e) {
  const double u = vz - v_wall;
  const double vz_new = v_wall - e * u;
  WallExchange x;
  x.work = m * (vz_new - vz) * v_wall;
  x.dissipated = 0.5 * m * (1.0 - e * e) * u * u;
  vz = vz_new;
  return x;
}

// The paper's velocity-kick rule at a fixed plane: v_z' = -e (v_z - v_b(t)).
// When the plate moves down faster than the particle (v_b < v_z < 0) this
// would send the particle back into the plane; then the plate is taken to be
// at rest for this contact, v_z' = -e v_z, and `reversed` is set. The energy
// change is booked as work minus loss so the balance stays exact: the loss is
// m (1 - e^2) u^2 / 2 in the plate's frame (u = v_z - v_b, or v_z when reversed)
// and the work is whatever makes up the rest of the change.
inline WallExchange collide_kick_plane(double& vz, double m, double v_plate, double e, bool& reversed) {
  double u = vz - v_plate;
  double vz_new = -e * u;
  reversed = vz_new <= 0.0;
  if (reversed) {
    u = vz;
    vz_new = -e * vz;
  }
  WallExchange x;
  x.dissipated = 0.5 * m * (1.0 - e * e) * u * u;
  x.work = 0.5 * m * (vz_new * vz_new - vz * vz) + x.dissipated;
  vz = vz_new;
  return x;
}

}  // namespace granmix::rules
