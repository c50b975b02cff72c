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
