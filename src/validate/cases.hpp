// The reference cases of `granmix validate`: each runs the real engine
// (granmix::Simulation) on a state where kinetic theory makes a prediction
// (granmix::theory) and returns table rows comparing the two. The physics,
// the sources and the reasoning behind every tolerance are in the comments
// of cases.cpp and in docs/validation.md.
//
//   1  elastic one-species gas, phi = 0.01, 0.2, 0.4: Enskog collision
//      frequency and collision-virial pressure vs Carnahan-Starling;
//      Maxwell-Boltzmann distribution at phi = 0.4 (lattice start, melted);
//      energy conservation.
//   2  elastic binary mixture m_B/m_A = 0.1, relaxing from an inelastically
//      prepared non-equipartitioned state: T_A/T_B = 1 and a Maxwell-Boltzmann
//      distribution with variance T/m_a for each species.
//   3  self-diffusion in the dilute elastic gas (phi = 0.01): initial decay
//      rate of the VACF and its Green-Kubo integral vs Chapman-Enskog.
//   4  homogeneous cooling state (HCS), one species, e = 0.9 and 0.8:
//      Enskog cooling rate with the Sonine correction, Haff's law, homogeneity.
//   5  HCS of the binary mixture m_B/m_A = 0.1, e = 0.8 ... 0.95: T_A/T_B vs
//      Garzo & Dufty (1999); the vibrated system's ratio beside it.
//   6  the vibrated system: energy balance, fitted T(z) decay.
//   7  rough spheres: T_rot/T_tr and the cooling rate of the HCS vs the
//      Maxwellian theory (Huthmann & Zippelius 1997; Luding et al. 1998) at
//      (e, beta) = (0.9, 0), (0.9, 0.5), (0.9, 1), (0.7, 0), (0.7, 1), with the
//      velocity cumulants; the elastic perfectly rough gas's equipartition.
//   8  viscoelastic cooling, T ~ tau^(-5/3) (Schwager & Poeschel 1998), beside
//      Haff's tau^-2 for constant e: late-time exponent and T(tau_end).
//   9  the shape of the velocity distribution (the sampler's Sonine a2 and
//      kurtosis): the elastic gas's Maxwellian, and the HCS at e = 0.5 vs
//      van Noije & Ernst (1998).
//  10  a binary rough mixture's HCS, beta = 0 and 1: T_1/T_2 and T_rot,i/T_i
//      vs the Maxwellian theory of Santos, Kremer & Garzo (2010).
//  11  self-diffusion from the mean-square displacement (Einstein) in the
//      dilute elastic gas, against case 3's Chapman-Enskog value.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "validate/report.hpp"

namespace granmix::validation {

struct Options {
  bool quick = false;
  std::uint64_t seed = 1;
  int jobs = 2;                // simulations run in parallel (each single-threaded)
  bool progress = true;        // one line per finished simulation on stderr
  std::vector<int> cases;      // empty: all
};

// Runs the selected cases and returns their rows in case order. Deterministic
// for given options (seed, quick): the number of jobs does not change a digit.
Table run_validation(const Options& options);

// The seed of replica/run `k` of case `c` from the base seed (fixed mapping,
// documented so every number in the docs can be reproduced).
std::uint64_t case_seed(std::uint64_t base, int c, int k);

// Runs independent tasks on `jobs` threads, in the order given (put the
// longest first). Exceptions are rethrown (the first one) after all finish.
void run_parallel(std::vector<std::function<void()>>& tasks, int jobs);

}  // namespace granmix::validation
