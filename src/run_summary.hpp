// The summary of a run that `granmix run` prints at its end and `granmix info`
// prints again from the run's file.
#pragma once

#include <string>

#include "io/h5_writer.hpp"

namespace granmix::cli {

// The summary of `out` on stdout; `path` is the file it names as the output.
void print_run_summary(const io::RunOutput& out, const std::string& path);

// The Sonine a2 that kinetic theory gives for the velocity distribution of
// `spec`'s run, NaN where none applies: 0 for an elastic gas in a periodic
// box (equilibrium: a Maxwellian), and for one species of smooth spheres
// with a constant restitution e < 1 in a periodic box the homogeneous
// cooling state's a2(e) of van Noije & Ernst, Granular Matter 1, 57 (1998)
// (theory::sonine_a2). A mixture's inelastic a2 (Garzo & Dufty 1999) is not
// computed; a vibrated box is driven, not cooling.
double theory_sonine_a2(const Spec& spec);

}  // namespace granmix::cli
