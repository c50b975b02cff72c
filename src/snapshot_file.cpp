#include "snapshot_file.hpp"

#include <hdf5.h>

#include <cmath>
#include <sstream>
#include <string>

#include "io/atomic_file.hpp"
#include "io/h5_support.hpp"
#include "io/h5_writer.hpp"

namespace granmix::cli {
namespace fs = std::filesystem;
namespace h5 = io::h5;

namespace {
constexpr const char* kRoot = "/particles/all";
}  // namespace

SnapshotFile::SnapshotFile(const fs::path& file) : path_(file) {
  const std::string where = "cannot read '" + file.string() + "': ";
  if (!fs::exists(file)) throw io::OutputError(where + "no such file");
  spec_ = io::read_run_spec(file);  // the spec first (its own reader, its own messages)
  h5::Scope scope(where);
  h5::Handle opened = h5::open_for_reading(file);
  open_contents(opened);  // on a throw, `opened` closes the file
  file_ = opened.release();  // closed in the destructor
}

void SnapshotFile::open_contents(long long file) {
  if (!h5::exists(file, kRoot)) {
    throw io::OutputError("'" + path_.string() +
                          "' has no particle snapshots; run it with snapshots, e.g. "
                          "granmix run CONFIG.toml --set run.snapshot_interval=1 -o RUN.h5");
  }
  const std::string root = kRoot;
  times_ = h5::read_dataset<double>(file, root + "/position/time");
  for (std::size_t k = 1; k < times_.size(); ++k)
    if (!(times_[k] > times_[k - 1]))
      throw io::OutputError("cannot read '" + path_.string() + "': frame " + std::to_string(k) + " is not later than frame " +
                        std::to_string(k - 1) + " (tau " + shortest_text(times_[k]) + " after " +
                        shortest_text(times_[k - 1]) + "): the file is damaged");
  steps_ = h5::read_dataset<std::int64_t>(file, root + "/position/step");
  if (steps_.size() != times_.size()) h5::fail(root + "/position/step and time differ in length");
  const auto edges = h5::read_dataset<double>(file, root + "/box/edges");
  if (edges.size() != 3) h5::fail(root + "/box/edges is not 3 numbers");
  box_ = {edges[0], edges[1], edges[2]};
  {
    h5::Handle d(h5::check(H5Dopen2(file, (root + "/position/value").c_str(), H5P_DEFAULT), "no positions"),
                 H5Dclose);
    h5::Handle space(h5::check(H5Dget_space(d), "cannot read positions"), H5Sclose);
    hsize_t dims[3] = {0, 0, 0};
    if (H5Sget_simple_extent_ndims(space) != 3) h5::fail("positions have an unexpected shape");
    H5Sget_simple_extent_dims(space, dims, nullptr);
    if (dims[2] != 3 || dims[0] != times_.size()) h5::fail("positions have an unexpected shape");
    particles_ = static_cast<std::size_t>(dims[1]);
  }
  // Layout 2 (docs/file-format.md): each particle's species once, a
  // dataset; layout 1: a row of them each frame, a time-dependent element.
  if (h5::is_dataset(file, root + "/species")) {
    std::vector<std::size_t> shape;
    species_ = h5::read_dataset<std::uint8_t>(file, root + "/species", &shape);
    if (species_.size() != particles_) h5::fail("species has " + std::to_string(species_.size()) + " values for " +
                                                std::to_string(particles_) + " particles");
    species_per_frame_ = false;
  }
  rough_ = h5::exists(file, root + "/angular_velocity");
  periodic_ = spec_.system.boundary == Boundary::vibrated ? std::array<bool, 3>{true, true, false}
                                                          : std::array<bool, 3>{true, true, true};
}

SnapshotFile::~SnapshotFile() {
  if (file_ >= 0) H5Fclose(file_);
}

Snapshot SnapshotFile::read(std::size_t k) const {
  const std::string where = "cannot read '" + path_.string() + "' frame " + std::to_string(k) + ": ";
  if (k >= times_.size()) throw io::OutputError(where + "no such frame");
  h5::Scope scope(where);
  const std::size_t N = particles_;
  // Rows [k] of a dataset shaped [F][N][width] (width 0: [F][N]; -1: [F]).
  auto read_row = [&](const char* name, hid_t type, void* out, int width) {
    const std::string path = std::string(kRoot) + "/" + name + "/value";
    h5::Handle d(h5::check(H5Dopen2(file_, path.c_str(), H5P_DEFAULT), "no dataset " + path), H5Dclose);
    h5::Handle space(h5::check(H5Dget_space(d), "cannot read " + path), H5Sclose);
    std::vector<hsize_t> start{static_cast<hsize_t>(k)}, count{1};
    if (width >= 0) {
      start.push_back(0);
      count.push_back(N);
    }
    if (width > 0) {
      start.push_back(0);
      count.push_back(static_cast<hsize_t>(width));
    }
    if (H5Sget_simple_extent_ndims(space) != static_cast<int>(start.size())) h5::fail(path + " has an unexpected shape");
    h5::check_status(H5Sselect_hyperslab(space, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
                     "cannot select in " + path);
    h5::Handle mem(h5::check(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr),
                             "cannot create dataspace"),
                   H5Sclose);
    h5::check_status(H5Dread(d, type, mem, space, H5P_DEFAULT, out), "cannot read " + path);
  };
  Snapshot s;
  s.tau = times_[k];
  s.phase = s.tau < 0.0 ? Phase::relaxation : Phase::inelastic;
  s.box = box_;
  s.position.resize(3 * N);
  s.velocity.resize(3 * N);
  s.species.resize(N);
  try {  // a missing or misshapen dataset is a damaged input (exit status 2), not a failure
    read_row("position", H5T_NATIVE_DOUBLE, s.position.data(), 3);
    read_row("velocity", H5T_NATIVE_DOUBLE, s.velocity.data(), 3);
    if (species_per_frame_)
      read_row("species", H5T_NATIVE_UINT8, s.species.data(), 0);
    else
      s.species = species_;
    read_row("plate_height", H5T_NATIVE_DOUBLE, &s.plate_height, -1);
    read_row("plate_velocity", H5T_NATIVE_DOUBLE, &s.plate_velocity, -1);
    if (rough_) {
      s.angular_velocity.resize(3 * N);
      read_row("angular_velocity", H5T_NATIVE_DOUBLE, s.angular_velocity.data(), 3);
    }
  } catch (const io::OutputError& e) {
    throw BadSnapshot(e.what());
  }
  check_contents(s, k);
  return s;
}

// Positions are stored inside the box (periodic axes wrapped); along a
// walled z the plate may be below 0. Round-off aside, anything else is damage.
bool SnapshotFile::inside_box(double x, int axis) const {
  const double edge = box_[static_cast<std::size_t>(axis)], slack = 1e-6 * edge;
  const double lowest = periodic_[static_cast<std::size_t>(axis)] ? -slack : -0.5 * edge;
  return x >= lowest && x <= edge + slack;
}

// Scenes and exports guard their lookups, so such a frame would be drawn
// with made-up colours or sizes; it is refused instead, naming the particle.
void SnapshotFile::check_contents(const Snapshot& s, std::size_t k) const {
  const std::string where = "frame " + std::to_string(k) + " of " + path_.string() + ": ";
  const std::size_t species = spec_.system.species.size();
  for (std::size_t i = 0; i < s.species.size(); ++i) {
    if (s.species[i] >= species) {
      std::ostringstream msg;
      msg << where << "particle " << i << " has species " << int{s.species[i]} << ", but the run has " << species
          << " (0 .. " << species - 1 << "): the file is damaged";
      throw BadSnapshot(msg.str());
    }
    for (int d = 0; d < 3; ++d) {
      if (!std::isfinite(s.position[3 * i + d]) || !std::isfinite(s.velocity[3 * i + d]) ||
          (!s.angular_velocity.empty() && !std::isfinite(s.angular_velocity[3 * i + d])))
        throw BadSnapshot(where + "particle " + std::to_string(i) +
                          " has a position or velocity that is not a finite number: the file is damaged");
      if (!inside_box(s.position[3 * i + d], d))
        throw BadSnapshot(where + "particle " + std::to_string(i) + " is outside the box (coordinate " +
                          std::to_string(d) + " = " + shortest_text(s.position[3 * i + d]) + ", edge " +
                          shortest_text(box_[static_cast<std::size_t>(d)]) + "): the file is damaged");
    }
  }
  if (!std::isfinite(s.tau) || !std::isfinite(s.plate_height) || !std::isfinite(s.plate_velocity))
    throw BadSnapshot(where + "its time or plate state is not a finite number: the file is damaged");
}

}  // namespace granmix::cli
