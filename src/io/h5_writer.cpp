// HDF5 (H5MD 1.1) output of a run, and readers. See h5_writer.hpp.
// Uses the HDF5 C API: small, explicit, and with no exceptions of its own.
#include "io/h5_writer.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <numeric>
#include <type_traits>

#include "io/config.hpp"

#ifndef GRANMIX_VERSION
#define GRANMIX_VERSION "0.1.0"
#endif

namespace granmix::io {

namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------------------
// Error handling: HDF5 calls return negative ids/status on failure and push
// onto an error stack; we turn that into an OutputError with the innermost
// description, and keep HDF5 from printing the stack itself.

herr_t innermost(unsigned n, const H5E_error2_t* e, void* out) {
  if (n == 0 && e && e->desc) *static_cast<std::string*>(out) = e->desc;
  return 0;
}

std::string h5_error_text() {
  std::string s;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, innermost, &s);
  H5Eclear2(H5E_DEFAULT);
  return s;
}

class QuietErrors {
 public:
  QuietErrors() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// Context for messages: the file being written or read.
thread_local std::string g_context;

[[noreturn]] void fail(const std::string& what) {
  std::string detail = h5_error_text();
  std::string msg = g_context + what;
  if (!detail.empty()) msg += " (HDF5: " + detail + ")";
  throw OutputError(msg);
}

hid_t check(hid_t id, const std::string& what) {
  if (id < 0) fail(what);
  return id;
}

void check_status(herr_t s, const std::string& what) {
  if (s < 0) fail(what);
}

// Owns one HDF5 identifier.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer c) : id_(id), close_(c) {}
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      close_ = o.close_;
      o.id_ = -1;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }
  hid_t get() const { return id_; }
  operator hid_t() const { return id_; }
  void reset() {
    if (id_ >= 0 && close_) close_(id_);
    id_ = -1;
  }
  // Close now and report failure (the file: data is flushed here).
  void close(const std::string& what) {
    if (id_ < 0) return;
    const herr_t s = close_(id_);
    id_ = -1;
    check_status(s, what);
  }

 private:
  hid_t id_ = -1;
  Closer close_ = nullptr;
};

Handle group_create(hid_t loc, const std::string& name) {
  return {check(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                "cannot create group " + name),
          H5Gclose};
}

Handle group_open(hid_t loc, const std::string& name) {
  return {check(H5Gopen2(loc, name.c_str(), H5P_DEFAULT), "no group " + name), H5Gclose};
}

Handle simple_space(const std::vector<hsize_t>& dims, bool extensible = false) {
  std::vector<hsize_t> max = dims;
  if (extensible && !max.empty()) max[0] = H5S_UNLIMITED;
  return {check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max.data()),
                "cannot create dataspace"),
          H5Sclose};
}

Handle scalar_space() { return {check(H5Screate(H5S_SCALAR), "cannot create dataspace"), H5Sclose}; }

Handle vl_string_type() {
  Handle t(check(H5Tcopy(H5T_C_S1), "cannot create string type"), H5Tclose);
  check_status(H5Tset_size(t, H5T_VARIABLE), "cannot create string type");
  check_status(H5Tset_cset(t, H5T_CSET_UTF8), "cannot create string type");
  return t;
}

// C type -> (memory type, file type).
template <class T>
struct H5Types;
template <>
struct H5Types<double> {
  static hid_t mem() { return H5T_NATIVE_DOUBLE; }
  static hid_t file() { return H5T_IEEE_F64LE; }
};
template <>
struct H5Types<std::int64_t> {
  static hid_t mem() { return H5T_NATIVE_INT64; }
  static hid_t file() { return H5T_STD_I64LE; }
};
template <>
struct H5Types<std::uint64_t> {
  static hid_t mem() { return H5T_NATIVE_UINT64; }
  static hid_t file() { return H5T_STD_U64LE; }
};
template <>
struct H5Types<std::int32_t> {
  static hid_t mem() { return H5T_NATIVE_INT32; }
  static hid_t file() { return H5T_STD_I32LE; }
};
template <>
struct H5Types<std::uint8_t> {
  static hid_t mem() { return H5T_NATIVE_UINT8; }
  static hid_t file() { return H5T_STD_U8LE; }
};

std::size_t product(const std::vector<hsize_t>& dims) {
  return std::accumulate(dims.begin(), dims.end(), std::size_t{1},
                         [](std::size_t a, hsize_t b) { return a * static_cast<std::size_t>(b); });
}

// Creates a dataset. `time_axis`: the first axis is time, H5MD-style
// extensible (chunked, unlimited).
template <class T>
Handle create_dataset(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims,
                      bool time_axis) {
  Handle space = simple_space(dims, time_axis);
  Handle dcpl(check(H5Pcreate(H5P_DATASET_CREATE), "cannot create property list"), H5Pclose);
  if (time_axis) {
    // Chunks of about 1 MiB: whole rows, split along the second axis when a
    // row alone is larger (particle snapshots).
    std::vector<hsize_t> chunk = dims;
    for (hsize_t& c : chunk) c = std::max<hsize_t>(c, 1);
    const std::size_t target = (std::size_t{1} << 20) / sizeof(T);
    std::size_t row = 1;
    for (std::size_t d = 1; d < chunk.size(); ++d) row *= chunk[d];
    if (row >= target) {
      chunk[0] = 1;
      if (chunk.size() > 1) {
        const std::size_t inner = row / chunk[1];
        chunk[1] = std::max<hsize_t>(
            1, std::min<hsize_t>(chunk[1], target / std::max<std::size_t>(inner, 1)));
      }
    } else {
      chunk[0] = std::min<hsize_t>(chunk[0], std::max<std::size_t>(1, target / row));
    }
    check_status(H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data()),
                 "cannot set chunking for " + name);
  }
  return {check(H5Dcreate2(loc, name.c_str(), H5Types<T>::file(), space, H5P_DEFAULT, dcpl,
                           H5P_DEFAULT),
                "cannot create dataset " + name),
          H5Dclose};
}

