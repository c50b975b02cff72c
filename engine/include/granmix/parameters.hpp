// The values a run may change while it runs (the viewer's steering), in one
// set. They start from the Spec, which itself stays as the run was started;
// the engine's collision rules and the sampler read them from the engine,
// and checkpoints carry them.
#pragma once

#include <string>
#include <vector>

#include "granmix/spec.hpp"

namespace granmix {

struct RunParameters {
  std::vector<double> restitution;        // [a * S + b], pair collisions of the inelastic phase
  std::vector<double> plate_restitution;  // [a], particle-plate contacts
  std::vector<double> tangential_restitution;  // [a * S + b], pair collisions of rough spheres
  double plate_amplitude = 0.0;           // A of z_b = A sin(2 pi f tau)
  double plate_frequency = 0.0;           // f
};

// The parameters a spec starts a run with.
RunParameters initial_parameters(const SystemSpec& sys);

// The particle-plate restitution per species for a pair matrix: the spec's
// base.restitution, or e_aa for each species a when it sets none (the
// paper's choice, "chosen to match the particle-particle CoR").
std::vector<double> plate_restitution(const PlateSpec& base, const std::vector<double>& matrix);

// The spec with the parameters written in: what a restart keeping the steered
// values, or a config written from the running run, starts from.
Spec with_parameters(Spec spec, const RunParameters& parameters);

}  // namespace granmix
