// HDF5 (H5MD 1.1) output of a run, and readers. See h5_writer.hpp and, for
// users, docs/file-format.md. Uses the HDF5 C API: small, explicit, and with
// no exceptions of its own.
#include "io/h5_writer.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <numeric>
#include <type_traits>

#include "granmix/parameters.hpp"
#include "io/config.hpp"
#include "io/h5_support.hpp"
#include "io/version.hpp"
#include "io/quantities.hpp"
#include "io/units.hpp"

namespace granmix::io {

namespace fs = std::filesystem;

namespace {

using namespace h5;
namespace u = unit;
namespace q = quantity;

// ---------------------------------------------------------------------------
// What a sample and the final counters hold, by the names the file gives
// them, with their units and a line on each: the writer writes and read_run
// reads back these lists. A new observable is one row here (and one in
// docs/file-format.md, which a test checks against a written file).

struct SpeciesSeries {  // /observables/<name>, [n][S] (or [n][S][k] for k values a species)
  const char* name;
  std::vector<double> Sample::*member;
  Quantity what;
  std::size_t values = 1;  // k, the values a species
};
constexpr SpeciesSeries kSpeciesSeries[] = {
    {"kinetic_energy", &Sample::kinetic_energy, {u::kEnergy, "per species: the sum of m v^2 / 2 over its particles"}},
    {"temperature", &Sample::temperature, {u::kEnergy, "per species: T_a = m_a <v^2>_a / 3 (k_B = 1)"}},
    {"mean_square_velocity", &Sample::mean_square_velocity,
     {u::kVelocitySquared, "per species: <v^2>_a / 3, the paper's mass-free temperature"}},
};
// Segregation series of a vibrated box, read back where present.
constexpr SpeciesSeries kHeightSeries[] = {
    {"mean_height", &Sample::mean_height,
     {u::kLength, "vibrated box: per species, <z - z_b>_a, the mean height of its centres above the plate's "
                  "surface (its centre-of-mass height); NaN for a species without particles"}},
    {"height_spread", &Sample::height_spread,
     {u::kLength, "vibrated box: per species, the standard deviation of z - z_b over its particles"}},
};
constexpr Quantity kHeightRatio{u::kNumber,
                                "vibrated box: <z - z_b>_0 / <z - z_b>_1, the first two species' centre-of-mass "
                                "heights' ratio; NaN with one species or a species without particles"};

// The shape of each species' velocity distribution (docs/model.md), read
// back where present (files written before them have none).
constexpr SpeciesSeries kDistributionSeries[] = {
    {"sonine_a2", &Sample::sonine_a2,
     {u::kNumber, "per species: the Sonine coefficient a2 = (3/5) <v^4>_a / <v^2>_a^2 - 1 of its velocity "
                  "distribution (0 for a Maxwellian); NaN for a species without particles"}},
    {"velocity_kurtosis", &Sample::velocity_kurtosis,
     {u::kNumber, "per species: the kurtosis <v_d^4>_a / <v_d^2>_a^2 of the velocity components, the three "
                  "pooled (3 for a Maxwellian); NaN for a species without particles"}},
    {"velocity_distribution", &Sample::velocity_distribution,
     {u::kNumber, "per species: probability density of a velocity component c_d = v_d / sqrt(2 T_a / m_a) (the "
                  "three pooled) on 50 bins of width 0.2 from -5 to 5 (Maxwellian: exp(-c^2) / sqrt(pi))"},
     velocity_bins::kComponentBins},
    {"speed_distribution", &Sample::speed_distribution,
     {u::kNumber, "per species: probability density of |c| = |v| / sqrt(2 T_a / m_a) on 25 bins of width 0.2 "
                  "from 0 to 5 (Maxwellian: 4 c^2 exp(-c^2) / sqrt(pi))"},
     velocity_bins::kSpeedBins},
};

// Each species' mean-square displacement since tau = 0 (docs/model.md),
// read back where present.
constexpr SpeciesSeries kDisplacementSeries[] = {
    {"mean_square_displacement", &Sample::mean_square_displacement,
     {u::kArea, "per species: <|r_i(tau) - r_i(0)|^2>_a of the unwrapped positions since tau = 0, over x, y, z in a "
                "periodic box and over x, y in a vibrated one; NaN before tau = 0 and for a species without particles"}},
};

// Rough spheres' series that read_run reads back (the writer also writes
// rotational_energy_total and rotational_temperature_ratio, derived from these).
constexpr SpeciesSeries kRotationSeries[] = {
    {"rotational_energy", &Sample::rotational_energy,
     {u::kEnergy, "per species: the sum of I w^2 / 2 over its particles (rough spheres)"}},
    {"rotational_temperature", &Sample::rotational_temperature,
     {u::kEnergy, "per species: T_rot,a = I_a <w^2>_a / 3 (rough spheres)"}},
};
constexpr Quantity kRotationalEnergyTotal{u::kEnergy, "the sum of rotational_energy over the species"};
constexpr Quantity kRotationalTemperatureRatio{
    u::kNumber, "per species: T_rot,a / T_a; NaN where T_a = 0"};

struct SampleValue {  // /observables/<name>, [n]
  const char* name;
  double Sample::*member;
  Quantity what;
};
constexpr SampleValue kSampleValues[] = {
    {"temperature_ratio", &Sample::temperature_ratio,
     {u::kNumber, "T_0 / T_1 of the first two species; NaN with one species, a species without particles, or T_1 = 0"}},
    {"cooling_rate", &Sample::cooling_rate,
     {u::kRate, "measured collisional cooling rate: energy lost in pair collisions since the sample before, "
                "per unit time, over the kinetic energy; 0 at the first sample"}},
    {"enskog_cooling_rate", &Sample::enskog_cooling_rate,
     {u::kRate, "Enskog cooling rate (Garzo-Dufty) of a homogeneous mixture at the measured T_a and the box's "
                "mean densities"}},
    {"potential_energy", &Sample::potential_energy, {u::kEnergy, "sum of m g z over the particles (0 without gravity)"}},
    {"plate_height", &Sample::plate_height, {u::kLength, "height z_b of the plate's surface (0 in a periodic box)"}},
    {"plate_velocity", &Sample::plate_velocity, {u::kVelocity, "velocity v_b of the plate (0 in a periodic box)"}},
};

// A count, as the time series /observables/<series> and as the attribute
// <attribute> of /granmix/counters. `optional`: older files may lack it.
struct CountField {
  const char* series;
  const char* attribute;
  std::uint64_t Counters::*member;
  const char* description;
  bool optional = false;
};
constexpr CountField kCounts[] = {
    {"collisions", "pair_collisions", &Counters::pair_collisions, "pair collisions since the start of the run"},
    {"plate_contacts", "plate_contacts", &Counters::plate_contacts, "contacts with the plate since the start"},
    {"lid_contacts", "lid_contacts", &Counters::lid_contacts, "contacts with the lid since the start"},
    {"tc_activations", "tc_activations", &Counters::tc_activations,
     "collisions (pair and wall) the TC model made elastic since the start"},
    {"tc_wall_activations", "tc_wall_activations", &Counters::tc_wall_activations,
     "the plate and lid contacts among tc_activations", true},
    {"kick_reversals", "kick_reversals", &Counters::kick_reversals,
     "velocity-kick plate contacts that would have sent a particle into the plate (reversed instead)"},
    {"rides", "rides", &Counters::rides,
     "rides on the plate since the start: a grain that came to rest on it rides it (one grain may ride many times)",
     true},
    {"takeoffs", "takeoffs", &Counters::takeoffs,
     "rides ended by the plate pulling away faster than gravity, since the start", true},
    {"cell_crossings", "cell_crossings", &Counters::cell_crossings, "neighbour-grid cell crossings since the start"},
    {"events", "events", &Counters::events, "events run since the start, stale ones included (the step)"},
    {"stale_events", "stale_events", &Counters::stale_events, "events found invalid when their turn came"},
};

// An energy sum of the counters, under the same name in both places.
struct CounterSum {
  const char* name;
  double Counters::*member;
  Quantity what;
};
constexpr CounterSum kCounterSums[] = {
    {"energy_injected", &Counters::energy_injected,
     {u::kEnergy, "work done by the plate since the start, net of the losses in wall contacts"}},
    {"energy_dissipated", &Counters::energy_dissipated,
     {u::kEnergy, "energy lost in inelastic pair and wall collisions since the start"}},
    {"pair_energy_dissipated", &Counters::pair_energy_dissipated,
     {u::kEnergy, "the part of energy_dissipated lost in pair collisions"}},
    {"virial", &Counters::virial,
     {u::kVirial, "sum over pair collisions of sigma_ij |J| (J the impulse); elastic gas: p = n T + virial / (3 V t)"}},
};

constexpr Quantity kMomentum{u::kMomentum, "total momentum (x, y, z)"};
constexpr Quantity kKineticEnergyTotal{u::kEnergy, "the sum of kinetic_energy over the species"};
constexpr Quantity kCollisionsByPair{
    u::kNumber,
    "pair collisions between species a (row) and b (column) since the start; symmetric: an a-b collision "
    "(a != b) counts in [a][b] and in [b][a], so the total is the diagonal plus the upper triangle"};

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

// The /h5md/modules/units notes of a run: what each symbol is, and what the
// config's numbers made it.
std::vector<std::pair<std::string, std::string>> unit_notes(const Spec& spec) {
  auto notes = default_unit_notes();
  if (spec.system.species.empty()) return notes;
  const SpeciesSpec& first = spec.system.species.front();
  notes[0].second += "; in this run species '" + first.name + "' has diameter " + shortest_text(first.diameter);
  notes[1].second += "; in this run species '" + first.name + "' has mass " + shortest_text(first.mass);
  notes[3].second += "; this run started at initial_temperature = " + shortest_text(spec.run.initial_temperature);
  return notes;
}

// ---------------------------------------------------------------------------
// Writing.

class RunWriter {
 public:
  RunWriter(hid_t file, const RunOutput& r)
      : file_(file), r_(r), S_(r.spec.system.species.size()), n_(r.samples.size()) {
    for (const SpeciesSpec& s : r.spec.system.species) names_.push_back(s.name);
  }