// Writes `count` values (whole rows along the first axis) starting at row
// `row` of a dataset.
template <class T>
void write_rows(hid_t ds, const std::string& name, hsize_t row, const T* data, std::size_t count) {
  if (count == 0) return;
  Handle file_space(check(H5Dget_space(ds), "cannot write " + name), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(file_space);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(file_space, dims.data(), nullptr);
  std::vector<hsize_t> start(dims.size(), 0), extent = dims;
  std::size_t row_size = 1;
  for (std::size_t d = 1; d < dims.size(); ++d) row_size *= dims[d];
  start[0] = row;
  extent[0] = count / row_size;
  check_status(H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start.data(), nullptr, extent.data(),
                                   nullptr),
               "cannot select rows of " + name);
  const hsize_t n = count;
  Handle mem_space = simple_space({n});
  check_status(H5Dwrite(ds, H5Types<T>::mem(), mem_space, file_space, H5P_DEFAULT, data),
               "cannot write dataset " + name);
}

// Creates and writes a whole dataset.
template <class T>
void write_dataset(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims,
                   const std::vector<T>& data, bool time_axis = false) {
  if (data.size() != product(dims))
    fail("internal error: dataset " + name + " has " + std::to_string(data.size()) +
         " values for " + std::to_string(product(dims)));
  Handle ds = create_dataset<T>(loc, name, dims, time_axis);
  if (!data.empty())
    check_status(H5Dwrite(ds, H5Types<T>::mem(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()),
                 "cannot write dataset " + name);
}

void write_strings_dataset(hid_t loc, const std::string& name, const std::vector<std::string>& v) {
  Handle type = vl_string_type();
  Handle space = simple_space({v.size()});
  Handle ds(check(H5Dcreate2(loc, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                  "cannot create dataset " + name),
            H5Dclose);
  std::vector<const char*> ptrs;
  for (const std::string& s : v) ptrs.push_back(s.c_str());
  if (!v.empty())
    check_status(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()),
                 "cannot write dataset " + name);
}

template <class T>
void write_attr(hid_t loc, const std::string& name, const T& value) {
  Handle space = scalar_space();
  Handle a(check(H5Acreate2(loc, name.c_str(), H5Types<T>::file(), space, H5P_DEFAULT, H5P_DEFAULT),
                 "cannot create attribute " + name),
           H5Aclose);
  check_status(H5Awrite(a, H5Types<T>::mem(), &value), "cannot write attribute " + name);
}

template <class T>
void write_attr_array(hid_t loc, const std::string& name, const std::vector<T>& values) {
  Handle space = simple_space({values.size()});
  Handle a(check(H5Acreate2(loc, name.c_str(), H5Types<T>::file(), space, H5P_DEFAULT, H5P_DEFAULT),
                 "cannot create attribute " + name),
           H5Aclose);
  check_status(H5Awrite(a, H5Types<T>::mem(), values.data()), "cannot write attribute " + name);
}

void write_attr_string(hid_t loc, const std::string& name, const std::string& value) {
  Handle type = vl_string_type();
  Handle space = scalar_space();
  Handle a(check(H5Acreate2(loc, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                 "cannot create attribute " + name),
           H5Aclose);
  const char* p = value.c_str();
  check_status(H5Awrite(a, type, &p), "cannot write attribute " + name);
}

void write_attr_strings(hid_t loc, const std::string& name, const std::vector<std::string>& values) {
  Handle type = vl_string_type();
  Handle space = simple_space({values.size()});
  Handle a(check(H5Acreate2(loc, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                 "cannot create attribute " + name),
           H5Aclose);
  std::vector<const char*> ptrs;
  for (const std::string& s : values) ptrs.push_back(s.c_str());
  check_status(H5Awrite(a, type, ptrs.data()), "cannot write attribute " + name);
}

// ---------------------------------------------------------------------------
// Writing.

class RunWriter {
 public:
  RunWriter(hid_t file, const RunOutput& r)
      : file_(file), r_(r), S_(r.spec.system.species.size()), n_(r.samples.size()) {}

  void write_all() {
    write_h5md();
    write_observables();
    write_vacf();
    write_profiles();
    write_particles();
    write_parameters();
    write_granmix();
  }
  // Last: marks the file as finished.
  void write_completed() {
    Handle g = group_open(file_, "/granmix");
    write_attr<std::int32_t>(g, "completed", r_.completed ? 1 : 0);
  }

 private:
  void write_h5md() {
    Handle h5md = group_create(file_, "/h5md");
    write_attr_array<std::int32_t>(h5md, "version", {1, 1});
    Handle creator = group_create(h5md, "creator");
    write_attr_string(creator, "name", "granmix");
    write_attr_string(creator, "version", GRANMIX_VERSION);
    Handle author = group_create(h5md, "author");
    const char* user = std::getenv("USER");
    write_attr_string(author, "name", user && *user ? user : "unknown");
  }

  // Hard links `step` and `time` in group g to those of the element `from`.
  void link_step_time(hid_t g, const std::string& from, const std::string& to) {
    for (const char* d : {"step", "time"})
      check_status(H5Lcreate_hard(file_, (from + "/" + d).c_str(), g, d, H5P_DEFAULT, H5P_DEFAULT),
                   "cannot link " + to + "/" + d);
  }

  // One H5MD time-dependent element: group `name` with step, time, value.
  // The first element written under a parent owns step and time; the others
  // link to them.
  template <class T>
  void element(hid_t parent, const std::string& parent_path, const std::string& name,
               std::vector<hsize_t> value_dims, const std::vector<T>& value,
               const std::vector<double>& time, std::string* shared) {
    Handle g = group_create(parent, name);
    if (shared && !shared->empty()) {
      link_step_time(g, *shared, parent_path + "/" + name);
    } else {
      std::vector<std::int64_t> step(time.size());
      std::iota(step.begin(), step.end(), std::int64_t{0});
      write_dataset(g, "step", {time.size()}, step, true);
      write_dataset(g, "time", {time.size()}, time, true);
      if (shared) *shared = parent_path + "/" + name;
    }
    value_dims.insert(value_dims.begin(), time.size());
    write_dataset(g, "value", value_dims, value, true);
  }

  // Collects one value (or `width` values) per sample, checking sizes.
  template <class T, class F>
  std::vector<T> gather(const std::string& name, std::size_t width, F get) {
    std::vector<T> out;
    out.reserve(n_ * width);
    for (std::size_t i = 0; i < n_; ++i) {
      const std::size_t before = out.size();
      get(r_.samples[i], out);
      if (out.size() - before != width)
        fail("sample " + std::to_string(i) + " (tau = " + std::to_string(r_.samples[i].tau) +
             "): " + name + " has " + std::to_string(out.size() - before) + " values, expected " +
             std::to_string(width));
    }
    return out;
  }

  void write_observables() {
    Handle obs = group_create(file_, "/observables");
    std::vector<double> time;
    for (const Sample& s : r_.samples) time.push_back(s.tau);
    std::string shared;
    const std::string P = "/observables";
    const std::size_t S = S_;

    auto per_species = [&](const char* name, std::vector<double> Sample::*field) {
      auto v = gather<double>(name, S, [&](const Sample& s, std::vector<double>& o) {
        o.insert(o.end(), (s.*field).begin(), (s.*field).end());
      });
      element(obs, P, name, {S}, v, time, &shared);
    };
    auto scalar = [&](const char* name, auto get) {
      auto v = gather<double>(name, 1, [&](const Sample& s, std::vector<double>& o) { o.push_back(get(s)); });
      element(obs, P, name, {}, v, time, &shared);
    };
    auto count = [&](const char* name, auto get) {
      auto v = gather<std::uint64_t>(name, 1, [&](const Sample& s, std::vector<std::uint64_t>& o) {
        o.push_back(get(s.counters));
      });
      element(obs, P, name, {}, v, time, &shared);
    };

    per_species("kinetic_energy", &Sample::kinetic_energy);
    scalar("kinetic_energy_total", [](const Sample& s) {
      return std::accumulate(s.kinetic_energy.begin(), s.kinetic_energy.end(), 0.0);
    });
    per_species("temperature", &Sample::temperature);
    per_species("mean_square_velocity", &Sample::mean_square_velocity);
    scalar("temperature_ratio", [](const Sample& s) { return s.temperature_ratio; });
    {
      auto v = gather<double>("momentum", 3, [](const Sample& s, std::vector<double>& o) {
        o.insert(o.end(), s.momentum.begin(), s.momentum.end());
      });
      element(obs, P, "momentum", {3}, v, time, &shared);
    }
    scalar("cooling_rate", [](const Sample& s) { return s.cooling_rate; });
    scalar("enskog_cooling_rate", [](const Sample& s) { return s.enskog_cooling_rate; });
    count("collisions", [](const Counters& c) { return c.pair_collisions; });
    {
      auto v = gather<std::uint64_t>("collisions_by_pair", S * S,
                                     [](const Sample& s, std::vector<std::uint64_t>& o) {
                                       const auto& b = s.counters.pair_collisions_by_species;
                                       o.insert(o.end(), b.begin(), b.end());
                                     });
      element(obs, P, "collisions_by_pair", {S * S}, v, time, &shared);
    }
    count("plate_contacts", [](const Counters& c) { return c.plate_contacts; });
    count("lid_contacts", [](const Counters& c) { return c.lid_contacts; });
    count("tc_activations", [](const Counters& c) { return c.tc_activations; });
    count("kick_reversals", [](const Counters& c) { return c.kick_reversals; });
    count("cell_crossings", [](const Counters& c) { return c.cell_crossings; });
    count("events", [](const Counters& c) { return c.events; });
    count("stale_events", [](const Counters& c) { return c.stale_events; });
    scalar("energy_injected", [](const Sample& s) { return s.counters.energy_injected; });
    scalar("energy_dissipated", [](const Sample& s) { return s.counters.energy_dissipated; });
    scalar("pair_energy_dissipated", [](const Sample& s) { return s.counters.pair_energy_dissipated; });
    scalar("virial", [](const Sample& s) { return s.counters.virial; });
    scalar("potential_energy", [](const Sample& s) { return s.potential_energy; });
    scalar("plate_height", [](const Sample& s) { return s.plate_height; });
    scalar("plate_velocity", [](const Sample& s) { return s.plate_velocity; });
  }

  void write_vacf() {
    const VacfResult& v = r_.vacf;
    Handle analysis = group_create(file_, "/analysis");
    Handle g = group_create(analysis, "vacf");
    const std::size_t W = v.waiting_times.size(), K = v.lag.size();
    const std::size_t S = v.species ? v.species : S_;
    if (W > 0 && v.species != S_)
      fail("vacf: results for " + std::to_string(v.species) + " species, the spec has " +
           std::to_string(S_));
    auto check_size = [&](const char* what, std::size_t got, std::size_t want) {
      if (got != want)
        fail(std::string("vacf: ") + what + " has " + std::to_string(got) + " values, expected " +
             std::to_string(want) + " (waiting times x lags x species = " + std::to_string(W) +
             " x " + std::to_string(K) + " x " + std::to_string(S) + ")");
    };
    check_size("raw", v.raw.size(), W * K * S);
    check_size("normalized", v.normalized.size(), W * K * S);
    if (!v.paper_form.empty()) check_size("paper_form", v.paper_form.size(), W * K * S);
    if (v.origins_used.size() != W)
      fail("vacf: origins has " + std::to_string(v.origins_used.size()) + " values for " +
           std::to_string(W) + " waiting times");
    write_dataset(g, "waiting_times", {W}, v.waiting_times);
    write_dataset(g, "lag", {K}, v.lag);
    write_dataset(g, "raw", {W, K, S}, v.raw);
    write_dataset(g, "normalized", {W, K, S}, v.normalized);
    if (!v.paper_form.empty()) write_dataset(g, "paper_form", {W, K, S}, v.paper_form);
    write_dataset(g, "origins", {W}, v.origins_used);
    write_attr<std::int32_t>(g, "origins_per_waiting_time", r_.spec.run.vacf_origins);
    write_attr<double>(g, "origin_spacing", r_.spec.run.vacf_origin_spacing);
  }

  void write_profiles() {
    const HeightProfiles& p = r_.profiles;
    Handle analysis = group_open(file_, "/analysis");
    Handle g = group_create(analysis, "profiles");
    const std::size_t B = p.z.size(), S = S_;
    auto check_size = [&](const char* what, std::size_t got, std::size_t want) {
      if (got != want)
        fail(std::string("profiles: ") + what + " has " + std::to_string(got) +
             " values, expected " + std::to_string(want));
    };
    check_size("density", p.density.size(), B * S);
    check_size("temperature", p.temperature.size(), B * S);
    check_size("temperature_total", p.temperature_total.size(), B);
    write_dataset(g, "z", {B}, p.z);
    write_dataset(g, "density", {B, S}, p.density);
    write_dataset(g, "temperature", {B, S}, p.temperature);
    write_dataset(g, "temperature_total", {B}, p.temperature_total);
    write_attr<double>(g, "bin_width", p.bin_width);
    write_attr<std::uint64_t>(g, "samples", p.samples);
    write_attr<double>(g, "fit_T0", p.fit_t0);
    write_attr<double>(g, "fit_lambda", p.fit_lambda);
    write_attr<double>(g, "fit_lambda_stderr", p.fit_lambda_stderr);
  }

  std::vector<std::string> boundary_names() const {
    if (r_.spec.system.boundary == Boundary::vibrated) return {"periodic", "periodic", "none"};
    return {"periodic", "periodic", "periodic"};
  }

  void write_particles() {
    const auto& snaps = r_.snapshots;
    if (snaps.empty()) return;
    const std::size_t F = snaps.size(), N = snaps.front().species.size();
    std::vector<double> time, plate, plate_v;
    for (std::size_t f = 0; f < F; ++f) {
      const Snapshot& s = snaps[f];
      if (s.species.size() != N || s.position.size() != 3 * N || s.velocity.size() != 3 * N)
        fail("snapshot " + std::to_string(f) + " (tau = " + std::to_string(s.tau) + ") has " +
             std::to_string(s.species.size()) + " species, " + std::to_string(s.position.size()) +
             " position and " + std::to_string(s.velocity.size()) +
             " velocity values; expected " + std::to_string(N) + ", " + std::to_string(3 * N) +
             ", " + std::to_string(3 * N));
      time.push_back(s.tau);
      plate.push_back(s.plate_height);
      plate_v.push_back(s.plate_velocity);
    }
    Handle particles = group_create(file_, "/particles");
    Handle all = group_create(particles, "all");
    {
      Handle box = group_create(all, "box");
      write_attr<std::int32_t>(box, "dimension", 3);
      write_attr_strings(box, "boundary", boundary_names());
      write_dataset(box, "edges", {3}, std::vector<double>(r_.box.begin(), r_.box.end()));
    }
    // Frame by frame: no copy of all the snapshots at once.
    std::string shared;
    const std::string P = "/particles/all";
    auto frames = [&](const std::string& name, std::vector<hsize_t> dims, auto member) {
      using T = typename std::decay_t<decltype(snaps.front().*member)>::value_type;
      Handle g = group_create(all, name);
      if (shared.empty()) {
        std::vector<std::int64_t> step(F);
        std::iota(step.begin(), step.end(), std::int64_t{0});
        write_dataset(g, "step", {F}, step, true);
        write_dataset(g, "time", {F}, time, true);
        shared = P + "/" + name;
      } else {
        link_step_time(g, shared, P + "/" + name);
      }
      dims.insert(dims.begin(), F);
      Handle ds = create_dataset<T>(g, "value", dims, true);
      for (std::size_t f = 0; f < F; ++f) {
        const auto& v = snaps[f].*member;
        write_rows<T>(ds, P + "/" + name + "/value", f, v.data(), v.size());
      }
    };
    frames("position", {N, 3}, &Snapshot::position);
    frames("velocity", {N, 3}, &Snapshot::velocity);
    frames("species", {N}, &Snapshot::species);
    element(all, P, "plate_height", {}, plate, time, &shared);
    element(all, P, "plate_velocity", {}, plate_v, time, &shared);
  }

  void write_parameters() {
    Handle g = group_create(file_, "/parameters");
    write_attr_string(g, "config", r_.config_text);
    if (r_.parameter_log.empty()) return;
    Handle log = group_create(g, "parameter_log");
    std::vector<double> tau;
    std::vector<std::string> text;
    for (const auto& c : r_.parameter_log) {
      tau.push_back(c.tau);
      text.push_back(c.what);
    }
    write_dataset(log, "tau", {tau.size()}, tau);
    write_strings_dataset(log, "text", text);
  }

  void write_granmix() {
    const SystemSpec& sys = r_.spec.system;
    Handle g = group_create(file_, "/granmix");
    write_attr_string(g, "version", GRANMIX_VERSION);
    write_attr_string(g, "boundary", sys.boundary == Boundary::vibrated ? "vibrated" : "periodic");
    write_attr_array<double>(g, "box", {r_.box[0], r_.box[1], r_.box[2]});
    write_attr<std::uint64_t>(g, "particles", sys.particles);
    write_attr<std::uint64_t>(g, "seed", r_.spec.run.seed);
    write_attr<double>(g, "wall_seconds", r_.wall_seconds);
    write_attr<double>(g, "collisions_per_second", r_.collisions_per_second);
    std::vector<std::string> names;
    std::vector<double> masses, diameters, fractions;
    for (const SpeciesSpec& s : sys.species) {
      names.push_back(s.name);
      masses.push_back(s.mass);
      diameters.push_back(s.diameter);
      fractions.push_back(s.fraction);
    }
    write_strings_dataset(g, "species_names", names);
    write_dataset(g, "masses", {S_}, masses);
    write_dataset(g, "diameters", {S_}, diameters);
    write_dataset(g, "fractions", {S_}, fractions);
    if (sys.restitution.size() != S_ * S_)
      fail("spec: restitution has " + std::to_string(sys.restitution.size()) + " entries for " +
           std::to_string(S_) + " species");
    write_dataset(g, "restitution", {S_, S_}, sys.restitution);

    const Counters& c = r_.counters;
    Handle cg = group_create(g, "counters");
    write_attr<std::uint64_t>(cg, "events", c.events);
    write_attr<std::uint64_t>(cg, "pair_collisions", c.pair_collisions);
    write_attr<std::uint64_t>(cg, "cell_crossings", c.cell_crossings);
    write_attr<std::uint64_t>(cg, "plate_contacts", c.plate_contacts);
    write_attr<std::uint64_t>(cg, "lid_contacts", c.lid_contacts);
    write_attr<std::uint64_t>(cg, "tc_activations", c.tc_activations);
    write_attr<std::uint64_t>(cg, "kick_reversals", c.kick_reversals);
    write_attr<std::uint64_t>(cg, "stale_events", c.stale_events);
    write_attr<double>(cg, "energy_injected", c.energy_injected);
    write_attr<double>(cg, "energy_dissipated", c.energy_dissipated);
    write_attr<double>(cg, "pair_energy_dissipated", c.pair_energy_dissipated);
    write_attr<double>(cg, "virial", c.virial);
    if (c.pair_collisions_by_species.size() != S_ * S_)
      fail("counters: pair_collisions_by_species has " +
           std::to_string(c.pair_collisions_by_species.size()) + " entries, expected " +
           std::to_string(S_ * S_));
    write_dataset(cg, "pair_collisions_by_species", {S_, S_}, c.pair_collisions_by_species);
  }

  hid_t file_;
  const RunOutput& r_;
  std::size_t S_;
  std::size_t n_;
};

// ---------------------------------------------------------------------------
// Reading.

Handle open_for_reading(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw OutputError("cannot read '" + file.string() + "': no such file");
  const hid_t id = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) {
    h5_error_text();
    throw OutputError("cannot read '" + file.string() + "': not an HDF5 file");
  }
  return {id, H5Fclose};
}

bool exists(hid_t loc, const std::string& path) {
  // Check each component so that a missing parent is not an error.
  std::string partial;
  std::size_t pos = path[0] == '/' ? 1 : 0;
  if (pos) partial = "/";
  while (pos <= path.size()) {
    const std::size_t next = path.find('/', pos);
    const std::string part = path.substr(pos, next == std::string::npos ? std::string::npos : next - pos);
    partial += (partial.empty() || partial == "/" ? "" : "/") + part;
    const htri_t e = H5Lexists(loc, partial.c_str(), H5P_DEFAULT);
    if (e <= 0) {
      h5_error_text();
      return false;
    }
    if (next == std::string::npos) break;
    pos = next + 1;
  }
  return true;
}

template <class T>
std::vector<T> read_dataset(hid_t loc, const std::string& name, std::vector<std::size_t>* shape = nullptr) {
  Handle ds(check(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), "no dataset " + name), H5Dclose);
  Handle space(check(H5Dget_space(ds), "cannot read " + name), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  std::vector<T> out(product(dims));
  if (!out.empty())
    check_status(H5Dread(ds, H5Types<T>::mem(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()),
                 "cannot read " + name);
  if (shape) shape->assign(dims.begin(), dims.end());
  return out;
}

std::vector<std::string> read_strings_dataset(hid_t loc, const std::string& name) {
  Handle ds(check(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), "no dataset " + name), H5Dclose);
  Handle space(check(H5Dget_space(ds), "cannot read " + name), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  std::vector<std::string> out;
  if (n <= 0) return out;
  Handle type = vl_string_type();
  std::vector<char*> buf(static_cast<std::size_t>(n), nullptr);
  check_status(H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()), "cannot read " + name);
  for (char* p : buf) out.emplace_back(p ? p : "");
  H5Dvlen_reclaim(type, space, H5P_DEFAULT, buf.data());
  return out;
}

template <class T>
T read_attr(hid_t loc, const std::string& name) {
  Handle a(check(H5Aopen(loc, name.c_str(), H5P_DEFAULT), "no attribute " + name), H5Aclose);
  T v{};
  check_status(H5Aread(a, H5Types<T>::mem(), &v), "cannot read attribute " + name);
  return v;
}

std::string read_attr_string(hid_t loc, const std::string& name) {
  Handle a(check(H5Aopen(loc, name.c_str(), H5P_DEFAULT), "no attribute " + name), H5Aclose);
  Handle type = vl_string_type();
  char* p = nullptr;
  check_status(H5Aread(a, type, &p), "cannot read attribute " + name);
  std::string s = p ? p : "";
  if (p) H5free_memory(p);
  return s;
}

struct ContextGuard {
  explicit ContextGuard(std::string c) : saved(std::move(g_context)) { g_context = std::move(c); }
  ~ContextGuard() { g_context = std::move(saved); }
  std::string saved;
};

Series read_series_in(hid_t file, const std::string& group) {
  Series s;
  s.step = read_dataset<std::int64_t>(file, group + "/step");
  s.time = read_dataset<double>(file, group + "/time");
  s.value = read_dataset<double>(file, group + "/value", &s.shape);
  return s;
}

}  // namespace

std::size_t Series::width() const {
  std::size_t w = 1;
  for (std::size_t d = 1; d < shape.size(); ++d) w *= shape[d];
  return w;
}

void write_run(const fs::path& out, const RunOutput& r) {
  QuietErrors quiet;
  ContextGuard ctx("cannot write output '" + out.string() + "': ");
  check_output_writable(out);
  AtomicFile atomic(out);
  {
    Handle file(check(H5Fcreate(atomic.temp_path().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT),
                      "cannot create " + atomic.temp_path().string()),
                H5Fclose);
    RunWriter w(file, r);
    w.write_all();
    w.write_completed();
    check_status(H5Fflush(file, H5F_SCOPE_GLOBAL), "cannot flush the file");
    file.close("cannot close the file");
  }
  atomic.commit();
}

std::vector<std::string> list_series(const fs::path& file) {
  QuietErrors quiet;
  ContextGuard ctx("cannot read '" + file.string() + "': ");
  Handle f = open_for_reading(file);
  Handle g = group_open(f, "/observables");
  std::vector<std::string> names;
  H5G_info_t info;
  check_status(H5Gget_info(g, &info), "cannot list /observables");
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t len = H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (len < 0) fail("cannot list /observables");
    std::string name(static_cast<std::size_t>(len), '\0');
    H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size() + 1, H5P_DEFAULT);
    names.push_back(name);
  }
  return names;
}

