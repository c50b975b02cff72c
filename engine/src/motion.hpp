// Motion between events: free flight, with optional uniform gravity along -z.
// Every function returns a time *from now* (>= 0) or kNever. Collision rules
// live in collision_rules.hpp; nothing here changes a velocity.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace granmix::motion {

inline constexpr double kNever = std::numeric_limits<double>::infinity();

// Free flight for a time dt from position r and velocity v under uniform
// gravity g >= 0 along -z (g = 0: a straight line). Every place that moves a
// particle between events uses this, so all agree bit for bit. kGravity =
// false leaves out the gravity terms, which changes no bit (they add exact
// zeros) and spares the pair scan two multiplications.
inline double height_after(double z, double vz, double g, double dt) { return z + (vz - 0.5 * g * dt) * dt; }
inline double vertical_velocity_after(double vz, double g, double dt) { return vz - g * dt; }

template <bool kGravity = true>
inline void free_flight(const double* r, const double* v, double g, double dt, double* r_out, double* v_out) {
  r_out[0] = r[0] + v[0] * dt;
  r_out[1] = r[1] + v[1] * dt;
  v_out[0] = v[0];
  v_out[1] = v[1];
  if constexpr (kGravity) {
    r_out[2] = height_after(r[2], v[2], g, dt);
    v_out[2] = vertical_velocity_after(v[2], g, dt);
  } else {
    r_out[2] = r[2] + v[2] * dt;
    v_out[2] = v[2];
  }
}

// First contact of two spheres at relative position dr = r_j - r_i and relative
// velocity dv = v_j - v_i (both at the same time), contact distance sigma.
// Gravity acts on both alike, so the relative motion is a straight line.
// Approaching spheres that already touch or overlap by round-off collide now.
// The root is taken in the form c / (-b + sqrt(b^2 - a c)), which does not
// cancel catastrophically for grazing contacts.
//
// Written without branches: whether a neighbour approaches is a coin toss
// the processor cannot predict, and a mispredicted branch costs more than
// the root. The root is computed always (from a clamped discriminant; a
// meaningless value where it is not used) and the answer selected, so the
// result is bit for bit that of the branching form.
inline double pair_contact_time(const double* dr, const double* dv, double sigma) {
  const double b = dr[0] * dv[0] + dr[1] * dv[1] + dr[2] * dv[2];
  const double c = dr[0] * dr[0] + dr[1] * dr[1] + dr[2] * dr[2] - sigma * sigma;
  const double a = dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2];
  const double disc = b * b - a * c;
  const double root = c / (-b + std::sqrt(std::max(disc, 0.0)));
  double t = disc > 0.0 ? root : kNever;  // misses
  t = c <= 0.0 ? 0.0 : t;                 // touching or overlapping by round-off: now
  return b >= 0.0 ? kNever : t;           // separating
}

// Under gravity g > 0: the first time z reaches `hi` going up (kNever if
// the apex stays below), and the time it comes down to `lo`.
inline double ballistic_up_time(double z, double vz, double g, double hi) {
  if (vz <= 0.0) return kNever;
  const double disc = vz * vz - 2.0 * g * (hi - z);
  if (disc < 0.0) return kNever;
  // smaller root of (g/2) s^2 - vz s + (hi - z) = 0, in the stable form
  return std::max(0.0, 2.0 * (hi - z) / (vz + std::sqrt(disc)));
}
inline double ballistic_down_time(double z, double vz, double g, double lo) {
  const double disc = vz * vz + 2.0 * g * std::max(z - lo, 0.0);
  return std::max(0.0, (vz + std::sqrt(disc)) / g);
}

// The first time from now at which the height z reaches `hi` going up, and
// the time it comes down to `lo`, under gravity g >= 0 (g = 0: straight
// flight at vz; kNever when the level is never reached).
inline double rise_time(double z, double vz, double g, double hi) {
  if (g > 0.0) return ballistic_up_time(z, vz, g, hi);
  return vz > 0.0 ? std::max(0.0, (hi - z) / vz) : kNever;
}
inline double fall_time(double z, double vz, double g, double lo) {
  if (g > 0.0) return ballistic_down_time(z, vz, g, lo);
  return vz < 0.0 ? std::max(0.0, (lo - z) / vz) : kNever;
}

