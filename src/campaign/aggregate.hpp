// A campaign's run files -> DIR/ensemble.h5 (layout: io/ensemble_writer.hpp):
// per grid point, the mean and standard error over the replicas of every
// observable, of the VACF and of the height profiles.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "campaign/plan.hpp"
#include "io/ensemble_writer.hpp"

namespace granmix::campaign {

// The data of one grid point from its replicas' run files (in replica
// order): observables, VACF, profiles, species. Label, values, seeds, files
// and config are left for the caller. Throws io::OutputError when a file is
// missing or unreadable, or when the runs disagree on their sample times or
// the shapes of their results.
io::EnsemblePoint aggregate_runs(const std::vector<std::filesystem::path>& files);

// Every point of the plan (all its run files must be complete).
io::EnsembleOutput aggregate_plan(const Plan& plan);

// aggregate_plan, written to DIR/ensemble.h5. Returns the path; the
// observables left out at a point ("<label>: <name> (<file> lacks it)") are
// added to `left_out` when given.
std::filesystem::path write_plan_ensemble(const Plan& plan, std::vector<std::string>* left_out = nullptr);

}  // namespace granmix::campaign
