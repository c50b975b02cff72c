// DIR/ensemble.h5: writer and readers. See ensemble_writer.hpp.
// HDF5 C API, through the helpers shared with h5_writer.cpp (h5_support.hpp).
#include "io/ensemble_writer.hpp"

#include "io/h5_support.hpp"
#include "io/version.hpp"
#include "io/h5_writer.hpp"
#include "io/quantities.hpp"
#include "io/units.hpp"

#include <hdf5.h>

#include <cmath>
#include <cstdlib>
#include <numeric>

namespace granmix::io {

namespace fs = std::filesystem;

namespace {

using namespace h5;
namespace q = quantity;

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

constexpr Quantity kSeeds{unit::kNumber, "run.seed of each replica, the same at every point"};
constexpr Quantity kMeanStep{unit::kNumber, "the replicas' mean step (events run since the start), rounded"};

// `name` (the mean over the replicas, holding `what`) and `name`_stderr
// beside it; `species`: the names, for a table with species axes.
void mean_and_error(hid_t g, const std::string& name, const std::vector<hsize_t>& dims, const std::vector<double>& mean,
                    const std::vector<double>& error, const Quantity& what, const std::vector<std::string>& species) {
  const std::string error_text = "one standard error of " + name + " over the replicas (NaN for one replica)";
  Handle m = write_dataset<double>(g, name, dims, mean, what);
  Handle e = write_dataset<double>(g, name + "_stderr", dims, error, {what.unit, error_text});
  if (!species.empty()) {
    write_attr_strings(m, "species", species);
    write_attr_strings(e, "species", species);
  }
}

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
  write_dataset<std::uint64_t>(g, "seeds", {p.seeds.size()}, p.seeds, kSeeds);
  write_strings_dataset(g, "files", p.files, {p.files.size()});
  write_strings_dataset(g, "species_names", p.species_names, {p.species_names.size()});
  write_attr_strings(write_dataset<double>(g, "masses", {p.masses.size()}, p.masses, q::kMasses), "species",
                     p.species_names);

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
      write_dataset<std::int64_t>(e, "step", {s.step.size()}, s.step, kMeanStep);
      write_dataset<double>(e, "time", {s.time.size()}, s.time, q::kTime);
      if (!owner_series) {
        owner = name;
        owner_series = &s;
      }
    }
    const std::string mean = "mean over the replicas of: " + s.description;
    const std::string error = "one standard error of value over the replicas (NaN for one replica)";
    Handle value = write_dataset<double>(e, "value", dims_of(s.shape), s.value, {s.unit, mean});
    Handle std_error = write_dataset<double>(e, "stderr", dims_of(s.shape), s.std_error, {s.unit, error});
    if (s.per_species) {
      write_attr_strings(value, "species", p.species_names);
      write_attr_strings(std_error, "species", p.species_names);
    }
  }

  Handle analysis = group_create(g, "analysis");
  {
    const VacfResult& v = p.vacf.mean;
    Handle vg = group_create(analysis, "vacf");
    const std::size_t W = v.waiting_times.size(), K = v.lag.size(), S = v.species;
    write_dataset<double>(vg, "waiting_times", {W}, v.waiting_times, q::kWaitingTimes);
    write_dataset<double>(vg, "lag", {K}, v.lag, q::kLag);
    write_dataset<std::uint64_t>(vg, "origins", {W}, v.origins_used, q::kVacfOrigins);
    mean_and_error(vg, "raw", {W, K, S}, v.raw, p.vacf.raw_stderr, q::kVacfRaw, p.species_names);
    mean_and_error(vg, "normalized", {W, K, S}, v.normalized, p.vacf.normalized_stderr, q::kVacfNormalized,
                   p.species_names);
    if (!v.paper_form.empty())
      mean_and_error(vg, "paper_form", {W, K, S}, v.paper_form, p.vacf.paper_form_stderr, q::kVacfPaperForm,
                     p.species_names);
  }
  {
    const HeightProfiles& h = p.profiles.mean;
    Handle pg = group_create(analysis, "profiles");
    const std::size_t B = h.z.size(), S = B ? h.density.size() / B : 0;
    write_dataset<double>(pg, "z", {B}, h.z, q::kProfileZ);
    mean_and_error(pg, "density", {B, S}, h.density, p.profiles.density_stderr, q::kProfileDensity, p.species_names);
    mean_and_error(pg, "temperature", {B, S}, h.temperature, p.profiles.temperature_stderr, q::kProfileTemperature,
                   p.species_names);
    mean_and_error(pg, "temperature_total", {B}, h.temperature_total, p.profiles.temperature_total_stderr,
                   q::kProfileTemperatureTotal, {});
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
  Handle value(check(H5Dopen2(f, (group + "/value").c_str(), H5P_DEFAULT), "no dataset " + group + "/value"),
               H5Dclose);
  if (H5Aexists(value, "unit") > 0) {
    s.unit = read_attr_string(value, "unit");
    s.per_species = H5Aexists(value, "species") > 0;
  } else {  // an ensemble of an older layout
    const SeriesQuantity known = observable_quantity(group.substr(group.rfind('/') + 1));
    s.unit = known.unit;
    s.per_species = known.per_species;
  }
  s.description = observable_quantity(group.substr(group.rfind('/') + 1)).description;
  return s;
}

