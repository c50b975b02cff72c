// Small helpers shared by the engine tests.
#pragma once

#include <cstdint>
#include <cstring>

#include "granmix/simulation.hpp"
#include "granmix/spec.hpp"

namespace granmix::test {

// One species of unit spheres in a fully periodic box.
inline Spec periodic_gas(std::size_t particles, double density, double restitution, std::uint64_t seed) {
  Spec spec = default_binary_spec();
  spec.system.particles = particles;
  spec.system.number_density = density;
  spec.system.boundary = Boundary::periodic;
  spec.system.species = {SpeciesSpec{"A", 1.0, 1.0, 1.0}};
  spec.system.restitution = {restitution};
  spec.system.base.restitution.clear();
  spec.run.seed = seed;
  spec.run.relax_time = 0.0;
  spec.run.time = 10.0;
  spec.run.sample_interval = 1.0;
  spec.run.vacf_waiting_times.clear();
  return spec;
}

// The paper's vibrated binary mixture, small.
inline Spec vibrated_binary(std::size_t particles, double restitution, std::uint64_t seed) {
  Spec spec = default_binary_spec();
  spec.system.particles = particles;
  spec.system.restitution = restitution_from_like({restitution, restitution});
  spec.system.base.restitution.clear();
  spec.run.seed = seed;
  spec.run.relax_time = 5.0;
  spec.run.time = 50.0;
  spec.run.sample_interval = 1.0;
  spec.run.vacf_waiting_times = {10.0};
  return spec;
}

// The energy books of a run: (E + U)(end) - (E + U)(start) - (injected -
// dissipated), relative to E(start), with E the kinetic energy (rotation
// included for rough spheres) and U the potential energy under gravity.
inline double balance_residual(const Simulation& sim) {
  const Sample& first = sim.samples().front();
  const Sample& last = sim.samples().back();
  const double change = last.total_energy_of_motion() + last.potential_energy - first.total_energy_of_motion() -
                        first.potential_energy;
  const double books = (last.counters.energy_injected - first.counters.energy_injected) -
                       (last.counters.energy_dissipated - first.counters.energy_dissipated);
  return (change - books) / first.total_energy_of_motion();
}

// FNV-1a over the bytes of every position and velocity: a fingerprint of the
// trajectory that changes with any bit.
inline std::uint64_t state_hash(const Snapshot& s) {
  std::uint64_t h = 1469598103934665603ULL;
  auto mix = [&](const std::vector<double>& values) {
    for (double x : values) {
      std::uint64_t bits;
      std::memcpy(&bits, &x, sizeof bits);
      for (int b = 0; b < 8; ++b) {
        h ^= (bits >> (8 * b)) & 0xff;
        h *= 1099511628211ULL;
      }
    }
  };
  mix(s.position);
  mix(s.velocity);
  return h;
}

}  // namespace granmix::test