Series read_series(const fs::path& file, std::string_view name) {
  QuietErrors quiet;
  ContextGuard ctx("cannot read '" + file.string() + "': ");
  Handle f = open_for_reading(file);
  const std::string group = "/observables/" + std::string(name);
  if (!exists(f, group)) fail("no observable '" + std::string(name) + "'");
  return read_series_in(f, group);
}

std::string read_config_text(const fs::path& file) {
  QuietErrors quiet;
  ContextGuard ctx("cannot read '" + file.string() + "': ");
  Handle f = open_for_reading(file);
  Handle g = group_open(f, "/parameters");
  return read_attr_string(g, "config");
}

VacfResult read_vacf(const fs::path& file) {
  QuietErrors quiet;
  ContextGuard ctx("cannot read '" + file.string() + "': ");
  Handle f = open_for_reading(file);
  VacfResult v;
  std::vector<std::size_t> shape;
  v.waiting_times = read_dataset<double>(f, "/analysis/vacf/waiting_times");
  v.lag = read_dataset<double>(f, "/analysis/vacf/lag");
  v.raw = read_dataset<double>(f, "/analysis/vacf/raw", &shape);
  v.normalized = read_dataset<double>(f, "/analysis/vacf/normalized");
  if (exists(f, "/analysis/vacf/paper_form"))
    v.paper_form = read_dataset<double>(f, "/analysis/vacf/paper_form");
  v.origins_used = read_dataset<std::uint64_t>(f, "/analysis/vacf/origins");
  v.species = shape.size() == 3 ? shape[2] : 0;
  if (v.waiting_times.empty()) v.species = 0;
  return v;
}