// The plate z_b(t) = A sin(phase0 + omega (t - t0)), its velocity and a bound
// on its acceleration. With A = 0 it is a plane at rest at z = 0.
struct PlateMotion {
  double amplitude = 0.0;
  double omega = 0.0;
  double t0 = 0.0;      // absolute time at which phase = phase0
  double phase0 = 0.0;
  double phase(double t) const { return phase0 + omega * (t - t0); }
  double height(double t) const { return amplitude * std::sin(phase0 + omega * (t - t0)); }
  double velocity(double t) const { return amplitude * omega * std::cos(phase0 + omega * (t - t0)); }
  double acceleration(double t) const { return -max_acceleration() * std::sin(phase(t)); }
  // height(t) and velocity(t) from one phase (the compiler makes one sincos of it)
  void height_and_velocity(double t, double& h, double& v) const {
    const double phi = phase0 + omega * (t - t0);
    h = amplitude * std::sin(phi);
    v = amplitude * omega * std::cos(phi);
  }
  double max_acceleration() const { return amplitude * omega * omega; }
  // The first time after `now` at which the phase equals `target` modulo
  // 2 pi (kNever for a plate that does not move).
  double next_time_at_phase(double now, double target) const {
    if (!(omega > 0.0) || !(amplitude > 0.0)) return kNever;
    constexpr double kTwoPi = 2.0 * std::numbers::pi;
    double cycles = std::ceil((phase(now) - target) / kTwoPi);
    double t = t0 + (target + kTwoPi * cycles - phase0) / omega;
    if (!(t > now)) {
      cycles += 1.0;
      t = t0 + (target + kTwoPi * cycles - phase0) / omega;
    }
    return t;
  }
};

// Result of the plate contact search.
struct PlateContact {
  double time = kNever;  // from now
  bool contact = false;  // false with a finite time: no contact before `time`; look again then
};

// The first step of the plate search for a sphere that leaves the plate at
// exactly its velocity. With h(0) = h'(0) = 0 the gap is h(s) = h''(0) s^2/2 + h'''(0) s^3/6 + R,
// |R| <= K s^4 / 24 with K = A omega^4 (the third and fourth derivatives of
// the free flight vanish), so h > 0 wherever h''/2 + h''' s/6 - K s^2/24 > 0:
// between 0 and that quadratic's positive root s_r when h''(0) >= 0 (an h''
// below zero by round-off is taken as zero). Half of s_r is the step; 0
// when there is none (the plate accelerating into the sphere: the search's
// own steps then find that contact at once).
inline double departure_step(double now, double gravity, const PlateMotion& plate) {
  const double bound = gravity + plate.max_acceleration();
  double h2 = -gravity - plate.acceleration(now);
  if (h2 < -1e-12 * bound) return 0.0;
  h2 = std::max(h2, 0.0);
  const double h3 = plate.omega * plate.max_acceleration() * std::cos(plate.phase(now));
  const double a = plate.omega * plate.omega * plate.max_acceleration() / 24.0, b = h3 / 6.0, c = 0.5 * h2;
  if (!(a > 0.0)) return 0.0;
  const double root = (b + std::sqrt(b * b + 4.0 * a * c)) / (2.0 * a);
  return root > 0.0 ? 0.5 * root : 0.0;
}

