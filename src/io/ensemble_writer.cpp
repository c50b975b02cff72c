// DIR/ensemble.h5: writer and readers. See ensemble_writer.hpp.
// HDF5 C API, as h5_writer.cpp (whose helpers are private to it).
#include "io/ensemble_writer.hpp"

#include <hdf5.h>

#include <cmath>
#include <cstdlib>
#include <numeric>

#ifndef GRANMIX_VERSION
#define GRANMIX_VERSION "0.1.0"
#endif

namespace granmix::io {

namespace fs = std::filesystem;

namespace {

// ---- HDF5 plumbing ----------------------------------------------------------

herr_t innermost(unsigned n, const H5E_error2_t* e, void* out) {
  if (n == 0 && e && e->desc) *static_cast<std::string*>(out) = e->desc;
  return 0;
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

// Prefix of every message ("cannot write output 'x': ").
thread_local std::string t_context;

struct Context {
  explicit Context(std::string c) : saved(std::move(t_context)) { t_context = std::move(c); }
  ~Context() { t_context = std::move(saved); }
  std::string saved;
};

[[noreturn]] void fail(const std::string& what) {
  std::string detail;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, innermost, &detail);
  H5Eclear2(H5E_DEFAULT);
  throw OutputError(t_context + what + (detail.empty() ? "" : " (HDF5: " + detail + ")"));
}

hid_t check(hid_t id, const std::string& what) {
  if (id < 0) fail(what);
  return id;
}

void check_status(herr_t s, const std::string& what) {
  if (s < 0) fail(what);
}

class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle(hid_t id, Closer c) : id_(id), close_(c) {}
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle& operator=(Handle&&) = delete;
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  operator hid_t() const { return id_; }
  void close(const std::string& what) {
    const hid_t id = id_;
    id_ = -1;
    check_status(close_(id), what);
  }

 private:
  hid_t id_;
  Closer close_;
};

template <class T>
struct Types;
template <>
struct Types<double> {
  static hid_t mem() { return H5T_NATIVE_DOUBLE; }
  static hid_t file() { return H5T_IEEE_F64LE; }
};
template <>
struct Types<std::int64_t> {
  static hid_t mem() { return H5T_NATIVE_INT64; }
  static hid_t file() { return H5T_STD_I64LE; }
};
template <>
struct Types<std::uint64_t> {
  static hid_t mem() { return H5T_NATIVE_UINT64; }
  static hid_t file() { return H5T_STD_U64LE; }
};
template <>
struct Types<std::int32_t> {
  static hid_t mem() { return H5T_NATIVE_INT32; }
  static hid_t file() { return H5T_STD_I32LE; }
};

Handle group_create(hid_t loc, const std::string& name) {
  return {check(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                "cannot create group " + name),
          H5Gclose};
}

Handle group_open(hid_t loc, const std::string& name) {
  return {check(H5Gopen2(loc, name.c_str(), H5P_DEFAULT), "no group " + name), H5Gclose};
}

Handle space(const std::vector<hsize_t>& dims) {
  if (dims.empty()) return {check(H5Screate(H5S_SCALAR), "cannot create dataspace"), H5Sclose};
  return {check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), "cannot create dataspace"),
          H5Sclose};
}

Handle string_type() {
  Handle t(check(H5Tcopy(H5T_C_S1), "cannot create string type"), H5Tclose);
  check_status(H5Tset_size(t, H5T_VARIABLE), "cannot create string type");
  check_status(H5Tset_cset(t, H5T_CSET_UTF8), "cannot create string type");
  return t;
}

std::size_t product(const std::vector<hsize_t>& dims) {
  std::size_t n = 1;
  for (hsize_t d : dims) n *= static_cast<std::size_t>(d);
  return n;
}