HeightProfiles read_profiles(const fs::path& file) {
  QuietErrors quiet;
  ContextGuard ctx("cannot read '" + file.string() + "': ");
  Handle f = open_for_reading(file);
  HeightProfiles p;
  p.z = read_dataset<double>(f, "/analysis/profiles/z");
  p.density = read_dataset<double>(f, "/analysis/profiles/density");
  p.temperature = read_dataset<double>(f, "/analysis/profiles/temperature");
  p.temperature_total = read_dataset<double>(f, "/analysis/profiles/temperature_total");
  Handle g = group_open(f, "/analysis/profiles");
  p.bin_width = read_attr<double>(g, "bin_width");
  p.samples = read_attr<std::uint64_t>(g, "samples");
  p.fit_t0 = read_attr<double>(g, "fit_T0");
  p.fit_lambda = read_attr<double>(g, "fit_lambda");
  p.fit_lambda_stderr = read_attr<double>(g, "fit_lambda_stderr");
  return p;
}

bool is_complete(const fs::path& file) {
  QuietErrors quiet;
  ContextGuard ctx("cannot read '" + file.string() + "': ");
  Handle f = open_for_reading(file);
  if (!exists(f, "/granmix")) return false;
  Handle g = group_open(f, "/granmix");
  if (H5Aexists(g, "completed") <= 0) return false;
  return read_attr<std::int32_t>(g, "completed") == 1;
}