// First contact of a sphere's bottom with the moving plate, searched up to
// `horizon` (from now). The gap h(s) = z(s) - sigma/2 - z_b(s) obeys
// |h''| <= g + A omega^2 = M, so h(s + d) >= h + h' d - M d^2 / 2: stepping to
// the first zero of that lower bound can never jump over a contact
// (conservative advancement). Near a contact the steps shrink like Newton's;
// a contact is a gap below `tolerance` while approaching. A grazing
// trajectory could take many steps: after `max_steps` the search stops and
// asks to be called again at the time reached, so nothing is ever missed.
//
// A sphere that leaves the plate at exactly the plate's velocity (a takeoff,
// or a completely inelastic contact where the plate falls away faster than
// gravity) starts at a double root of the gap, where that bound gives no
// step: departure_step() takes the first one.

inline PlateContact plate_contact_time(double now, double z, double vz, double gravity, double half_sigma,
                                       const PlateMotion& plate, double horizon,
                                       double tolerance = 1e-11, int max_steps = 64) {
  const double bound = gravity + plate.max_acceleration();
  double s = 0.0;
  for (int step = 0; step < max_steps; ++step) {
    const double t = now + s;
    // The height as the polynomial z + vz s - g s^2 / 2: height_after's
    // factored form rounds differently in the last bit, which would move
    // the contact times and every pinned trajectory under gravity.
    const double h = z + vz * s - 0.5 * gravity * s * s - half_sigma - plate.height(t);
    const double rate = vertical_velocity_after(vz, gravity, s) - plate.velocity(t);
    if (h <= tolerance && rate < 0.0) return {s, true};
    if (step == 0 && rate == 0.0 && h <= tolerance) {
      s = departure_step(now, gravity, plate);
      if (s > horizon) return {kNever, false};
      if (s > 0.0) continue;
    }
    const double gap = std::max(h, 0.0);
    double advance;
    if (bound > 0.0) {
      advance = (rate + std::sqrt(rate * rate + 2.0 * bound * gap)) / bound;
    } else {
      advance = rate < 0.0 ? gap / -rate : kNever;  // plate at rest, no gravity
    }
    // Separating at zero gap: step by the time the lower bound needs to dip
    // back to zero, which is 2 h'/M > 0.
    if (!(advance > 0.0)) advance = std::max(1e-15, 1e-12 * (1.0 + s));
    s += advance;
    if (s > horizon) return {kNever, false};
  }
  return {s, false};
}

// First contact of two spheres whose relative motion is a straight line
// horizontally, dr + dv s, but not vertically (one of them rides the plate):
// vertical(s, dz, dvz) gives their relative height and vertical velocity at
// s from now, and `bound` bounds the relative vertical acceleration. The
// distance d(s) = |dr(s)| - sigma then obeys
//   d(s + t) >= d(s) + d'(s) t - bound t^2 / 2:
// |dr| is convex along the straight line dr + dr' t, so it lies above its
// tangent, and the curved vertical part strays from that line by at most
// bound t^2 / 2. The same conservative advancement as the plate's, on d,
// with the same recheck after max_steps.
template <class Vertical>
PlateContact curved_pair_contact_time(const double* dr, const double* dv, double sigma, double bound, double horizon,
                                      Vertical vertical, double tolerance = 1e-11, int max_steps = 64) {
  double s = 0.0;
  for (int step = 0; step < max_steps; ++step) {
    double dz = 0.0, dvz = 0.0;
    vertical(s, dz, dvz);
    const double x = dr[0] + dv[0] * s, y = dr[1] + dv[1] * s;
    const double dist2 = x * x + y * y + dz * dz;
    const double dist = std::sqrt(dist2);
    const double gap = (dist2 - sigma * sigma) / (dist + sigma);
    const double rate = (x * dv[0] + y * dv[1] + dz * dvz) / dist;
    if (gap <= tolerance && rate < 0.0) return {s, true};
    const double clearance = std::max(gap, 0.0);
    double advance = (rate + std::sqrt(rate * rate + 2.0 * bound * clearance)) / bound;
    if (!(advance > 0.0)) advance = std::max(1e-15, 1e-12 * (1.0 + s));
    s += advance;
    if (s > horizon) return {kNever, false};
  }
  return {s, false};
}

}  // namespace granmix::motion