template <class T>
void write_dataset(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims, const std::vector<T>& data) {
  if (data.size() != product(dims))
    fail("internal error: dataset " + name + " has " + std::to_string(data.size()) + " values for " +
         std::to_string(product(dims)));
  Handle sp = space(dims);
  Handle ds(check(H5Dcreate2(loc, name.c_str(), Types<T>::file(), sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                  "cannot create dataset " + name),
            H5Dclose);
  if (!data.empty())
    check_status(H5Dwrite(ds, Types<T>::mem(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()),
                 "cannot write dataset " + name);
}

void write_strings(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims,
                   const std::vector<std::string>& v) {
  if (v.size() != product(dims)) fail("internal error: dataset " + name + " has the wrong size");
  Handle type = string_type();
  Handle sp = space(dims);
  Handle ds(check(H5Dcreate2(loc, name.c_str(), type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                  "cannot create dataset " + name),
            H5Dclose);
  std::vector<const char*> p;
  for (const std::string& s : v) p.push_back(s.c_str());
  if (!v.empty()) check_status(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()), "cannot write " + name);
}

template <class T>
void write_attr(hid_t loc, const std::string& name, const T& value) {
  Handle sp = space({});
  Handle a(check(H5Acreate2(loc, name.c_str(), Types<T>::file(), sp, H5P_DEFAULT, H5P_DEFAULT),
                 "cannot create attribute " + name),
           H5Aclose);
  check_status(H5Awrite(a, Types<T>::mem(), &value), "cannot write attribute " + name);
}

void write_attr_string(hid_t loc, const std::string& name, const std::string& value) {
  Handle type = string_type();
  Handle sp = space({});
  Handle a(check(H5Acreate2(loc, name.c_str(), type, sp, H5P_DEFAULT, H5P_DEFAULT), "cannot create attribute " + name),
           H5Aclose);
  const char* p = value.c_str();
  check_status(H5Awrite(a, type, &p), "cannot write attribute " + name);
}

Handle open_file(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw OutputError("cannot read '" + file.string() + "': no such file");
  const hid_t id = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) {
    H5Eclear2(H5E_DEFAULT);
    throw OutputError("cannot read '" + file.string() + "': not an HDF5 file");
  }
  return {id, H5Fclose};
}

bool link_exists(hid_t loc, const std::string& path) {
  std::string partial;
  std::size_t pos = 0;
  while (pos <= path.size()) {
    const std::size_t next = path.find('/', pos);
    partial += (partial.empty() ? "" : "/") + path.substr(pos, next == std::string::npos ? next : next - pos);
    if (H5Lexists(loc, partial.c_str(), H5P_DEFAULT) <= 0) {
      H5Eclear2(H5E_DEFAULT);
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
  Handle sp(check(H5Dget_space(ds), "cannot read " + name), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(sp);
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(sp, dims.data(), nullptr);
  std::vector<T> out(product(dims));
  if (!out.empty())
    check_status(H5Dread(ds, Types<T>::mem(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "cannot read " + name);
  if (shape) shape->assign(dims.begin(), dims.end());
  return out;
}

std::vector<std::string> read_strings(hid_t loc, const std::string& name) {
  Handle ds(check(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), "no dataset " + name), H5Dclose);
  Handle sp(check(H5Dget_space(ds), "cannot read " + name), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(sp);
  std::vector<std::string> out;
  if (n <= 0) return out;
  Handle type = string_type();
  std::vector<char*> buf(static_cast<std::size_t>(n), nullptr);
  check_status(H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()), "cannot read " + name);
  for (char* p : buf) out.emplace_back(p ? p : "");
  H5Dvlen_reclaim(type, sp, H5P_DEFAULT, buf.data());
  return out;
}

template <class T>
T read_attr(hid_t loc, const std::string& name) {
  Handle a(check(H5Aopen(loc, name.c_str(), H5P_DEFAULT), "no attribute " + name), H5Aclose);
  T v{};
  check_status(H5Aread(a, Types<T>::mem(), &v), "cannot read attribute " + name);
  return v;
}

std::string read_attr_string(hid_t loc, const std::string& name) {
  Handle a(check(H5Aopen(loc, name.c_str(), H5P_DEFAULT), "no attribute " + name), H5Aclose);
  Handle type = string_type();
  char* p = nullptr;
  check_status(H5Aread(a, type, &p), "cannot read attribute " + name);
  std::string s = p ? p : "";
  if (p) H5free_memory(p);
  return s;
}

std::vector<std::string> list_links(hid_t loc, const std::string& group) {
  Handle g = group_open(loc, group);
  H5G_info_t info;
  check_status(H5Gget_info(g, &info), "cannot list " + group);
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t len = H5Lget_name_by_idx(g, ".", H5_INDEX_CRT_ORDER, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (len < 0) {
      // No creation order tracked (a file not written by us): by name.
      H5Eclear2(H5E_DEFAULT);
      names.clear();
      for (hsize_t j = 0; j < info.nlinks; ++j) {
        const ssize_t l = H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, j, nullptr, 0, H5P_DEFAULT);
        if (l < 0) fail("cannot list " + group);
        std::string name(static_cast<std::size_t>(l), '\0');
        H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, j, name.data(), name.size() + 1, H5P_DEFAULT);
        names.push_back(name);
      }
      return names;
    }
    std::string name(static_cast<std::size_t>(len), '\0');
    H5Lget_name_by_idx(g, ".", H5_INDEX_CRT_ORDER, H5_ITER_INC, i, name.data(), name.size() + 1, H5P_DEFAULT);
    names.push_back(name);
  }
  return names;
}

// Groups that remember the order their members were created in (so the
// readers list observables in the order they were written).
Handle ordered_group(hid_t loc, const std::string& name) {
  Handle gcpl(check(H5Pcreate(H5P_GROUP_CREATE), "cannot create property list"), H5Pclose);
  check_status(H5Pset_link_creation_order(gcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
               "cannot set link order");
  return {check(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT), "cannot create group " + name),
          H5Gclose};
}

std::vector<hsize_t> dims_of(const std::vector<std::size_t>& shape) { return {shape.begin(), shape.end()}; }

// ---- Writing ------------------------------------------------------------------

void write_point(hid_t points, std::uint64_t index, const EnsemblePoint& p, const std::vector<std::string>& keys) {
  Handle g = group_create(points, p.label);
  write_attr<std::uint64_t>(g, "index", index);
  write_attr_string(g, "label", p.label);
  write_attr<std::uint64_t>(g, "replicas", p.replicas);
  write_attr_string(g, "config", p.config_text);
  for (std::size_t a = 0; a < keys.size(); ++a) {
    if (std::isnan(p.values[a]) && p.value_text[a] != "nan")
      write_attr_string(g, keys[a], p.value_text[a]);
    else
      write_attr<double>(g, keys[a], p.values[a]);
  }
  write_dataset<std::uint64_t>(g, "seeds", {p.seeds.size()}, p.seeds);
  write_strings(g, "files", {p.files.size()}, p.files);
  write_strings(g, "species_names", {p.species_names.size()}, p.species_names);
  write_dataset<double>(g, "masses", {p.masses.size()}, p.masses);

  // Observables: the first element owns step and time, the others link to
  // them (as in a run's file).
  Handle obs = ordered_group(g, "observables");
  std::string owner;
  const EnsembleSeries* owner_series = nullptr;
  for (const auto& [name, s] : p.observables) {
    if (s.value.size() != s.std_error.size()) fail("observable " + name + ": value and stderr differ in size");
    Handle e = group_create(obs, name);
    if (owner_series && owner_series->time == s.time && owner_series->step == s.step) {
      for (const char* d : {"step", "time"})
        check_status(H5Lcreate_hard(obs, (owner + "/" + d).c_str(), e, d, H5P_DEFAULT, H5P_DEFAULT),
                     "cannot link " + name + "/" + d);
    } else {
      write_dataset<std::int64_t>(e, "step", {s.step.size()}, s.step);
      write_dataset<double>(e, "time", {s.time.size()}, s.time);
      if (!owner_series) {
        owner = name;
        owner_series = &s;
      }
    }
    write_dataset<double>(e, "value", dims_of(s.shape), s.value);
    write_dataset<double>(e, "stderr", dims_of(s.shape), s.std_error);
  }

  Handle analysis = group_create(g, "analysis");
  {
    const VacfResult& v = p.vacf.mean;
    Handle vg = group_create(analysis, "vacf");
    const std::size_t W = v.waiting_times.size(), K = v.lag.size(), S = v.species;
    write_dataset<double>(vg, "waiting_times", {W}, v.waiting_times);
    write_dataset<double>(vg, "lag", {K}, v.lag);
    write_dataset<std::uint64_t>(vg, "origins", {W}, v.origins_used);
    write_dataset<double>(vg, "raw", {W, K, S}, v.raw);
    write_dataset<double>(vg, "raw_stderr", {W, K, S}, p.vacf.raw_stderr);
    write_dataset<double>(vg, "normalized", {W, K, S}, v.normalized);
    write_dataset<double>(vg, "normalized_stderr", {W, K, S}, p.vacf.normalized_stderr);
    if (!v.paper_form.empty()) {
      write_dataset<double>(vg, "paper_form", {W, K, S}, v.paper_form);
      write_dataset<double>(vg, "paper_form_stderr", {W, K, S}, p.vacf.paper_form_stderr);
    }
  }
  {
    const HeightProfiles& h = p.profiles.mean;
    Handle pg = group_create(analysis, "profiles");
    const std::size_t B = h.z.size(), S = B ? h.density.size() / B : 0;
    write_dataset<double>(pg, "z", {B}, h.z);
    write_dataset<double>(pg, "density", {B, S}, h.density);
    write_dataset<double>(pg, "density_stderr", {B, S}, p.profiles.density_stderr);
    write_dataset<double>(pg, "temperature", {B, S}, h.temperature);
    write_dataset<double>(pg, "temperature_stderr", {B, S}, p.profiles.temperature_stderr);
    write_dataset<double>(pg, "temperature_total", {B}, h.temperature_total);
    write_dataset<double>(pg, "temperature_total_stderr", {B}, p.profiles.temperature_total_stderr);
    write_attr<double>(pg, "bin_width", h.bin_width);
    write_attr<std::uint64_t>(pg, "samples", h.samples);
    write_attr<double>(pg, "fit_T0", h.fit_t0);
    write_attr<double>(pg, "fit_T0_stderr", p.profiles.fit_t0_stderr);
    write_attr<double>(pg, "fit_lambda", h.fit_lambda);
    write_attr<double>(pg, "fit_lambda_stderr", h.fit_lambda_stderr);
  }
}

// ---- Reading -------------------------------------------------------------------

std::string point_path(std::string_view label) { return "/points/" + std::string(label); }

EnsembleSeries read_series_at(hid_t f, const std::string& group) {
  EnsembleSeries s;
  s.step = read_dataset<std::int64_t>(f, group + "/step");
  s.time = read_dataset<double>(f, group + "/time");
  s.value = read_dataset<double>(f, group + "/value", &s.shape);
  s.std_error = read_dataset<double>(f, group + "/stderr");
  return s;
}

void require_point(hid_t f, std::string_view label) {
  if (!link_exists(f, "points/" + std::string(label))) fail("no grid point '" + std::string(label) + "'");
}

EnsembleVacf read_vacf_at(hid_t f, const std::string& point) {
  const std::string g = point + "/analysis/vacf";
  EnsembleVacf v;
  std::vector<std::size_t> shape;
  v.mean.waiting_times = read_dataset<double>(f, g + "/waiting_times");
  v.mean.lag = read_dataset<double>(f, g + "/lag");
  v.mean.origins_used = read_dataset<std::uint64_t>(f, g + "/origins");
  v.mean.raw = read_dataset<double>(f, g + "/raw", &shape);
  v.raw_stderr = read_dataset<double>(f, g + "/raw_stderr");
  v.mean.normalized = read_dataset<double>(f, g + "/normalized");
  v.normalized_stderr = read_dataset<double>(f, g + "/normalized_stderr");
  if (link_exists(f, g.substr(1) + "/paper_form")) {
    v.mean.paper_form = read_dataset<double>(f, g + "/paper_form");
    v.paper_form_stderr = read_dataset<double>(f, g + "/paper_form_stderr");
  }
  v.mean.species = shape.size() == 3 && !v.mean.waiting_times.empty() ? shape[2] : 0;
  return v;
}

EnsembleProfiles read_profiles_at(hid_t f, const std::string& point) {
  const std::string g = point + "/analysis/profiles";
  EnsembleProfiles p;
  p.mean.z = read_dataset<double>(f, g + "/z");
  p.mean.density = read_dataset<double>(f, g + "/density");
  p.density_stderr = read_dataset<double>(f, g + "/density_stderr");
  p.mean.temperature = read_dataset<double>(f, g + "/temperature");
  p.temperature_stderr = read_dataset<double>(f, g + "/temperature_stderr");
  p.mean.temperature_total = read_dataset<double>(f, g + "/temperature_total");
  p.temperature_total_stderr = read_dataset<double>(f, g + "/temperature_total_stderr");
  Handle pg = group_open(f, g);
  p.mean.bin_width = read_attr<double>(pg, "bin_width");
  p.mean.samples = read_attr<std::uint64_t>(pg, "samples");
  p.mean.fit_t0 = read_attr<double>(pg, "fit_T0");
  p.fit_t0_stderr = read_attr<double>(pg, "fit_T0_stderr");
  p.mean.fit_lambda = read_attr<double>(pg, "fit_lambda");
  p.mean.fit_lambda_stderr = read_attr<double>(pg, "fit_lambda_stderr");
  return p;
}

}  // namespace

std::size_t EnsembleSeries::width() const {
  std::size_t w = 1;
  for (std::size_t d = 1; d < shape.size(); ++d) w *= shape[d];
  return w;
}

void write_ensemble(const fs::path& out, const EnsembleOutput& e) {
  QuietErrors quiet;
  Context ctx("cannot write output '" + out.string() + "': ");
  check_output_writable(out);
  const std::size_t P = e.points.size(), A = e.keys.size();
  for (const EnsemblePoint& p : e.points)
    if (p.values.size() != A || p.value_text.size() != A)
      fail("point " + p.label + " has " + std::to_string(p.values.size()) + " values for " + std::to_string(A) +
           " swept keys");
  AtomicFile atomic(out);
  {
    Handle file(check(H5Fcreate(atomic.temp_path().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT),
                      "cannot create " + atomic.temp_path().string()),
                H5Fclose);
    {
      Handle h5md = group_create(file, "/h5md");
      Handle sp = space({2});
      Handle a(check(H5Acreate2(h5md, "version", H5T_STD_I32LE, sp, H5P_DEFAULT, H5P_DEFAULT), "cannot write version"),
               H5Aclose);
      const std::int32_t version[2] = {1, 1};
      check_status(H5Awrite(a, H5T_NATIVE_INT32, version), "cannot write version");
      Handle creator = group_create(h5md, "creator");
      write_attr_string(creator, "name", "granmix");
      write_attr_string(creator, "version", GRANMIX_VERSION);
      Handle author = group_create(h5md, "author");
      const char* user = std::getenv("USER");
      write_attr_string(author, "name", user && *user ? user : "unknown");
    }
    {
      Handle g = group_create(file, "/parameters");
      write_attr_string(g, "config", e.campaign_text);
    }
    {
      Handle g = group_create(file, "/ensemble");
      write_strings(g, "keys", {A}, e.keys);
      std::vector<std::string> labels, text;
      std::vector<double> values;
      std::vector<std::uint64_t> replicas;
      for (const EnsemblePoint& p : e.points) {
        labels.push_back(p.label);
        text.insert(text.end(), p.value_text.begin(), p.value_text.end());
        values.insert(values.end(), p.values.begin(), p.values.end());
        replicas.push_back(p.replicas);
      }
      write_strings(g, "labels", {P}, labels);
      write_strings(g, "value_text", {P, A}, text);
      write_dataset<double>(g, "values", {P, A}, values);
      write_dataset<std::uint64_t>(g, "replicas", {P}, replicas);
      write_dataset<std::uint64_t>(g, "seeds", {e.seeds.size()}, e.seeds);
    }
    {
      Handle points = ordered_group(file, "/points");
      for (std::size_t i = 0; i < P; ++i) {
        write_point(points, i, e.points[i], e.keys);
      }
    }
    Handle g = group_create(file, "/granmix");
    write_attr_string(g, "kind", "ensemble");
    write_attr_string(g, "version", GRANMIX_VERSION);
    write_attr<std::uint64_t>(g, "replicas", e.replicas);
    write_attr<std::uint64_t>(g, "points", P);
    write_attr<std::int32_t>(g, "completed", 1);
    check_status(H5Fflush(file, H5F_SCOPE_GLOBAL), "cannot flush the file");
    g.close("cannot close /granmix");
    file.close("cannot close the file");
  }
  atomic.commit();
}

EnsembleOutput read_ensemble_index(const fs::path& file) {
  QuietErrors quiet;
  Context ctx("cannot read '" + file.string() + "': ");
  Handle f = open_file(file);
  if (!link_exists(f, "granmix")) fail("not a granmix ensemble file (no /granmix)");
  {
    Handle g = group_open(f, "/granmix");
    if (H5Aexists(g, "kind") <= 0 || read_attr_string(g, "kind") != "ensemble")
      fail("not a granmix ensemble file (/granmix kind is not \"ensemble\")");
  }
  EnsembleOutput e;
  e.campaign_text = read_attr_string(Handle(group_open(f, "/parameters")), "config");
  e.keys = read_strings(f, "/ensemble/keys");
  const auto labels = read_strings(f, "/ensemble/labels");
  const auto text = read_strings(f, "/ensemble/value_text");
  const auto values = read_dataset<double>(f, "/ensemble/values");
  const auto replicas = read_dataset<std::uint64_t>(f, "/ensemble/replicas");
  e.seeds = read_dataset<std::uint64_t>(f, "/ensemble/seeds");
  e.replicas = read_attr<std::uint64_t>(Handle(group_open(f, "/granmix")), "replicas");
  const std::size_t A = e.keys.size();
  if (text.size() != labels.size() * A || values.size() != labels.size() * A || replicas.size() != labels.size())
    fail("/ensemble has inconsistent shapes");
  for (std::size_t i = 0; i < labels.size(); ++i) {
    EnsemblePoint p;
    p.label = labels[i];
    p.value_text.assign(text.begin() + static_cast<std::ptrdiff_t>(i * A),
                        text.begin() + static_cast<std::ptrdiff_t>((i + 1) * A));
    p.values.assign(values.begin() + static_cast<std::ptrdiff_t>(i * A),
                    values.begin() + static_cast<std::ptrdiff_t>((i + 1) * A));
    p.replicas = replicas[i];
    const std::string g = point_path(p.label);
    require_point(f, p.label);
    p.seeds = read_dataset<std::uint64_t>(f, g + "/seeds");
    p.files = read_strings(f, g + "/files");
    p.species_names = read_strings(f, g + "/species_names");
    p.masses = read_dataset<double>(f, g + "/masses");
    p.config_text = read_attr_string(Handle(group_open(f, g)), "config");
    e.points.push_back(std::move(p));
  }
  return e;
}

std::vector<std::string> list_ensemble_series(const fs::path& file, std::string_view label) {
  QuietErrors quiet;
  Context ctx("cannot read '" + file.string() + "': ");
  Handle f = open_file(file);
  require_point(f, label);
  return list_links(f, point_path(label) + "/observables");
}

EnsembleSeries read_ensemble_series(const fs::path& file, std::string_view label, std::string_view name) {
  QuietErrors quiet;
  Context ctx("cannot read '" + file.string() + "': ");
  Handle f = open_file(file);
  require_point(f, label);
  const std::string g = point_path(label) + "/observables/" + std::string(name);
  if (!link_exists(f, g.substr(1)))
    fail("no observable '" + std::string(name) + "' at grid point '" + std::string(label) + "'");
  return read_series_at(f, g);
}

EnsembleVacf read_ensemble_vacf(const fs::path& file, std::string_view label) {
  QuietErrors quiet;
  Context ctx("cannot read '" + file.string() + "': ");
  Handle f = open_file(file);
  require_point(f, label);
  return read_vacf_at(f, point_path(label));
}

EnsembleProfiles read_ensemble_profiles(const fs::path& file, std::string_view label) {
  QuietErrors quiet;
  Context ctx("cannot read '" + file.string() + "': ");
  Handle f = open_file(file);
  require_point(f, label);
  return read_profiles_at(f, point_path(label));
}

EnsembleOutput read_ensemble(const fs::path& file) {
  EnsembleOutput e = read_ensemble_index(file);
  QuietErrors quiet;
  Context ctx("cannot read '" + file.string() + "': ");
  Handle f = open_file(file);
  for (EnsemblePoint& p : e.points) {
    const std::string g = point_path(p.label);
    for (const std::string& name : list_links(f, g + "/observables"))
      p.observables.emplace_back(name, read_series_at(f, g + "/observables/" + name));
    p.vacf = read_vacf_at(f, g);
    p.profiles = read_profiles_at(f, g);
  }
  return e;
}

}  // namespace granmix::io