RunOutput read_run(const fs::path& file) {
  RunOutput r;
  r.config_text = read_config_text(file);
  try {
    r.spec = load_config_string(r.config_text, {}, file.string() + ":/parameters/config").spec;
  } catch (const ConfigError& e) {
    throw OutputError("cannot read '" + file.string() + "': its config text does not load: " + e.what());
  }
  r.vacf = read_vacf(file);
  r.profiles = read_profiles(file);

  QuietErrors quiet;
  ContextGuard ctx("cannot read '" + file.string() + "': ");
  Handle f = open_for_reading(file);
  const std::size_t S = r.spec.system.species.size();

  // Samples from the observables.
  auto series = [&](const char* name) { return read_series_in(f, std::string("/observables/") + name); };
  const Series ke = series("kinetic_energy");
  const std::size_t n = ke.time.size();
  auto check_rows = [&](const char* name, const Series& s, std::size_t width) {
    if (s.time.size() != n || s.width() != width)
      fail(std::string("observable ") + name + " has an unexpected shape");
  };
  check_rows("kinetic_energy", ke, S);
  r.samples.resize(n);
  auto per_species = [&](const char* name, std::vector<double> Sample::*field) {
    const Series s = series(name);
    check_rows(name, s, S);
    for (std::size_t i = 0; i < n; ++i)
      r.samples[i].*field = std::vector<double>(s.value.begin() + static_cast<std::ptrdiff_t>(i * S),
                                                s.value.begin() + static_cast<std::ptrdiff_t>((i + 1) * S));
  };
  auto scalar = [&](const char* name, const std::function<void(Sample&, double)>& set) {
    const Series s = series(name);
    check_rows(name, s, 1);
    for (std::size_t i = 0; i < n; ++i) set(r.samples[i], s.value[i]);
  };
  auto count = [&](const char* name, std::uint64_t Counters::*field) {
    const std::string group = std::string("/observables/") + name;
    const std::vector<std::uint64_t> v = read_dataset<std::uint64_t>(f, group + "/value");
    if (v.size() != n) fail(std::string("observable ") + name + " has an unexpected shape");
    for (std::size_t i = 0; i < n; ++i) r.samples[i].counters.*field = v[i];
  };
  for (std::size_t i = 0; i < n; ++i) r.samples[i].tau = ke.time[i];
  per_species("kinetic_energy", &Sample::kinetic_energy);
  per_species("temperature", &Sample::temperature);
  per_species("mean_square_velocity", &Sample::mean_square_velocity);
  scalar("temperature_ratio", [](Sample& s, double x) { s.temperature_ratio = x; });
  {
    const Series m = series("momentum");
    check_rows("momentum", m, 3);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t d = 0; d < 3; ++d) r.samples[i].momentum[d] = m.value[i * 3 + d];
  }
  scalar("cooling_rate", [](Sample& s, double x) { s.cooling_rate = x; });
  scalar("enskog_cooling_rate", [](Sample& s, double x) { s.enskog_cooling_rate = x; });
  count("collisions", &Counters::pair_collisions);
  {
    std::vector<std::size_t> shape;
    const auto v = read_dataset<std::uint64_t>(f, "/observables/collisions_by_pair/value", &shape);
    if (v.size() != n * S * S) fail("observable collisions_by_pair has an unexpected shape");
    for (std::size_t i = 0; i < n; ++i)
      r.samples[i].counters.pair_collisions_by_species.assign(
          v.begin() + static_cast<std::ptrdiff_t>(i * S * S),
          v.begin() + static_cast<std::ptrdiff_t>((i + 1) * S * S));
  }
  count("plate_contacts", &Counters::plate_contacts);
  count("lid_contacts", &Counters::lid_contacts);
  count("tc_activations", &Counters::tc_activations);
  count("kick_reversals", &Counters::kick_reversals);
  count("cell_crossings", &Counters::cell_crossings);
  count("events", &Counters::events);
  count("stale_events", &Counters::stale_events);
  scalar("energy_injected", [](Sample& s, double x) { s.counters.energy_injected = x; });
  scalar("energy_dissipated", [](Sample& s, double x) { s.counters.energy_dissipated = x; });
  scalar("pair_energy_dissipated", [](Sample& s, double x) { s.counters.pair_energy_dissipated = x; });
  scalar("virial", [](Sample& s, double x) { s.counters.virial = x; });
  scalar("potential_energy", [](Sample& s, double x) { s.potential_energy = x; });
  scalar("plate_height", [](Sample& s, double x) { s.plate_height = x; });
  scalar("plate_velocity", [](Sample& s, double x) { s.plate_velocity = x; });

  // /granmix
  {
    Handle g = group_open(f, "/granmix");
    r.completed = H5Aexists(g, "completed") > 0 && read_attr<std::int32_t>(g, "completed") == 1;
    r.wall_seconds = read_attr<double>(g, "wall_seconds");
    r.collisions_per_second = read_attr<double>(g, "collisions_per_second");
    {
      Handle a(check(H5Aopen(g, "box", H5P_DEFAULT), "no attribute box"), H5Aclose);
      check_status(H5Aread(a, H5T_NATIVE_DOUBLE, r.box.data()), "cannot read attribute box");
    }
    Handle cg = group_open(g, "counters");
    Counters& c = r.counters;
    c.events = read_attr<std::uint64_t>(cg, "events");
    c.pair_collisions = read_attr<std::uint64_t>(cg, "pair_collisions");
    c.cell_crossings = read_attr<std::uint64_t>(cg, "cell_crossings");
    c.plate_contacts = read_attr<std::uint64_t>(cg, "plate_contacts");
    c.lid_contacts = read_attr<std::uint64_t>(cg, "lid_contacts");
    c.tc_activations = read_attr<std::uint64_t>(cg, "tc_activations");
    c.kick_reversals = read_attr<std::uint64_t>(cg, "kick_reversals");
    c.stale_events = read_attr<std::uint64_t>(cg, "stale_events");
    c.energy_injected = read_attr<double>(cg, "energy_injected");
    c.energy_dissipated = read_attr<double>(cg, "energy_dissipated");
    c.pair_energy_dissipated = read_attr<double>(cg, "pair_energy_dissipated");
    c.virial = read_attr<double>(cg, "virial");
    c.pair_collisions_by_species = read_dataset<std::uint64_t>(cg, "pair_collisions_by_species");
  }

  // Parameter log.
  if (exists(f, "/parameters/parameter_log")) {
    const auto tau = read_dataset<double>(f, "/parameters/parameter_log/tau");
    const auto text = read_strings_dataset(f, "/parameters/parameter_log/text");
    if (tau.size() != text.size()) fail("parameter_log: tau and text differ in length");
    for (std::size_t i = 0; i < tau.size(); ++i) r.parameter_log.push_back({tau[i], text[i]});
  }

  // Snapshots.
  if (exists(f, "/particles/all")) {
    std::vector<std::size_t> shape;
    const auto time = read_dataset<double>(f, "/particles/all/position/time");
    const auto pos = read_dataset<double>(f, "/particles/all/position/value", &shape);
    const auto vel = read_dataset<double>(f, "/particles/all/velocity/value");
    const auto spc = read_dataset<std::uint8_t>(f, "/particles/all/species/value");
    const auto plate = read_dataset<double>(f, "/particles/all/plate_height/value");
    const auto plate_v = read_dataset<double>(f, "/particles/all/plate_velocity/value");
    const auto edges = read_dataset<double>(f, "/particles/all/box/edges");
    const std::size_t F = time.size();
    const std::size_t N = shape.size() == 3 ? shape[1] : 0;
    if (pos.size() != F * N * 3 || vel.size() != F * N * 3 || spc.size() != F * N ||
        plate.size() != F || plate_v.size() != F || edges.size() != 3)
      fail("/particles/all has inconsistent shapes");
    for (std::size_t k = 0; k < F; ++k) {
      Snapshot s;
      s.tau = time[k];
      s.phase = s.tau < 0 ? Phase::relaxation : Phase::inelastic;
      s.box = {edges[0], edges[1], edges[2]};
      const auto off3 = static_cast<std::ptrdiff_t>(k * N * 3);
      const auto off1 = static_cast<std::ptrdiff_t>(k * N);
      const auto n3 = static_cast<std::ptrdiff_t>(N * 3);
      s.position.assign(pos.begin() + off3, pos.begin() + off3 + n3);
      s.velocity.assign(vel.begin() + off3, vel.begin() + off3 + n3);
      s.species.assign(spc.begin() + off1, spc.begin() + off1 + static_cast<std::ptrdiff_t>(N));
      s.plate_height = plate[k];
      s.plate_velocity = plate_v[k];
      r.snapshots.push_back(std::move(s));
    }
  }
  return r;
}

}  // namespace granmix::io
