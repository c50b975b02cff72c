// A run's results as an HDF5 file following H5MD 1.1 where it fits.
// docs/file-format.md documents every group, dataset and attribute for users
// (tests/file_format_test.cpp holds it to a written file); in short:
//   /h5md                 H5MD header; modules/units names granmix's units
//   /observables/<name>   time series {step, time, value}: step the events
//                         run so far, time tau; per-species values along
//                         the axis after time
//   /analysis/vacf, /analysis/profiles
//   /particles/all        snapshots: box, id, species, mass, diameter (one
//                         value a particle) and position, velocity,
//                         plate_height, plate_velocity (one row a frame),
//                         angular_velocity with rough spheres
//   /parameters           the resolved config text, the steering log
//   /granmix              completed (written last), version, layout, the
//                         species table, the final counters
// Every numeric dataset carries `unit` (io/units.hpp) and `description`;
// datasets with species axes carry the names as `species`.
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

// The layout this build writes, as the attribute /granmix/layout: 2 has
// units, steps counting events, time-independent particle data and S x S
// pair tables; files without the attribute are layout 1 (docs/file-format.md
// says what the readers do with them).
inline constexpr int kRunFileLayout = 2;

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
  // The value's attributes unit and description, and whether its axis
  // after time runs over the species (for a file without them, an older
  // layout: what this build writes under the same name; unit "" for a name
  // it does not write).
  std::string unit;
  std::string description;
  bool per_species = false;
  // Values per time (the product of shape[1..]).
  std::size_t width() const;
  double at(std::size_t t, std::size_t j = 0) const { return value[t * width() + j]; }
};

// The unit and description this build writes for the observable `name`;
// unit "" for a name it does not write.
struct SeriesQuantity {
  std::string unit;
  std::string description;
  bool per_species = false;
};
SeriesQuantity observable_quantity(std::string_view name);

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
// Whether read_run reads the particle snapshots too (every frame: the
// largest part of a file).
enum class Snapshots { read, skip };
RunOutput read_run(const std::filesystem::path& file, Snapshots snapshots = Snapshots::read);

// What wrote a run's file: /granmix attributes version and layout (1 for a
// file written before the attribute). Throws OutputError for another file
// (an ensemble, any other HDF5 file), naming what it is.
struct FileOrigin {
  std::string version;
  int layout = 1;
};
FileOrigin read_file_origin(const std::filesystem::path& file);

}  // namespace granmix::io
