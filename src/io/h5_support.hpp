// Internal HDF5 plumbing shared by h5_writer.cpp and ensemble_writer.cpp (not
// part of the public API): RAII handles, error handling (failures become an
// OutputError prefixed with the current ContextGuard text, plus HDF5's
// innermost message), C++ -> HDF5 type traits, and small dataset/attribute
// read and write helpers. Uses the HDF5 C API.
#pragma once

#include <hdf5.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/version.hpp"


namespace granmix::io::h5 {

// ---------------------------------------------------------------------------
// Error handling: HDF5 calls return negative ids/status on failure and push
// onto an error stack; we turn that into an OutputError with the innermost
// description, and keep HDF5 from printing the stack itself.

// The first entry a walk visits: walked upward, the innermost one, where
// the cause is named (a full disk: "... errno = 28, error message = 'No
// space left on device'"), not the API's "unable to flush ...".
inline herr_t innermost(unsigned n, const H5E_error2_t* e, void* out) {
  if (n == 0 && e && e->desc) *static_cast<std::string*>(out) = e->desc;
  return 0;
}

// A system call's failure as HDF5 reports it ("file write failed: time = ...,
// errno = 28, error message = 'No space left on device', buf = ...") cut to
// its what and why ("file write failed: No space left on device").
inline std::string condensed(const std::string& desc) {
  const std::string key = "error message = '";
  const std::size_t at = desc.find(key), colon = desc.find(':');
  if (at == std::string::npos || colon == std::string::npos || colon > at) return desc;
  const std::size_t from = at + key.size(), to = desc.find('\'', from);
  return desc.substr(0, colon) + ": " + desc.substr(from, to == std::string::npos ? std::string::npos : to - from);
}

// Innermost message of the error stack, which is cleared.
inline std::string h5_error_text() {
  std::string s;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost, &s);
  H5Eclear2(H5E_DEFAULT);
  return condensed(s);
}

// Silences HDF5's automatic error printing for its lifetime.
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
inline thread_local std::string g_context;

// Sets g_context for its lifetime.
struct ContextGuard {
  explicit ContextGuard(std::string c) : saved(std::move(g_context)) { g_context = std::move(c); }
  ~ContextGuard() { g_context = std::move(saved); }
  std::string saved;
};

// What every entry point holds: quiet HDF5 errors and a message context.
struct Scope {
  explicit Scope(std::string context) : ctx(std::move(context)) {}
  QuietErrors quiet;
  ContextGuard ctx;
};

// Scope of a writer of `out`, which must be writable (check_output_writable).
struct WriteScope : Scope {
  explicit WriteScope(const std::filesystem::path& out) : Scope("cannot write output '" + out.string() + "': ") {
    check_output_writable(out);
  }
};

[[noreturn]] inline void fail(const std::string& what) {
  std::string detail = h5_error_text();
  std::string msg = g_context + what;
  if (!detail.empty()) msg += " (HDF5: " + detail + ")";
  throw OutputError(msg);
}

inline hid_t check(hid_t id, const std::string& what) {
  if (id < 0) fail(what);
  return id;
}

inline void check_status(herr_t s, const std::string& what) {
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
  // Give up ownership: the caller closes the id.
  hid_t release() {
    const hid_t id = id_;
    id_ = -1;
    return id;
  }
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

inline Handle group_create(hid_t loc, const std::string& name) {
  return {check(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                "cannot create group " + name),
          H5Gclose};
}

inline Handle group_open(hid_t loc, const std::string& name) {
  return {check(H5Gopen2(loc, name.c_str(), H5P_DEFAULT), "no group " + name), H5Gclose};
}

inline Handle scalar_space() { return {check(H5Screate(H5S_SCALAR), "cannot create dataspace"), H5Sclose}; }

// A simple dataspace (scalar when `dims` is empty); `extensible`: the first
// axis is unlimited.
inline Handle simple_space(const std::vector<hsize_t>& dims, bool extensible = false) {
  if (dims.empty()) return scalar_space();
  std::vector<hsize_t> max = dims;
  if (extensible) max[0] = H5S_UNLIMITED;
  return {check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max.data()),
                "cannot create dataspace"),
          H5Sclose};
}

