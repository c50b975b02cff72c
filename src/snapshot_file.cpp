#include "snapshot_file.hpp"

#include <hdf5.h>

#include <string>

#include "io/atomic_file.hpp"
#include "io/config.hpp"
#include "io/h5_writer.hpp"

namespace granmix::cli {
namespace fs = std::filesystem;

namespace {

constexpr const char* kRoot = "/particles/all";

// HDF5 prints its error stack by default; we report our own messages.
class Quiet {
 public:
  Quiet() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~Quiet() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

struct Id {
  hid_t id;
  herr_t (*close)(hid_t);
  ~Id() {
    if (id >= 0) close(id);
  }
};

std::vector<hsize_t> dims_of(hid_t dset) {
  Id space{H5Dget_space(dset), H5Sclose};
  const int rank = H5Sget_simple_extent_ndims(space.id);
  std::vector<hsize_t> d(rank > 0 ? static_cast<std::size_t>(rank) : 0);
  if (rank > 0) H5Sget_simple_extent_dims(space.id, d.data(), nullptr);
  return d;
}

}  // namespace

SnapshotFile::SnapshotFile(const fs::path& file) : path_(file) {
  const std::string where = "cannot read '" + file.string() + "': ";
  if (!fs::exists(file)) throw io::OutputError(where + "no such file");
  // The spec first (its own reader, its own messages).
  const std::string config = io::read_config_text(file);
  try {
    spec_ = io::load_config_string(config, {}, file.string() + ":/parameters/config").spec;
  } catch (const io::ConfigError& e) {
    throw io::OutputError(where + "its config text does not load: " + e.what());
  }
  Quiet quiet;
  file_ = H5Fopen(file.string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file_ < 0) throw io::OutputError(where + "not an HDF5 file");
  try {
    open_contents(where);
  } catch (...) {
    H5Fclose(file_);
    file_ = -1;
    throw;
  }
}

void SnapshotFile::open_contents(const std::string& where) {
  if (H5Lexists(file_, "/particles", H5P_DEFAULT) <= 0 || H5Lexists(file_, kRoot, H5P_DEFAULT) <= 0) {
    throw io::OutputError("'" + path_.string() +
                          "' has no particle snapshots; run it with snapshots, e.g. "
                          "granmix run CONFIG.toml --set run.snapshot_interval=1 -o RUN.h5");
  }
  auto read_doubles = [&](const std::string& name) {
    Id d{H5Dopen2(file_, name.c_str(), H5P_DEFAULT), H5Dclose};
    if (d.id < 0) throw io::OutputError(where + "no dataset " + name);
    const auto dims = dims_of(d.id);
    std::size_t n = 1;
    for (hsize_t x : dims) n *= static_cast<std::size_t>(x);
    std::vector<double> v(n);
    if (n && H5Dread(d.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
      throw io::OutputError(where + "cannot read " + name);
    return v;
  };
  times_ = read_doubles(std::string(kRoot) + "/position/time");
  const auto edges = read_doubles(std::string(kRoot) + "/box/edges");
  if (edges.size() != 3) throw io::OutputError(where + std::string(kRoot) + "/box/edges is not 3 numbers");
  box_ = {edges[0], edges[1], edges[2]};
  {
    Id d{H5Dopen2(file_, (std::string(kRoot) + "/position/value").c_str(), H5P_DEFAULT), H5Dclose};
    if (d.id < 0) throw io::OutputError(where + "no positions");
    const auto dims = dims_of(d.id);
    if (dims.size() != 3 || dims[2] != 3 || dims[0] != times_.size())
      throw io::OutputError(where + "positions have an unexpected shape");
    particles_ = static_cast<std::size_t>(dims[1]);
  }
  periodic_ = spec_.system.boundary == Boundary::vibrated ? std::array<bool, 3>{true, true, false}
                                                          : std::array<bool, 3>{true, true, true};
}

SnapshotFile::~SnapshotFile() {
  if (file_ >= 0) H5Fclose(file_);
}

Snapshot SnapshotFile::read(std::size_t k) const {
  const std::string where = "cannot read '" + path_.string() + "' frame " + std::to_string(k) + ": ";
  if (k >= times_.size()) throw io::OutputError(where + "no such frame");
  Quiet quiet;
  const std::size_t N = particles_;
  // Rows [k] of a dataset shaped [F][N][width] (width 0: [F][N]; -1: [F]).
  auto read_row = [&](const char* name, hid_t type, void* out, int width) {
    const std::string path = std::string(kRoot) + "/" + name + "/value";
    Id d{H5Dopen2(file_, path.c_str(), H5P_DEFAULT), H5Dclose};
    if (d.id < 0) throw io::OutputError(where + "no dataset " + path);
    Id space{H5Dget_space(d.id), H5Sclose};
    std::vector<hsize_t> start{static_cast<hsize_t>(k)}, count{1};
    if (width >= 0) {
      start.push_back(0);
      count.push_back(N);
    }
    if (width > 0) {
      start.push_back(0);
      count.push_back(static_cast<hsize_t>(width));
    }
    if (H5Sget_simple_extent_ndims(space.id) != static_cast<int>(start.size()))
      throw io::OutputError(where + path + " has an unexpected shape");
    if (H5Sselect_hyperslab(space.id, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr) < 0)
      throw io::OutputError(where + "cannot select in " + path);
    Id mem{H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), H5Sclose};
    if (H5Dread(d.id, type, mem.id, space.id, H5P_DEFAULT, out) < 0)
      throw io::OutputError(where + "cannot read " + path);
  };
  Snapshot s;
  s.tau = times_[k];
  s.phase = s.tau < 0.0 ? Phase::relaxation : Phase::inelastic;
  s.box = box_;
  s.position.resize(3 * N);
  s.velocity.resize(3 * N);
  s.species.resize(N);
  read_row("position", H5T_NATIVE_DOUBLE, s.position.data(), 3);
  read_row("velocity", H5T_NATIVE_DOUBLE, s.velocity.data(), 3);
  read_row("species", H5T_NATIVE_UINT8, s.species.data(), 0);
  read_row("plate_height", H5T_NATIVE_DOUBLE, &s.plate_height, -1);
  read_row("plate_velocity", H5T_NATIVE_DOUBLE, &s.plate_velocity, -1);
  return s;
}

}  // namespace granmix::cli
