// A run's results as an HDF5 file following H5MD 1.1 where it fits.
//
// Layout (S species, n samples, W waiting times, K lags, B bins, F frames):
//   /h5md                      attr version = [1, 1]
//     creator                  attrs name = "granmix", version
//     author                   attr name ($USER or "unknown")
//   /observables/<name>/{step [n] int64, time [n] double (tau), value [n](...)}
//     kinetic_energy [n][S], kinetic_energy_total [n], temperature [n][S],
//     mean_square_velocity [n][S], temperature_ratio [n], momentum [n][3],
//     cooling_rate [n], enskog_cooling_rate [n], energy_injected [n],
//     energy_dissipated [n], pair_energy_dissipated [n], virial [n],
//     potential_energy [n], plate_height [n], plate_velocity [n], and the
//     cumulative counts (uint64) collisions [n], collisions_by_pair [n][S*S]
//     (row-major a*S+b), plate_contacts, lid_contacts, tc_activations,
//     tc_wall_activations (the plate and lid part of tc_activations),
//     kick_reversals, cell_crossings, events, stale_events [n]; with rough
//     spheres also rotational_energy [n][S], rotational_energy_total [n],
//     rotational_temperature [n][S] (T_rot,a = I_a <w^2>_a / 3) and
//     rotational_temperature_ratio [n][S] (T_rot,a / T_a).
//     step is the sample index; every element's step and time are hard links
//     to the same two datasets.
//   /analysis/vacf/{waiting_times [W], lag [K], raw [W][K][S],
//     normalized [W][K][S], origins [W], paper_form [W][K][S] when computed}
//   /analysis/profiles/{z [B], density [B][S], temperature [B][S],
//     temperature_total [B]}; attrs bin_width, samples, fit_T0, fit_lambda,
//     fit_lambda_stderr (from fit_lambda_blocks time blocks), fit_lambda_blocks
//   /particles/all (only with snapshots)
//     box                      attrs dimension = 3, boundary = ["periodic",
//                              "periodic", "none"] (vibrated) or all
//                              "periodic"; dataset edges [3] = Lx, Ly, Lz
//     position, velocity       {step [F], time [F], value [F][N][3]}
//     angular_velocity         {step [F], time [F], value [F][N][3]}, rough spheres only
//     species                  {step [F], time [F], value [F][N] uint8}
//     plate_height, plate_velocity  {step [F], time [F], value [F]}
//   /parameters                attr config = the resolved TOML text
//     parameter_log/{tau [m], text [m]}   only when the run was steered
//   /granmix                   attrs completed (1 when the run finished),
//                              version, boundary, box [3], particles, seed,
//                              wall_seconds, collisions_per_second; datasets
//                              species_names [S], masses [S], diameters [S],
//                              fractions [S], restitution [S][S], inertia [S],
//                              tangential_restitution [S][S]; attr
//                              restitution_model ("constant", "viscoelastic")
//     counters                 final counts as attributes, dataset
//                              pair_collisions_by_species [S][S]
//
// The file is written under a temporary name and renamed when complete
// (atomic_file.hpp), and `completed` is the last thing written.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "granmix/observables.hpp"
#include "granmix/simulation.hpp"
#include "granmix/spec.hpp"
#include "io/atomic_file.hpp"

namespace granmix::io {

// Everything a run writes.
struct RunOutput {
  std::string config_text;  // Config::resolved_toml
  Spec spec;
  std::vector<Sample> samples;
  VacfResult vacf;
  HeightProfiles profiles;
  std::vector<Snapshot> snapshots;  // Simulation::stored_snapshots()
  std::vector<Simulation::ParameterChange> parameter_log;
  std::array<double, 3> box{};  // Lx, Ly, Lz
  Counters counters;            // final, Simulation::counters()
  double wall_seconds = 0.0;
  double collisions_per_second = 0.0;
  // false: an interrupted run saved as far as it got (attribute completed = 0).
  bool completed = true;
};

// Everything write_run writes, taken from `sim`: the spec with the values
// in force (steered ones included), `config_text` the resolved TOML
// (Config::resolved_toml), `wall_seconds` the time spent simulating
// (collisions/s follows from it, 0 when no time was measured); completed
// when the run is finished.
RunOutput make_run_output(const Simulation& sim, std::string config_text, double wall_seconds);

// Writes `r` to `out` (temporary file, then rename). Throws OutputError when
// the file cannot be written or `r` is inconsistent (a per-species vector of
// the wrong length, ...); then nothing is left at `out` (an existing file
// there is left as it was).
void write_run(const std::filesystem::path& out, const RunOutput& r);

// ---- Readers (tests, later tools). All throw OutputError. -----------------

// One /observables element; value converted to double, row-major, with
// shape = the value dataset's dimensions (shape[0] == time.size()).
struct Series {
  std::vector<std::int64_t> step;
  std::vector<double> time;
  std::vector<double> value;
  std::vector<std::size_t> shape;
  // Values per time (the product of shape[1..]).
  std::size_t width() const;
  double at(std::size_t t, std::size_t j = 0) const { return value[t * width() + j]; }
};

std::vector<std::string> list_series(const std::filesystem::path& file);
Series read_series(const std::filesystem::path& file, std::string_view name);
std::string read_config_text(const std::filesystem::path& file);
VacfResult read_vacf(const std::filesystem::path& file);
HeightProfiles read_profiles(const std::filesystem::path& file);
// True when /granmix has completed = 1.
bool is_complete(const std::filesystem::path& file);
// The spec of a run file, from its config text (read_config_text, or
// `config_text` already read from `file`). Throws OutputError naming the file
// when the text does not load.
Spec read_run_spec(const std::filesystem::path& file);
Spec spec_of_run_config(const std::string& config_text, const std::filesystem::path& file);
// Everything write_run wrote; the spec is re-read from the config text.
RunOutput read_run(const std::filesystem::path& file);

}  // namespace granmix::io