inline Handle vl_string_type() {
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

inline std::size_t product(const std::vector<hsize_t>& dims) {
  return std::accumulate(dims.begin(), dims.end(), std::size_t{1},
                         [](std::size_t a, hsize_t b) { return a * static_cast<std::size_t>(b); });
}

// Values per row of an array of `shape` (all axes but the first, time).
inline std::size_t row_width(const std::vector<std::size_t>& shape) {
  std::size_t w = 1;
  for (std::size_t d = 1; d < shape.size(); ++d) w *= shape[d];
  return w;
}

// ---------------------------------------------------------------------------
// Writing.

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

// What a numeric dataset holds, written beside it as the attributes `unit`
// (H5MD's units module; the strings of io/units.hpp) and `description` (one
// line for a reader of the file). docs/file-format.md lists every dataset
// with the same unit, and a test holds the two together.
struct Quantity {
  std::string_view unit;
  std::string_view description;
};

void write_attr_string(hid_t loc, const std::string& name, const std::string& value);

// A scalar attribute of fixed-length ASCII text, as H5MD asks for `unit`
// (h5py reads it as bytes).
inline void write_attr_ascii(hid_t loc, const std::string& name, const std::string& value) {
  Handle type(check(H5Tcopy(H5T_C_S1), "cannot create string type"), H5Tclose);
  check_status(H5Tset_size(type, std::max<std::size_t>(1, value.size())), "cannot create string type");
  check_status(H5Tset_cset(type, H5T_CSET_ASCII), "cannot create string type");
  Handle space = scalar_space();
  Handle a(check(H5Acreate2(loc, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                 "cannot create attribute " + name),
           H5Aclose);
  std::string padded = value;
  padded.resize(std::max<std::size_t>(1, value.size()), '\0');
  check_status(H5Awrite(a, type, padded.data()), "cannot write attribute " + name);
}

// The attributes of `q` on `ds`; no `unit` when q.unit is empty (a table
// whose columns differ in unit says so in its description).
inline void describe(hid_t ds, const Quantity& q) {
  if (!q.unit.empty()) write_attr_ascii(ds, "unit", std::string(q.unit));
  write_attr_string(ds, "description", std::string(q.description));
}

// Creates and writes a whole dataset holding `q`; returns it open (for more
// attributes).
template <class T>
Handle write_dataset(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims,
                     const std::vector<T>& data, const Quantity& q, bool time_axis = false) {
  if (data.size() != product(dims))
    fail("internal error: dataset " + name + " has " + std::to_string(data.size()) +
         " values for " + std::to_string(product(dims)));
  Handle ds = create_dataset<T>(loc, name, dims, time_axis);
  if (!data.empty())
    check_status(H5Dwrite(ds, H5Types<T>::mem(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()),
                 "cannot write dataset " + name);
  describe(ds, q);
  return ds;
}

// A dataset of strings, of shape `dims` (default: 1-D, v.size()).
inline void write_strings_dataset(hid_t loc, const std::string& name, const std::vector<std::string>& v,
                                  std::vector<hsize_t> dims = {}) {
  if (dims.empty()) dims = {v.size()};
  if (v.size() != product(dims)) fail("internal error: dataset " + name + " has the wrong size");
  Handle type = vl_string_type();
  Handle space = simple_space(dims);
  Handle ds(check(H5Dcreate2(loc, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                  "cannot create dataset " + name),
            H5Dclose);
  std::vector<const char*> ptrs;
  for (const std::string& s : v) ptrs.push_back(s.c_str());
  if (!v.empty())
    check_status(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()),
                 "cannot write dataset " + name);
}

// Creates (truncates) the HDF5 file `path`.
inline Handle create_file(const std::filesystem::path& path) {
  return {check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "cannot create " + path.string()),
          H5Fclose};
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

inline void write_attr_string(hid_t loc, const std::string& name, const std::string& value) {
  Handle type = vl_string_type();
  Handle space = scalar_space();
  Handle a(check(H5Acreate2(loc, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                 "cannot create attribute " + name),
           H5Aclose);
  const char* p = value.c_str();
  check_status(H5Awrite(a, type, &p), "cannot write attribute " + name);
}

inline void write_attr_strings(hid_t loc, const std::string& name, const std::vector<std::string>& values) {
  Handle type = vl_string_type();
  Handle space = simple_space({values.size()});
  Handle a(check(H5Acreate2(loc, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                 "cannot create attribute " + name),
           H5Aclose);
  std::vector<const char*> ptrs;
  for (const std::string& s : values) ptrs.push_back(s.c_str());
  check_status(H5Awrite(a, type, ptrs.data()), "cannot write attribute " + name);
}

// What each symbol of io/units.hpp stands for, as the attributes of
// /h5md/modules/units say it (a run's file adds what its config made them).
inline std::vector<std::pair<std::string, std::string>> default_unit_notes() {
  return {
      {"sigma", "length: the unit of the config's species diameters"},
      {"m0", "mass: the unit of the config's species masses"},
      {"t0", "time: the unit of the config's times and frequencies, t0 = sigma sqrt(m0 / T0)"},
      {"T0", "energy and temperature (k_B = 1): m0 sigma^2 / t0^2, the unit of run.initial_temperature"},
  };
}

// The H5MD 1.1 header: /h5md with version, creator and author, and the units
// module (H5MD's /h5md/modules/units) naming granmix's unit system with a
// note on each symbol.
inline void write_h5md(hid_t file, const std::vector<std::pair<std::string, std::string>>& unit_notes) {
  Handle h5md = group_create(file, "/h5md");
  write_attr_array<std::int32_t>(h5md, "version", {1, 1});
  Handle creator = group_create(h5md, "creator");
  write_attr_string(creator, "name", "granmix");
  write_attr_string(creator, "version", version_text());
  Handle author = group_create(h5md, "author");
  const char* user = std::getenv("USER");
  write_attr_string(author, "name", user && *user ? user : "unknown");
  Handle modules = group_create(h5md, "modules");
  Handle units = group_create(modules, "units");
  write_attr_array<std::int32_t>(units, "version", {1, 0});
  write_attr_ascii(units, "system", "granmix");
  for (const auto& [symbol, note] : unit_notes) write_attr_string(units, symbol, note);
}

// ---------------------------------------------------------------------------
// Reading.

// Whether `file` holds HDF5's signature where the format puts it: at byte 0,
// or at 512, 1024, 2048, ... after a user block.
inline bool has_hdf5_signature(const std::filesystem::path& file, std::uintmax_t size) {
  static constexpr char kSignature[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
  std::ifstream in(file, std::ios::binary);
  for (std::uintmax_t at = 0; in && at + 8 <= size; at = at ? 2 * at : 512) {
    char head[8] = {};
    in.seekg(static_cast<std::streamoff>(at));
    if (!in.read(head, 8)) return false;
    if (std::equal(head, head + 8, kSignature)) return true;
  }
  return false;
}

// Why HDF5 could not open `file` (`hdf5`: its innermost message): empty, an
// HDF5 file cut short or damaged (a copy that stopped part way), or not HDF5.
inline std::string why_not_hdf5(const std::filesystem::path& file, const std::string& hdf5) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (ec) return "cannot open it (" + ec.message() + ")";
  if (size == 0) return "it is empty (0 bytes)";
  if (has_hdf5_signature(file, size))
    return "an HDF5 file that is truncated or damaged (" + std::to_string(size) +
           " bytes; a copy cut short?): HDF5 says: " + hdf5;
  return "not an HDF5 file (it does not start with HDF5's signature)";
}

inline Handle open_for_reading(const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) {
    const std::filesystem::path ensemble = file / "ensemble.h5";
    throw OutputError("cannot read '" + file.string() + "': it is a directory" +
                      (std::filesystem::is_regular_file(ensemble, ec)
                           ? " (a campaign's? its ensemble is '" + ensemble.string() + "')"
                           : ""));
  }
  if (!std::filesystem::is_regular_file(file, ec))
    throw OutputError("cannot read '" + file.string() + "': no such file");
  const hid_t id = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) {
    std::string deepest;  // e.g. "truncated file: eof = ..., stored_eof = ..."
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost, &deepest);
    H5Eclear2(H5E_DEFAULT);
    throw OutputError("cannot read '" + file.string() + "': " + why_not_hdf5(file, deepest));
  }
  return {id, H5Fclose};
}

// Whether the link `path` exists below `loc`.
inline bool exists(hid_t loc, const std::string& path) {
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

// Whether `path` below `loc` is a dataset (not a group; false when missing).
inline bool is_dataset(hid_t loc, const std::string& path) {
  if (!exists(loc, path)) return false;
  const hid_t id = H5Oopen(loc, path.c_str(), H5P_DEFAULT);
  if (id < 0) {
    h5_error_text();
    return false;
  }
  const bool dataset = H5Iget_type(id) == H5I_DATASET;
  H5Oclose(id);
  return dataset;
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

inline std::vector<std::string> read_strings_dataset(hid_t loc, const std::string& name) {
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

// A scalar text attribute, variable-length (granmix's own) or fixed-length
// (H5MD's `unit`).
inline std::string read_attr_string(hid_t loc, const std::string& name) {
  Handle a(check(H5Aopen(loc, name.c_str(), H5P_DEFAULT), "no attribute " + name), H5Aclose);
  Handle stored(check(H5Aget_type(a), "cannot read attribute " + name), H5Tclose);
  if (H5Tget_class(stored) == H5T_STRING && H5Tis_variable_str(stored) == 0) {
    std::string s(H5Tget_size(stored), '\0');
    check_status(H5Aread(a, stored, s.data()), "cannot read attribute " + name);
    s.resize(std::min(s.size(), s.find('\0')));
    return s;
  }
  Handle type = vl_string_type();
  char* p = nullptr;
  check_status(H5Aread(a, type, &p), "cannot read attribute " + name);
  std::string s = p ? p : "";
  if (p) H5free_memory(p);
  return s;
}

}  // namespace granmix::io::h5
