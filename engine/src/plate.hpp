// The vibrating bottom wall, for both plate models, in one place: where its
// surface is, how fast it moves, when a particle next touches it and what the
// contact does. The time to contact comes from motion.hpp and the velocity
// change from collision_rules.hpp; this is the only code that tells the two
// models apart.
//
//  moving:        the true wall z_b(t) = A sin(phase0 + omega (t - t0)),
//                 touched at the exact first contact, the restitution law in
//                 its frame.
//  velocity_kick: the paper's fixed plane at z = 0 handing out v_b(t).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "collision_rules.hpp"
#include "granmix/spec.hpp"
#include "motion.hpp"

namespace granmix {

class Plate {
 public:
  Plate() = default;
  Plate(PlateModel model, const motion::PlateMotion& motion)
      : model_(model), motion_(motion), top_(plate_surface_top(model, motion.amplitude)) {}

  // The amplitudes a run may steer to: room kept below z = 0 for a moving
  // plate built with amplitude A (any amplitude for the fixed kick plane).
  static double max_amplitude(PlateModel model, double amplitude) {
    return model == PlateModel::moving ? std::max(2.0 * amplitude, 0.5) : std::numeric_limits<double>::infinity();
  }
  // The lowest z the plate's surface can reach, for the neighbour grid.
  static double lowest_surface(PlateModel model, double amplitude) {
    return model == PlateModel::moving ? -max_amplitude(model, amplitude) : 0.0;
  }

  PlateModel model() const { return model_; }
  const motion::PlateMotion& motion() const { return motion_; }

  // Height of the surface particles bounce on at time t.
  double surface(double t) const { return moving() ? motion_.height(t) : 0.0; }
  // The plate's velocity, which a contact hands out in either model.
  double velocity(double t) const { return motion_.velocity(t); }
  // The highest the surface ever reaches (kept: every scheduling asks).
  double top() const { return top_; }

  // Next contact, from now, of a sphere of radius `half` at height z with
  // vertical velocity vz under gravity g. The moving plate is searched up to
  // `horizon` and may ask to be asked again (contact = false, finite time).
  motion::PlateContact next_contact(double now, double z, double vz, double g, double half, double horizon) const {
    if (moving()) return motion::plate_contact_time(now, z, vz, g, half, motion_, horizon);
    const double s = motion::fall_time(z, vz, g, half);
    return {s, s != motion::kNever};
  }

  // The normal speed of a contact at time t with vertical velocity vz, as
  // the contact rule sees it: relative to the moving plate, and relative to
  // the kick plane except when the kick would point into it (then the plane
  // is taken to be at rest, see rules::collide_kick_plane).
  double impact_speed(double t, double vz) const {
    const double u = vz - motion_.velocity(t);
    return moving() || u < 0.0 ? std::abs(u) : std::abs(vz);
  }

  // Grains carried by the moving plate (engine.cpp, "Riding the plate"). A
  // grain at rest on the plate stays on it while the plate's downward
  // acceleration is less than g, A omega^2 sin(phase) < g.
  bool holds(double t, double g) const { return moving() && -motion_.acceleration(t) < g; }
  // The first time after `now` at which a grain at rest on the plate leaves
  // it: the plate decelerates through -g, A omega^2 sin(phase) = g with the
  // sine growing (kNever when A omega^2 <= g: it never does).
  double takeoff_after(double now, double g) const {
    const double peak = motion_.max_acceleration();
    if (!moving() || !(peak > g)) return motion::kNever;
    return motion_.next_time_at_phase(now, std::asin(g / peak));
  }
  // The first time after `now` at which the surface passes `level` going up
  // (or down), kNever when it never reaches it.
  double surface_passes(double now, double level, bool up) const {
    const double q = level / motion_.amplitude;
    if (!(std::abs(q) < 1.0)) return motion::kNever;
    const double phase = up ? std::asin(q) : std::numbers::pi - std::asin(q);
    return motion_.next_time_at_phase(now, phase);
  }

  // The contact at time t of a sphere of mass m and radius `half` at height
  // z with vertical velocity vz, restitution e: changes vz (and puts a
  // sphere that round-off left inside the kick plane back onto it).
  // `reversed` tells that the kick plane took itself to be at rest.
  rules::WallExchange collide(double t, double& z, double& vz, double m, double half, double e,
                              bool& reversed) const {
    const double v_plate = motion_.velocity(t);
    reversed = false;
    if (moving()) return rules::collide_moving_wall(vz, m, v_plate, e);
    const rules::WallExchange x = rules::collide_kick_plane(vz, m, v_plate, e, reversed);
    z = std::max(z, half);
    return x;
  }

 private:
  bool moving() const { return model_ == PlateModel::moving; }

  PlateModel model_ = PlateModel::moving;
  motion::PlateMotion motion_;
  double top_ = 0.0;
};

}  // namespace granmix