void require_point(hid_t f, std::string_view label) {
  if (!exists(f, "points/" + std::string(label))) fail("no grid point '" + std::string(label) + "'");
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
  if (exists(f, g.substr(1) + "/paper_form")) {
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

std::size_t EnsembleSeries::width() const { return h5::row_width(shape); }

void write_ensemble(const fs::path& out, const EnsembleOutput& e) {
  WriteScope scope(out);
  const std::size_t P = e.points.size(), A = e.keys.size();
  for (const EnsemblePoint& p : e.points)
    if (p.values.size() != A || p.value_text.size() != A)
      fail("point " + p.label + " has " + std::to_string(p.values.size()) + " values for " + std::to_string(A) +
           " swept keys");
  AtomicFile atomic(out);
  {
    Handle file = create_file(atomic.temp_path());
    write_h5md(file, default_unit_notes());
    {
      Handle g = group_create(file, "/parameters");
      write_attr_string(g, "config", e.campaign_text);
    }
    {
      Handle g = group_create(file, "/ensemble");
      write_strings_dataset(g, "keys", e.keys, {A});
      std::vector<std::string> labels, text;
      std::vector<double> values;
      std::vector<std::uint64_t> replicas;
      for (const EnsemblePoint& p : e.points) {
        labels.push_back(p.label);
        text.insert(text.end(), p.value_text.begin(), p.value_text.end());
        values.insert(values.end(), p.values.begin(), p.values.end());
        replicas.push_back(p.replicas);
      }
      write_strings_dataset(g, "labels", labels, {P});
      write_strings_dataset(g, "value_text", text, {P, A});
      write_dataset<double>(g, "values", {P, A}, values,
                            {"", "each point's swept values as numbers (NaN for text), [point][key], each in its "
                                 "key's unit"});
      write_dataset<std::uint64_t>(g, "replicas", {P}, replicas, {unit::kNumber, "replicas averaged at each point"});
      write_dataset<std::uint64_t>(g, "seeds", {e.seeds.size()}, e.seeds, kSeeds);
    }
    {
      Handle points = ordered_group(file, "/points");
      for (std::size_t i = 0; i < P; ++i) {
        write_point(points, i, e.points[i], e.keys);
      }
    }
    Handle g = group_create(file, "/granmix");
    write_attr_string(g, "kind", "ensemble");
    write_attr_string(g, "version", io::version_text());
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
  Scope scope("cannot read '" + file.string() + "': ");
  Handle f = open_for_reading(file);
  if (!exists(f, "granmix")) fail("not a granmix ensemble file (no /granmix)");
  {
    Handle g = group_open(f, "/granmix");
    if (H5Aexists(g, "kind") <= 0 || read_attr_string(g, "kind") != "ensemble")
      fail("not a granmix ensemble file (/granmix kind is not \"ensemble\")");
  }
  EnsembleOutput e;
  e.campaign_text = read_attr_string(Handle(group_open(f, "/parameters")), "config");
  e.keys = read_strings_dataset(f, "/ensemble/keys");
  const auto labels = read_strings_dataset(f, "/ensemble/labels");
  const auto text = read_strings_dataset(f, "/ensemble/value_text");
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
    p.files = read_strings_dataset(f, g + "/files");
    p.species_names = read_strings_dataset(f, g + "/species_names");
    p.masses = read_dataset<double>(f, g + "/masses");
    p.config_text = read_attr_string(Handle(group_open(f, g)), "config");
    e.points.push_back(std::move(p));
  }
  return e;
}

std::vector<std::string> list_ensemble_series(const fs::path& file, std::string_view label) {
  Scope scope("cannot read '" + file.string() + "': ");
  Handle f = open_for_reading(file);
  require_point(f, label);
  return list_links(f, point_path(label) + "/observables");
}

EnsembleSeries read_ensemble_series(const fs::path& file, std::string_view label, std::string_view name) {
  Scope scope("cannot read '" + file.string() + "': ");
  Handle f = open_for_reading(file);
  require_point(f, label);
  const std::string g = point_path(label) + "/observables/" + std::string(name);
  if (!exists(f, g.substr(1)))
    fail("no observable '" + std::string(name) + "' at grid point '" + std::string(label) + "'");
  return read_series_at(f, g);
}

EnsembleVacf read_ensemble_vacf(const fs::path& file, std::string_view label) {
  Scope scope("cannot read '" + file.string() + "': ");
  Handle f = open_for_reading(file);
  require_point(f, label);
  return read_vacf_at(f, point_path(label));
}

EnsembleProfiles read_ensemble_profiles(const fs::path& file, std::string_view label) {
  Scope scope("cannot read '" + file.string() + "': ");
  Handle f = open_for_reading(file);
  require_point(f, label);
  return read_profiles_at(f, point_path(label));
}

EnsembleOutput read_ensemble(const fs::path& file) {
  EnsembleOutput e = read_ensemble_index(file);
  Scope scope("cannot read '" + file.string() + "': ");
  Handle f = open_for_reading(file);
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
