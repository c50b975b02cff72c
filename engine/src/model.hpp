// The engine's resolved view of a Spec: box edges, per-species tables and
// the fixed collision parameters. Built once from the Spec and never changed;
// what a run may steer lives in RunParameters (granmix/parameters.hpp).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "granmix/spec.hpp"
#include "motion.hpp"

namespace granmix {

struct Model {
  std::size_t particles = 0;
  std::size_t species = 0;
  std::array<double, 3> box{};        // Lx, Ly, Lz
  std::array<bool, 3> periodic{};     // z is periodic only for Boundary::periodic
  bool vibrated = false;
  PlateModel plate_model = PlateModel::moving;
  double gravity = 0.0;
  double tc = 0.0;
  double lid_restitution = 1.0;
  double rest_speed = 0.0;  // grains slower than this relative to the plate ride it (0: none do)
  double grid_bottom = 0.0;  // lowest z of the cell grid (below the lowest plate position)
  double max_amplitude = 0.0;  // the plate may not go below grid_bottom
  std::vector<double> mass;          // [species]
  std::vector<double> diameter;      // [species]
  std::vector<double> fraction;      // [species]
  std::vector<double> contact;       // [a * S + b] = (sigma_a + sigma_b) / 2
  // Rough spheres: the particles carry angular velocities when any contact
  // has a tangential restitution other than -1 (or one is steered in).
  bool rough = false;
  std::vector<double> inertia;                   // [species], q of I = q m (sigma/2)^2
  std::vector<double> plate_tangential;          // [species], beta at the plate
  double lid_tangential = -1.0;                  // beta at the lid
  // The viscoelastic restitution: e = e(delta g_n^(1/5)) for every contact.
  bool viscoelastic = false;
  std::vector<double> pair_delta;   // [a * S + b]
  std::vector<double> wall_delta;   // [species], the plate and the lid
  double max_diameter = 0.0;
  double cell_target = 1.0;  // wished cell edge
  std::string queue = "calendar";  // measured faster than "heap" (docs/benchmarks.md)

  static Model from_spec(const Spec& spec);
  double volume() const { return box[0] * box[1] * box[2]; }
  // I_a = q_a m_a (sigma_a / 2)^2.
  double moment_of_inertia(std::size_t a) const {
    const double radius = 0.5 * diameter[a];
    return inertia[a] * mass[a] * radius * radius;
  }
};

}  // namespace granmix
