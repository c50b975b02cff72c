#pragma once

#include <array>
#include <cstddef>

#include "engine.hpp"
#include "granmix/spec.hpp"
#include "model.hpp"

namespace granmix {

// Random non-overlapping positions by random sequential insertion (a lattice
// when the box is too full for it), species in the numbers the fractions
// give, Gaussian velocities with zero total momentum scaled to exactly the
// initial temperature: sum m v^2 = 3 N T0. Throws SpecError when the
// particles do not fit.
InitialState make_initial_state(const Model& model, const RunSpec& run);

// Cells per axis of the hash grid that insertion tests overlaps with: at
// least one largest diameter wide (a sphere's overlaps are then in the 27
// cells around it) and no more than about two per particle (cells of one
// diameter in a dilute box or for small spheres would be (L / sigma)^3,
// 10^10 for ten particles at n = 1e-9).
std::array<int, 3> insertion_grid_counts(const Model& model, std::size_t n);

}  // namespace granmix