  void write_all() {
    write_h5md(file_, unit_notes(r_.spec));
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
  // The attribute `species` (the names, in index order) of a dataset with
  // one or more axes over the species.
  void label_species(hid_t ds) { write_attr_strings(ds, "species", names_); }

  // Hard links `step` and `time` in group g to those of the element `from`.
  void link_step_time(hid_t g, const std::string& from, const std::string& to) {
    for (const char* d : {"step", "time"})
      check_status(H5Lcreate_hard(file_, (from + "/" + d).c_str(), g, d, H5P_DEFAULT, H5P_DEFAULT),
                   "cannot link " + to + "/" + d);
  }

  // The time axis of the elements under one group: step and time, written by
  // the first element, hard links in the others.
  struct Clock {
    std::string path;  // of the group holding the elements
    std::vector<std::int64_t> step;
    std::vector<double> time;
    std::string owner;  // the element that holds step and time
  };

  // step and time of group g: the clock's own datasets the first time, then links.
  void write_step_time(hid_t g, Clock& clock, const std::string& name) {
    if (!clock.owner.empty()) {
      link_step_time(g, clock.owner, clock.path + "/" + name);
      return;
    }
    write_dataset(g, "step", {clock.step.size()}, clock.step, q::kStep, true);
    write_dataset(g, "time", {clock.time.size()}, clock.time, q::kTime, true);
    clock.owner = clock.path + "/" + name;
  }

  // One H5MD time-dependent element: group `name` with step, time and value
  // [n](value_dims) holding `what`; `per_species`: value_dims[0] (and
  // value_dims[1] for a pair table) run over the species.
  template <class T>
  void element(hid_t parent, Clock& clock, const std::string& name, std::vector<hsize_t> value_dims,
               const std::vector<T>& value, const Quantity& what, bool per_species) {
    Handle g = group_create(parent, name);
    write_step_time(g, clock, name);
    value_dims.insert(value_dims.begin(), clock.time.size());
    Handle ds = write_dataset(g, "value", value_dims, value, what, true);
    if (per_species) label_species(ds);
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
    Clock clock{"/observables", {}, {}, {}};
    for (const Sample& s : r_.samples) {
      clock.step.push_back(static_cast<std::int64_t>(s.counters.events));
      clock.time.push_back(s.tau);
    }
    const std::size_t S = S_;

    auto per_species = [&](const SpeciesSeries& x) {
      // [S], or [S][k] for a member with k values per species
      const std::size_t width = n_ ? (r_.samples.front().*x.member).size() : S;
      if (S == 0 || width % S != 0)
        fail(std::string(x.name) + " has " + std::to_string(width) + " values for " + std::to_string(S) + " species");
      auto v = gather<double>(x.name, width, [&](const Sample& s, std::vector<double>& o) {
        o.insert(o.end(), (s.*x.member).begin(), (s.*x.member).end());
      });
      std::vector<hsize_t> dims{S};
      if (width != S) dims.push_back(width / S);
      element(obs, clock, x.name, dims, v, x.what, true);
    };
    auto scalar = [&](const char* name, const Quantity& what, auto get) {
      auto v = gather<double>(name, 1, [&](const Sample& s, std::vector<double>& o) { o.push_back(get(s)); });
      element(obs, clock, name, {}, v, what, false);
    };
    auto count = [&](const CountField& x) {
      auto v = gather<std::uint64_t>(x.series, 1, [&](const Sample& s, std::vector<std::uint64_t>& o) {
        o.push_back(s.counters.*x.member);
      });
      element(obs, clock, x.series, {}, v, {u::kNumber, x.description}, false);
    };

    for (const SpeciesSeries& x : kSpeciesSeries) per_species(x);
    scalar("kinetic_energy_total", kKineticEnergyTotal, [](const Sample& s) { return s.total_kinetic_energy(); });
    for (const SampleValue& x : kSampleValues) scalar(x.name, x.what, [&](const Sample& s) { return s.*x.member; });
    {
      auto v = gather<double>("momentum", 3, [](const Sample& s, std::vector<double>& o) {
        o.insert(o.end(), s.momentum.begin(), s.momentum.end());
      });
      element(obs, clock, "momentum", {3}, v, kMomentum, false);
    }
    for (const CountField& x : kCounts) count(x);
    {
      auto v = gather<std::uint64_t>("collisions_by_pair", S * S,
                                     [](const Sample& s, std::vector<std::uint64_t>& o) {
                                       const auto& b = s.counters.pair_collisions_by_species;
                                       o.insert(o.end(), b.begin(), b.end());
                                     });
      element(obs, clock, "collisions_by_pair", {S, S}, v, kCollisionsByPair, true);
    }
    for (const CounterSum& x : kCounterSums)
      scalar(x.name, x.what, [&](const Sample& s) { return s.counters.*x.member; });
    if (has_distributions())
      for (const SpeciesSeries& x : kDistributionSeries) per_species(x);
    if (has_displacements())
      for (const SpeciesSeries& x : kDisplacementSeries) per_species(x);
    if (rotating()) write_rotation(obs, clock);
    if (has_heights()) {
      for (const SpeciesSeries& x : kHeightSeries) per_species(x);
      scalar("height_ratio", kHeightRatio, [](const Sample& s) { return s.height_ratio; });
    }
  }

  // Samples measured by this build carry the velocity distributions (those
  // read from an older file do not).
  bool has_distributions() const {
    return !r_.samples.empty() && std::all_of(r_.samples.begin(), r_.samples.end(),
                                              [&](const Sample& s) { return s.sonine_a2.size() == S_; });
  }

  // Samples measured by this build carry the mean-square displacements.
  bool has_displacements() const {
    return !r_.samples.empty() && std::all_of(r_.samples.begin(), r_.samples.end(), [&](const Sample& s) {
      return s.mean_square_displacement.size() == S_;
    });
  }

  // A vibrated box's samples carry the species' heights.
  bool has_heights() const {
    return !r_.samples.empty() && std::all_of(r_.samples.begin(), r_.samples.end(),
                                              [&](const Sample& s) { return s.mean_height.size() == S_; });
  }

  // Rough spheres: the rotational energy and temperature per species and
  // their ratio to the translational temperature. Samples taken before
  // smooth spheres were made rough (steering) have no spin: zero.
  bool rotating() const {
    return std::any_of(r_.samples.begin(), r_.samples.end(),
                       [](const Sample& s) { return !s.rotational_energy.empty(); });
  }
  void write_rotation(hid_t obs, Clock& clock) {
    const std::size_t S = S_;
    auto per_species = [&](const char* name, const Quantity& what, auto get) {
      auto v = gather<double>(name, S, [&](const Sample& s, std::vector<double>& o) {
        for (std::size_t a = 0; a < S; ++a) o.push_back(get(s, a));
      });
      element(obs, clock, name, {S}, v, what, true);
    };
    auto at = [](const std::vector<double>& v, std::size_t a) { return a < v.size() ? v[a] : 0.0; };
    per_species("rotational_energy", kRotationSeries[0].what,
                [&](const Sample& s, std::size_t a) { return at(s.rotational_energy, a); });
    auto total = gather<double>("rotational_energy_total", 1, [](const Sample& s, std::vector<double>& o) {
      o.push_back(s.total_rotational_energy());
    });
    element(obs, clock, "rotational_energy_total", {}, total, kRotationalEnergyTotal, false);
    per_species("rotational_temperature", kRotationSeries[1].what,
                [&](const Sample& s, std::size_t a) { return at(s.rotational_temperature, a); });
    per_species("rotational_temperature_ratio", kRotationalTemperatureRatio, [&](const Sample& s, std::size_t a) {
      return s.temperature[a] > 0.0 ? at(s.rotational_temperature, a) / s.temperature[a]
                                    : std::numeric_limits<double>::quiet_NaN();
    });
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
    write_dataset(g, "waiting_times", {W}, v.waiting_times, q::kWaitingTimes);
    write_dataset(g, "lag", {K}, v.lag, q::kLag);
    label_species(write_dataset(g, "raw", {W, K, S}, v.raw, q::kVacfRaw));
    label_species(write_dataset(g, "normalized", {W, K, S}, v.normalized, q::kVacfNormalized));
    if (!v.paper_form.empty()) label_species(write_dataset(g, "paper_form", {W, K, S}, v.paper_form, q::kVacfPaperForm));
    write_dataset(g, "origins", {W}, v.origins_used, q::kVacfOrigins);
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
    write_dataset(g, "z", {B}, p.z, q::kProfileZ);
    label_species(write_dataset(g, "density", {B, S}, p.density, q::kProfileDensity));
    label_species(write_dataset(g, "temperature", {B, S}, p.temperature, q::kProfileTemperature));
    write_dataset(g, "temperature_total", {B}, p.temperature_total, q::kProfileTemperatureTotal);
    write_attr<double>(g, "bin_width", p.bin_width);
    write_attr<std::uint64_t>(g, "samples", p.samples);
    write_attr<double>(g, "fit_T0", p.fit_t0);
    write_attr<double>(g, "fit_lambda", p.fit_lambda);
    write_attr<double>(g, "fit_lambda_stderr", p.fit_lambda_stderr);
    write_attr<std::uint64_t>(g, "fit_lambda_blocks", p.fit_lambda_blocks);
  }

  std::vector<std::string> boundary_names() const {
    if (r_.spec.system.boundary == Boundary::vibrated) return {"periodic", "periodic", "none"};
    return {"periodic", "periodic", "periodic"};
  }

  // Checks that every snapshot holds N particles and the species of the
  // first (a particle never changes species).
  void check_snapshots(std::size_t N) const {
    const auto& snaps = r_.snapshots;
    for (std::size_t f = 0; f < snaps.size(); ++f) {
      const Snapshot& s = snaps[f];
      if (s.species.size() != N || s.position.size() != 3 * N || s.velocity.size() != 3 * N)
        fail("snapshot " + std::to_string(f) + " (tau = " + std::to_string(s.tau) + ") has " +
             std::to_string(s.species.size()) + " species, " + std::to_string(s.position.size()) +
             " position and " + std::to_string(s.velocity.size()) +
             " velocity values; expected " + std::to_string(N) + ", " + std::to_string(3 * N) +
             ", " + std::to_string(3 * N));
      if (s.species != snaps.front().species)
        fail("snapshot " + std::to_string(f) + " (tau = " + std::to_string(s.tau) +
             ") gives particles other species than the first");
    }
  }

  // The time-independent elements of /particles/all: each particle's id,
  // species, mass and diameter, in the particles' order.
  void write_particle_constants(hid_t all, const std::vector<std::uint8_t>& species) {
    const std::size_t N = species.size();
    const auto& sp = r_.spec.system.species;
    std::vector<std::int64_t> id(N);
    std::iota(id.begin(), id.end(), std::int64_t{0});
    std::vector<double> mass(N), diameter(N);
    for (std::size_t i = 0; i < N; ++i) {
      if (species[i] >= sp.size())
        fail("particle " + std::to_string(i) + " has species " + std::to_string(species[i]) + " of " +
             std::to_string(sp.size()));
      mass[i] = sp[species[i]].mass;
      diameter[i] = sp[species[i]].diameter;
    }
    write_dataset(all, "id", {N}, id, {u::kNumber, "each particle's id: its index in the initial state"});
    label_species(write_dataset(all, "species", {N}, species,
                                {u::kNumber, "each particle's species, an index into the attribute species"}));
    write_dataset(all, "mass", {N}, mass, {u::kMass, "each particle's mass"});
    write_dataset(all, "diameter", {N}, diameter, {u::kLength, "each particle's diameter"});
  }

  void write_particles() {
    const auto& snaps = r_.snapshots;
    if (snaps.empty()) return;
    const std::size_t F = snaps.size(), N = snaps.front().species.size();
    check_snapshots(N);
    Clock clock{"/particles/all", {}, {}, {}};
    std::vector<double> plate, plate_v;
    for (const Snapshot& s : snaps) {
      clock.step.push_back(static_cast<std::int64_t>(s.events));
      clock.time.push_back(s.tau);
      plate.push_back(s.plate_height);
      plate_v.push_back(s.plate_velocity);
    }
    Handle particles = group_create(file_, "/particles");
    Handle all = group_create(particles, "all");
    {
      Handle box = group_create(all, "box");
      write_attr<std::int32_t>(box, "dimension", 3);
      write_attr_strings(box, "boundary", boundary_names());
      write_dataset(box, "edges", {3}, std::vector<double>(r_.box.begin(), r_.box.end()),
                    {u::kLength, "the box's edges Lx, Ly, Lz"});
    }
    write_particle_constants(all, snaps.front().species);
    // Frame by frame: no copy of all the snapshots at once.
    auto frames_of = [&](const std::vector<Snapshot>& list, const std::string& name, const Quantity& what,
                         std::vector<double> Snapshot::*member) {
      Handle g = group_create(all, name);
      write_step_time(g, clock, name);
      Handle ds = create_dataset<double>(g, "value", {F, N, 3}, true);
      for (std::size_t f = 0; f < F; ++f) {
        const auto& v = list[f].*member;
        write_rows<double>(ds, clock.path + "/" + name + "/value", f, v.data(), v.size());
      }
      describe(ds, what);
    };
    auto frames = [&](const std::string& name, const Quantity& what, std::vector<double> Snapshot::*member) {
      frames_of(snaps, name, what, member);
    };
    frames("position", {u::kLength, "[frame][particle][x, y, z], wrapped into the box along its periodic axes"},
           &Snapshot::position);
    frames("velocity", {u::kVelocity, "[frame][particle][x, y, z]"}, &Snapshot::velocity);
    const Quantity spin{u::kRate, "[frame][particle][x, y, z], rough spheres only (0 in frames from before "
                                  "smooth spheres were made rough)"};
    auto spinning = [&](const Snapshot& s) { return s.angular_velocity.size() == 3 * N; };
    if (std::all_of(snaps.begin(), snaps.end(), spinning)) {
      frames("angular_velocity", spin, &Snapshot::angular_velocity);
    } else if (std::any_of(snaps.begin(), snaps.end(), spinning)) {
      // frames from before smooth spheres were made rough: at rest
      std::vector<Snapshot> spins(F);
      for (std::size_t f = 0; f < F; ++f)
        spins[f].angular_velocity = spinning(snaps[f]) ? snaps[f].angular_velocity : std::vector<double>(3 * N, 0.0);
      frames_of(spins, "angular_velocity", spin, &Snapshot::angular_velocity);
    }
    element(all, clock, "plate_height", {}, plate, {u::kLength, "height z_b of the plate's surface at each frame"},
            false);
    element(all, clock, "plate_velocity", {}, plate_v, {u::kVelocity, "velocity v_b of the plate at each frame"},
            false);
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
    write_dataset(log, "tau", {tau.size()}, tau, {u::kTime, "when each change was made"});
    write_strings_dataset(log, "text", text);
  }

  void write_granmix() {
    const SystemSpec& sys = r_.spec.system;
    Handle g = group_create(file_, "/granmix");
    write_attr_string(g, "version", io::version_text());
    write_attr<std::int32_t>(g, "layout", kRunFileLayout);
    write_attr_string(g, "boundary", sys.boundary == Boundary::vibrated ? "vibrated" : "periodic");
    write_attr_array<double>(g, "box", {r_.box[0], r_.box[1], r_.box[2]});
    write_attr<std::uint64_t>(g, "particles", sys.particles);
    write_attr<std::uint64_t>(g, "seed", r_.spec.run.seed);
    write_attr<double>(g, "wall_seconds", r_.wall_seconds);
    write_attr<double>(g, "collisions_per_second", r_.collisions_per_second);
    std::vector<double> masses, diameters, fractions;
    for (const SpeciesSpec& s : sys.species) {
      masses.push_back(s.mass);
      diameters.push_back(s.diameter);
      fractions.push_back(s.fraction);
    }
    write_strings_dataset(g, "species_names", names_);
    label_species(write_dataset(g, "masses", {S_}, masses, q::kMasses));
    label_species(write_dataset(g, "diameters", {S_}, diameters, {u::kLength, "each species' diameter sigma_a"}));
    label_species(write_dataset(g, "fractions", {S_}, fractions, {u::kNumber, "each species' number fraction x_a"}));
    if (sys.restitution.size() != S_ * S_)
      fail("spec: restitution has " + std::to_string(sys.restitution.size()) + " entries for " +
           std::to_string(S_) + " species");
    label_species(write_dataset(g, "restitution", {S_, S_}, sys.restitution,
                                {u::kNumber, "restitution e_ab of each pair of species at the start (steering in "
                                             "/parameters/parameter_log)"}));
    std::vector<double> inertia;
    for (const SpeciesSpec& s : sys.species) inertia.push_back(s.inertia);
    label_species(write_dataset(g, "inertia", {S_}, inertia,
                                {u::kNumber, "each species' inertia factor q_a: I_a = q_a m_a (sigma_a / 2)^2"}));
    label_species(write_dataset(g, "tangential_restitution", {S_, S_}, tangential_matrix(sys),
                                {u::kNumber, "tangential restitution beta_ab of each pair of species (-1: smooth)"}));
    write_attr_string(g, "restitution_model",
                      sys.restitution_model == RestitutionModel::viscoelastic ? "viscoelastic" : "constant");

    const Counters& c = r_.counters;
    Handle cg = group_create(g, "counters");
    for (const CountField& x : kCounts) write_attr<std::uint64_t>(cg, x.attribute, c.*x.member);
    for (const CounterSum& x : kCounterSums) write_attr<double>(cg, x.name, c.*x.member);
    if (c.pair_collisions_by_species.size() != S_ * S_)
      fail("counters: pair_collisions_by_species has " +
           std::to_string(c.pair_collisions_by_species.size()) + " entries, expected " +
           std::to_string(S_ * S_));
    label_species(write_dataset(cg, "pair_collisions_by_species", {S_, S_}, c.pair_collisions_by_species,
                                {u::kNumber, "pair collisions over the whole run by species, as collisions_by_pair"}));
  }

  hid_t file_;
  const RunOutput& r_;
  std::size_t S_;
  std::size_t n_;
  std::vector<std::string> names_;  // the species'
};

// ---------------------------------------------------------------------------
// Reading.

Series read_series_in(hid_t file, const std::string& group) {
  Series s;
  s.step = read_dataset<std::int64_t>(file, group + "/step");
  s.time = read_dataset<double>(file, group + "/time");
  s.value = read_dataset<double>(file, group + "/value", &s.shape);
  Handle value(check(H5Dopen2(file, (group + "/value").c_str(), H5P_DEFAULT), "no dataset " + group + "/value"),
               H5Dclose);
  if (H5Aexists(value, "unit") > 0) {
    s.unit = read_attr_string(value, "unit");
    if (H5Aexists(value, "description") > 0) s.description = read_attr_string(value, "description");
    s.per_species = H5Aexists(value, "species") > 0;
  } else {  // an older layout
    const std::string name = group.substr(group.rfind('/') + 1);
    const SeriesQuantity q = observable_quantity(name);
    s.unit = q.unit;
    s.description = q.description;
    s.per_species = q.per_species;
    // layout 1 stored the pair table flat, [n][S*S]: given in today's shape
    const auto S = static_cast<std::size_t>(std::lround(std::sqrt(static_cast<double>(s.width()))));
    if (name == "collisions_by_pair" && s.shape.size() == 2 && S * S == s.width()) s.shape = {s.shape[0], S, S};
  }
  return s;
}

}  // namespace

std::size_t Series::width() const { return h5::row_width(shape); }

SeriesQuantity observable_quantity(std::string_view name) {
  auto found = [](const Quantity& q, bool per_species = false) {
    return SeriesQuantity{std::string(q.unit), std::string(q.description), per_species};
  };
  for (const SpeciesSeries& x : kSpeciesSeries)
    if (name == x.name) return found(x.what, true);
  for (const SampleValue& x : kSampleValues)
    if (name == x.name) return found(x.what);
  for (const CountField& x : kCounts)
    if (name == x.series) return {unit::kNumber, x.description};
  for (const CounterSum& x : kCounterSums)
    if (name == x.name) return found(x.what);
  for (const SpeciesSeries& x : kRotationSeries)
    if (name == x.name) return found(x.what, true);
  for (const SpeciesSeries& x : kHeightSeries)
    if (name == x.name) return found(x.what, true);
  for (const SpeciesSeries& x : kDistributionSeries)
    if (name == x.name) return found(x.what, true);
  for (const SpeciesSeries& x : kDisplacementSeries)
    if (name == x.name) return found(x.what, true);
  if (name == "height_ratio") return found(kHeightRatio);
  if (name == "rotational_energy_total") return found(kRotationalEnergyTotal);
  if (name == "rotational_temperature_ratio") return found(kRotationalTemperatureRatio, true);
  if (name == "momentum") return found(kMomentum);
  if (name == "kinetic_energy_total") return found(kKineticEnergyTotal);
  if (name == "collisions_by_pair") return found(kCollisionsByPair, true);
  return {};
}

RunOutput make_run_output(const Simulation& sim, std::string config_text, double wall_seconds) {
  RunOutput out;
  out.config_text = std::move(config_text);
  out.spec = with_parameters(sim.spec(), sim.parameters());  // as steered
  out.samples = sim.samples();
  out.vacf = sim.vacf();
  out.profiles = sim.height_profiles();
  out.snapshots = sim.stored_snapshots();
  out.parameter_log = sim.parameter_log();
  out.box = sim.box();
  out.counters = sim.counters();
  out.wall_seconds = wall_seconds;
  out.collisions_per_second =
      wall_seconds > 0.0 ? static_cast<double>(out.counters.pair_collisions) / wall_seconds : 0.0;
  out.completed = sim.finished();
  return out;
}

void write_run(const fs::path& out, const RunOutput& r) {
  WriteScope scope(out);
  AtomicFile atomic(out);
  {
    Handle file = create_file(atomic.temp_path());
    RunWriter w(file, r);
    w.write_all();
    w.write_completed();
    check_status(H5Fflush(file, H5F_SCOPE_GLOBAL), "cannot flush the file");
    file.close("cannot close the file");
  }
  atomic.commit();
}

std::vector<std::string> list_series(const fs::path& file) {
  Scope scope("cannot read '" + file.string() + "': ");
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
  Scope scope("cannot read '" + file.string() + "': ");
  Handle f = open_for_reading(file);
  const std::string group = "/observables/" + std::string(name);
  if (!exists(f, group)) fail("no observable '" + std::string(name) + "'");
  return read_series_in(f, group);
}

std::string read_config_text(const fs::path& file) {
  Scope scope("cannot read '" + file.string() + "': ");
  Handle f = open_for_reading(file);
  Handle g = group_open(f, "/parameters");
  return read_attr_string(g, "config");
}

VacfResult read_vacf(const fs::path& file) {
  Scope scope("cannot read '" + file.string() + "': ");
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
  Scope scope("cannot read '" + file.string() + "': ");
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
  if (H5Aexists(g, "fit_lambda_blocks") > 0)  // absent: fit_lambda_stderr is the regression's error
    p.fit_lambda_blocks = read_attr<std::uint64_t>(g, "fit_lambda_blocks");
  return p;
}

bool is_complete(const fs::path& file) {
  Scope scope("cannot read '" + file.string() + "': ");
  Handle f = open_for_reading(file);
  if (!exists(f, "/granmix")) return false;
  Handle g = group_open(f, "/granmix");
  if (H5Aexists(g, "completed") <= 0) return false;
  return read_attr<std::int32_t>(g, "completed") == 1;
}

namespace {

// The samples, from the time series under /observables.
std::vector<Sample> read_samples(hid_t f, std::size_t S) {
  auto series = [&](const std::string& name) { return read_series_in(f, "/observables/" + name); };
  const Series ke = series("kinetic_energy");
  const std::size_t n = ke.time.size();
  auto check_rows = [&](const std::string& name, std::size_t rows, std::size_t width, std::size_t want) {
    if (rows != n || width != want) fail("observable " + name + " has an unexpected shape");
  };
  std::vector<Sample> samples(n);
  for (std::size_t i = 0; i < n; ++i) samples[i].tau = ke.time[i];
  auto rows_of = [&](const std::vector<double>& v, std::size_t i, std::size_t width) {
    return std::vector<double>(v.begin() + static_cast<std::ptrdiff_t>(i * width),
                               v.begin() + static_cast<std::ptrdiff_t>((i + 1) * width));
  };
  for (const SpeciesSeries& x : kSpeciesSeries) {
    const Series s = series(x.name);
    check_rows(x.name, s.time.size(), s.width(), S);
    for (std::size_t i = 0; i < n; ++i) samples[i].*x.member = rows_of(s.value, i, S);
  }
  for (const SpeciesSeries& x : kRotationSeries) {  // rough spheres only
    if (!exists(f, std::string("/observables/") + x.name)) continue;
    const Series s = series(x.name);
    check_rows(x.name, s.time.size(), s.width(), S);
    for (std::size_t i = 0; i < n; ++i) samples[i].*x.member = rows_of(s.value, i, S);
  }
  for (const SpeciesSeries& x : kDisplacementSeries) {  // files written before them have none
    if (!exists(f, std::string("/observables/") + x.name)) continue;
    const Series s = series(x.name);
    check_rows(x.name, s.time.size(), s.width(), S);
    for (std::size_t i = 0; i < n; ++i) samples[i].*x.member = rows_of(s.value, i, S);
  }
  for (const SpeciesSeries& x : kDistributionSeries) {  // files written before them have none
    if (!exists(f, std::string("/observables/") + x.name)) continue;
    const Series s = series(x.name);
    check_rows(x.name, s.time.size(), s.width(), S * x.values);
    for (std::size_t i = 0; i < n; ++i) samples[i].*x.member = rows_of(s.value, i, S * x.values);
  }
  auto scalar = [&](const char* name, auto&& set) {
    const Series s = series(name);
    check_rows(name, s.time.size(), s.width(), 1);
    for (std::size_t i = 0; i < n; ++i) set(samples[i], s.value[i]);
  };
  for (const SampleValue& x : kSampleValues) scalar(x.name, [&](Sample& s, double v) { s.*x.member = v; });
  if (exists(f, "/observables/height_ratio")) {  // a vibrated box's
    for (const SpeciesSeries& x : kHeightSeries) {
      const Series s = series(x.name);
      check_rows(x.name, s.time.size(), s.width(), S);
      for (std::size_t i = 0; i < n; ++i) samples[i].*x.member = rows_of(s.value, i, S);
    }
    scalar("height_ratio", [&](Sample& s, double v) { s.height_ratio = v; });
  }
  for (const CounterSum& x : kCounterSums) scalar(x.name, [&](Sample& s, double v) { s.counters.*x.member = v; });
  const Series m = series("momentum");
  check_rows("momentum", m.time.size(), m.width(), 3);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t d = 0; d < 3; ++d) samples[i].momentum[d] = m.value[i * 3 + d];
  for (const CountField& x : kCounts) {
    const std::string group = std::string("/observables/") + x.series;
    if (x.optional && !exists(f, group)) continue;
    const std::vector<std::uint64_t> v = read_dataset<std::uint64_t>(f, group + "/value");
    check_rows(x.series, v.size(), 1, 1);
    for (std::size_t i = 0; i < n; ++i) samples[i].counters.*x.member = v[i];
  }
  const auto by_pair = read_dataset<std::uint64_t>(f, "/observables/collisions_by_pair/value");
  if (by_pair.size() != n * S * S) fail("observable collisions_by_pair has an unexpected shape");
  for (std::size_t i = 0; i < n; ++i)
    samples[i].counters.pair_collisions_by_species.assign(
        by_pair.begin() + static_cast<std::ptrdiff_t>(i * S * S), by_pair.begin() + static_cast<std::ptrdiff_t>((i + 1) * S * S));
  return samples;
}

// /granmix: whether the run finished, its timing, the box and the final counters.
void read_run_attributes(hid_t f, RunOutput& r) {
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
  for (const CountField& x : kCounts)
    if (!x.optional || H5Aexists(cg, x.attribute) > 0) c.*x.member = read_attr<std::uint64_t>(cg, x.attribute);
  for (const CounterSum& x : kCounterSums) c.*x.member = read_attr<double>(cg, x.name);
  c.pair_collisions_by_species = read_dataset<std::uint64_t>(cg, "pair_collisions_by_species");
}

std::vector<Simulation::ParameterChange> read_parameter_log(hid_t f) {
  std::vector<Simulation::ParameterChange> log;
  if (!exists(f, "/parameters/parameter_log")) return log;
  const auto tau = read_dataset<double>(f, "/parameters/parameter_log/tau");
  const auto text = read_strings_dataset(f, "/parameters/parameter_log/text");
  if (tau.size() != text.size()) fail("parameter_log: tau and text differ in length");
  for (std::size_t i = 0; i < tau.size(); ++i) log.push_back({tau[i], text[i]});
  return log;
}

// /granmix/layout, 1 for a file written before the attribute.
int file_layout(hid_t f) {
  if (!exists(f, "/granmix")) return 1;
  Handle g = group_open(f, "/granmix");
  return H5Aexists(g, "layout") > 0 ? read_attr<std::int32_t>(g, "layout") : 1;
}

std::vector<Snapshot> read_snapshots(hid_t f) {
  std::vector<Snapshot> snapshots;
  if (!exists(f, "/particles/all")) return snapshots;
  std::vector<std::size_t> shape;
  const auto time = read_dataset<double>(f, "/particles/all/position/time");
  const auto step = read_dataset<std::int64_t>(f, "/particles/all/position/step");
  const bool step_is_events = file_layout(f) >= 2;  // layout 1: the frame's index
  const auto pos = read_dataset<double>(f, "/particles/all/position/value", &shape);
  const auto vel = read_dataset<double>(f, "/particles/all/velocity/value");
  // Layout 2: one species a particle; layout 1: a row of them a frame.
  const bool per_frame = !is_dataset(f, "/particles/all/species");
  const auto spc = read_dataset<std::uint8_t>(f, per_frame ? "/particles/all/species/value" : "/particles/all/species");
  const auto plate = read_dataset<double>(f, "/particles/all/plate_height/value");
  const auto plate_v = read_dataset<double>(f, "/particles/all/plate_velocity/value");
  const auto edges = read_dataset<double>(f, "/particles/all/box/edges");
  const bool rough = exists(f, "/particles/all/angular_velocity");
  const auto spin = rough ? read_dataset<double>(f, "/particles/all/angular_velocity/value") : std::vector<double>{};
  const std::size_t F = time.size();
  const std::size_t N = shape.size() == 3 ? shape[1] : 0;
  if (pos.size() != F * N * 3 || vel.size() != F * N * 3 || spc.size() != (per_frame ? F : 1) * N || plate.size() != F ||
      plate_v.size() != F || edges.size() != 3 || step.size() != F || (rough && spin.size() != F * N * 3))
    fail("/particles/all has inconsistent shapes");
  for (std::size_t k = 0; k < F; ++k) {
    Snapshot s;
    s.tau = time[k];
    s.events = step_is_events ? static_cast<std::uint64_t>(step[k]) : 0;
    s.phase = s.tau < 0 ? Phase::relaxation : Phase::inelastic;
    s.box = {edges[0], edges[1], edges[2]};
    const auto off3 = static_cast<std::ptrdiff_t>(k * N * 3);
    const auto off1 = static_cast<std::ptrdiff_t>(k * N);
    const auto n3 = static_cast<std::ptrdiff_t>(N * 3);
    s.position.assign(pos.begin() + off3, pos.begin() + off3 + n3);
    s.velocity.assign(vel.begin() + off3, vel.begin() + off3 + n3);
    const auto from = per_frame ? off1 : 0;
    s.species.assign(spc.begin() + from, spc.begin() + from + static_cast<std::ptrdiff_t>(N));
    if (rough) s.angular_velocity.assign(spin.begin() + off3, spin.begin() + off3 + n3);
    s.plate_height = plate[k];
    s.plate_velocity = plate_v[k];
    snapshots.push_back(std::move(s));
  }
  return snapshots;
}

}  // namespace

Spec spec_of_run_config(const std::string& config_text, const fs::path& file) {
  try {
    return load_config_string(config_text, {}, file.string() + ":/parameters/config").spec;
  } catch (const ConfigError& e) {
    throw OutputError("cannot read '" + file.string() + "': its config text does not load: " + e.what());
  }
}

Spec read_run_spec(const fs::path& file) { return spec_of_run_config(read_config_text(file), file); }

FileOrigin read_file_origin(const fs::path& file) {
  Scope scope("cannot read '" + file.string() + "': ");
  Handle f = open_for_reading(file);
  if (exists(f, "/ensemble") && exists(f, "/points"))
    fail("it is a campaign's ensemble, not a run's file (granmix figures draws it; its replicas' run files are "
         "in the campaign's runs/ folder)");
  if (!exists(f, "/granmix") || !exists(f, "/observables"))
    fail("it is not a granmix run's file (no /granmix or /observables)");
  Handle g = group_open(f, "/granmix");
  return {read_attr_string(g, "version"), file_layout(f)};
}

RunOutput read_run(const fs::path& file, Snapshots snapshots) {
  RunOutput r;
  r.config_text = read_config_text(file);
  r.spec = spec_of_run_config(r.config_text, file);
  r.vacf = read_vacf(file);
  r.profiles = read_profiles(file);
  Scope scope("cannot read '" + file.string() + "': ");
  Handle f = open_for_reading(file);
  r.samples = read_samples(f, r.spec.system.species.size());
  read_run_attributes(f, r);
  r.parameter_log = read_parameter_log(f);
  if (snapshots == Snapshots::read) r.snapshots = read_snapshots(f);
  return r;
}

}  // namespace granmix::io
