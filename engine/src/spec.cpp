// Defaults and validation of the immutable simulation description.
#include "granmix/spec.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <set>
#include <sstream>

#include "sampling_grid.hpp"

namespace granmix {

std::string shortest_text(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
}

namespace {

std::string num(double x) { return shortest_text(x); }

// Rounded to 12 significant digits: for derived values such as sums, where
// 0.30000000000000004 would only distract.
std::string approx(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.12g", x);
  return buf;
}

// Four significant digits: for lengths derived from the config.
std::string brief(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

// Largest allowed sizes: past these a run would exhaust memory (a crash), not
// produce a result.
constexpr std::size_t kMaxParticles = 100'000'000;
constexpr double kMaxSamples = 1e7;
constexpr double kMaxSnapshotParticleFrames = 1e8;  // frames x N, ~5 GB
constexpr std::size_t kMaxSpecies = 256;             // species index is a byte
constexpr int kMaxProfileBins = 1'000'000;
constexpr double kMinDensity = 1e-9;    // a mean free path of 10^8 diameters
constexpr double kMaxAspect = 1e4;      // each box_aspect entry within [1/kMaxAspect, kMaxAspect]
constexpr double kMaxMassRatio = 1e6;   // heaviest / lightest species: beyond, the light ones'
                                        // speeds outrun the clock's resolution

// Close packing of equal spheres, pi / (3 sqrt 2) = 0.74048...
const double kClosePacking = std::numbers::pi / (3.0 * std::numbers::sqrt2);

}  // namespace

Spec default_binary_spec() {
  Spec s;
  SystemSpec& sys = s.system;
  sys.particles = 2000;
  sys.number_density = 0.02;
  sys.box_aspect = {1.0, 1.0, 1.0};
  sys.boundary = Boundary::vibrated;
  sys.gravity = 0.0;
  sys.species = {SpeciesSpec{"A", 1.0, 1.0, 0.5}, SpeciesSpec{"B", 0.1, 1.0, 0.5}};
  sys.restitution = restitution_from_like({0.9, 0.9});
  sys.base.amplitude = 0.1;
  sys.base.frequency = 1.0;
  sys.base.restitution.clear();  // e_w = e_aa per species
  sys.base.model = PlateModel::moving;
  sys.lid_restitution = 1.0;

  RunSpec& run = s.run;
  run.relax_time = 10.0;
  run.time = 100.0;
  run.sample_interval = 1.0;
  run.snapshot_interval = 0.0;
  run.vacf_waiting_times = {10.0, 50.0};
  return s;
}

std::vector<double> restitution_from_like(const std::vector<double>& like) {
  const std::size_t n = like.size();
  std::vector<double> m(n * n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      m[i * n + j] = i == j ? like[i] : 0.5 * (like[i] + like[j]);
  return m;
}

std::vector<double> tangential_matrix(const SystemSpec& sys) {
  if (!sys.tangential_restitution.empty()) return sys.tangential_restitution;
  const std::size_t n = sys.species.size();
  return std::vector<double>(n * n, -1.0);
}

bool is_rough(const SystemSpec& sys) {
  auto rough = [](double beta) { return beta != -1.0; };
  return std::any_of(sys.tangential_restitution.begin(), sys.tangential_restitution.end(), rough) ||
         std::any_of(sys.base.tangential_restitution.begin(), sys.base.tangential_restitution.end(), rough) ||
         rough(sys.lid_tangential_restitution);
}

// delta = A kappa^(2/5), kappa = (3/2)^(3/2) Y sqrt(R_eff) / (m_eff (1 - nu^2))
// (engine/src/viscoelastic.hpp): for one material (Y, nu, A) it goes as
// R_eff^(1/5) / m_eff^(2/5). The spec's delta is that of two spheres of the
// first species (R_eff = sigma_A / 4, m_eff = m_A / 2); a wall is a flat,
// infinitely heavy body of the same material (R_eff = sigma_a / 2, m_eff = m_a).
ViscoelasticDeltas viscoelastic_deltas(const SystemSpec& sys) {
  const std::size_t n = sys.species.size();
  ViscoelasticDeltas out;
  if (n == 0) return out;
  const SpeciesSpec& ref = sys.species.front();
  auto delta = [&](double r_eff, double m_eff) {
    return sys.viscoelastic_delta * std::pow(r_eff / (0.25 * ref.diameter), 0.2) * std::pow(0.5 * ref.mass / m_eff, 0.4);
  };
  out.pair.assign(n * n, 0.0);
  out.wall.assign(n, 0.0);
  for (std::size_t a = 0; a < n; ++a) {
    const double ra = 0.5 * sys.species[a].diameter, ma = sys.species[a].mass;
    out.wall[a] = delta(ra, ma);
    for (std::size_t b = 0; b < n; ++b) {
      const double rb = 0.5 * sys.species[b].diameter, mb = sys.species[b].mass;
      out.pair[a * n + b] = delta(ra * rb / (ra + rb), ma * mb / (ma + mb));
    }
  }
  return out;
}

std::vector<std::size_t> species_counts(std::size_t particles, const std::vector<double>& fractions) {
  const std::size_t species = fractions.size();
  std::vector<std::size_t> counts(species, 0);
  if (species == 0) return counts;
  std::size_t assigned = 0;
  for (std::size_t a = 0; a + 1 < species; ++a) {
    counts[a] = static_cast<std::size_t>(std::llround(fractions[a] * static_cast<double>(particles)));
    counts[a] = std::min(counts[a], particles - assigned);
    assigned += counts[a];
  }
  counts[species - 1] = particles - assigned;
  return counts;
}

std::vector<std::size_t> species_counts(const SystemSpec& sys) {
  std::vector<double> fractions;
  for (const SpeciesSpec& sp : sys.species) fractions.push_back(sp.fraction);
  return species_counts(sys.particles, fractions);
}

double rest_speed_of(const SystemSpec& sys) {
  if (sys.base.rest_speed) return *sys.base.rest_speed;
  if (sys.boundary != Boundary::vibrated || sys.base.model != PlateModel::moving || !(sys.gravity > 0.0) ||
      is_rough(sys))
    return 0.0;
  const double omega = 2.0 * std::numbers::pi * sys.base.frequency;
  return (sys.gravity + sys.base.amplitude * omega * omega) * sys.tc;
}

std::array<double, 3> box_edges(const SystemSpec& sys) {
  const double volume = static_cast<double>(sys.particles) / sys.number_density;
  const double scale = std::cbrt(volume / (sys.box_aspect[0] * sys.box_aspect[1] * sys.box_aspect[2]));
  return {sys.box_aspect[0] * scale, sys.box_aspect[1] * scale, sys.box_aspect[2] * scale};
}

namespace {

using Errors = std::vector<std::string>;

// A restitution coefficient: finite and in (0, 1].
bool restitution_ok(double e) { return std::isfinite(e) && e > 0.0 && e <= 1.0; }

bool diameter_ok(double d) { return std::isfinite(d) && d > 0.0; }

// A tangential restitution coefficient: in [-1, 1].
bool tangential_ok(double beta) { return std::isfinite(beta) && beta >= -1.0 && beta <= 1.0; }

const char* const kAxis[3] = {"x", "y", "z"};

// What the checks of the parts found, for the checks that combine them.
struct Checked {
  bool density = false;    // number_density usable
  bool aspect = true;      // every box_aspect entry usable
  bool species = false;    // every mass and diameter usable, at least one species
  bool fractions_finite = true;
  double max_diameter = 0.0;
};

void check_particles_and_density(const SystemSpec& sys, Errors& err, Checked& ok) {
  if (sys.particles < 1)
    err.push_back("system.particles must be at least 1 (got " + std::to_string(sys.particles) + ")");
  else if (sys.particles > kMaxParticles)
    err.push_back("system.particles must be at most " + std::to_string(kMaxParticles) + " (got " +
                  std::to_string(sys.particles) + ")");
  const bool positive = std::isfinite(sys.number_density) && sys.number_density > 0.0;
  ok.density = positive && sys.number_density >= kMinDensity;
  if (!positive)
    err.push_back("system.number_density must be a finite positive number (got " + num(sys.number_density) + ")");
  else if (!ok.density)
    err.push_back("system.number_density must be at least 1e-9 (got " + num(sys.number_density) + ")");
}

void check_box_aspect(const SystemSpec& sys, Errors& err, Checked& ok) {
  for (int d = 0; d < 3; ++d) {
    const double a = sys.box_aspect[static_cast<std::size_t>(d)];
    const std::string key = "system.box_aspect[" + std::to_string(d) + "] (" + kAxis[d] + ")";
    if (!(std::isfinite(a) && a > 0.0)) {
      err.push_back(key + " must be positive (got " + num(a) + ")");
      ok.aspect = false;
    } else if (a < 1.0 / kMaxAspect || a > kMaxAspect) {
      err.push_back(key + " must be in [1e-4, 1e4] (got " + num(a) + ")");
      ok.aspect = false;
    }
  }
}

void check_gravity_and_cells(const SystemSpec& sys, Errors& err) {
  if (!std::isfinite(sys.gravity) || sys.gravity < 0.0)
    err.push_back("system.gravity must be zero or positive (it acts along -z) (got " + num(sys.gravity) + ")");
  else if (sys.gravity != 0.0 && sys.boundary != Boundary::vibrated)
    err.push_back("system.gravity applies only with system.boundary = \"vibrated\" (got gravity = " +
                  num(sys.gravity) + " with a periodic box)");
  if (!std::isfinite(sys.cell_size) || (sys.cell_size != 0.0 && sys.cell_size < 1.0))
    err.push_back("system.cell_size must be 0 (automatic) or at least 1 diameter (got " + num(sys.cell_size) + ")");
}

// One species' own fields; false when its mass or diameter is unusable.
bool check_one_species(const SpeciesSpec& sp, std::size_t a, std::set<std::string>& names, Errors& err,
                       Checked& ok) {
  const std::string f = "species[" + std::to_string(a) + "]";
  if (sp.name.empty())
    err.push_back(f + ".name must not be empty");
  else if (!names.insert(sp.name).second)
    err.push_back(f + ".name \"" + sp.name + "\" is used by another species");
  bool usable = true;
  if (!(std::isfinite(sp.mass) && sp.mass > 0.0)) {
    err.push_back(f + ".mass must be positive (got " + num(sp.mass) + ")");
    usable = false;
  }
  if (!diameter_ok(sp.diameter)) {
    err.push_back(f + ".diameter must be positive (got " + num(sp.diameter) + ")");
    usable = false;
  }
  if (!(std::isfinite(sp.inertia) && sp.inertia > 0.0 && sp.inertia <= 2.0 / 3.0))
    err.push_back(f + ".inertia must be in (0, 2/3] (I = inertia m (sigma/2)^2; 0.4 is a solid sphere) (got " +
                  num(sp.inertia) + ")");
  if (!(std::isfinite(sp.fraction) && sp.fraction > 0.0 && sp.fraction <= 1.0)) {
    err.push_back(f + ".fraction must be in (0, 1] (got " + num(sp.fraction) + ")");
    ok.fractions_finite = ok.fractions_finite && std::isfinite(sp.fraction);
  }
  return usable;
}

// Packing fraction phi = n sum_a x_a pi d_a^3 / 6: no placement is possible
// at or above close packing.
void check_packing(const SystemSpec& sys, Errors& err, const Checked& ok) {
  if (!ok.density || sys.species.empty() || !ok.fractions_finite) return;
  double phi = 0.0;
  bool usable = true;
  for (const SpeciesSpec& sp : sys.species) {
    usable = usable && diameter_ok(sp.diameter);
    phi += sp.fraction * std::numbers::pi / 6.0 * sp.diameter * sp.diameter * sp.diameter;
  }
  phi *= sys.number_density;
  if (usable && phi >= kClosePacking)
    err.push_back("system.number_density = " + num(sys.number_density) +
                  " with these species diameters gives a packing fraction of " + approx(phi) +
                  ", at or above close packing (" + approx(kClosePacking) + "): the spheres cannot be placed");
}

void check_species(const SystemSpec& sys, Errors& err, Checked& ok) {
  const std::size_t S = sys.species.size();
  if (S == 0)
    err.push_back("species: at least one species is required");
  else if (S > kMaxSpecies)
    err.push_back("species: at most " + std::to_string(kMaxSpecies) + " species are supported (got " +
                  std::to_string(S) + ")");
  double fraction_sum = 0.0, min_mass = 0.0, max_mass = 0.0;
  ok.species = S > 0;
  std::set<std::string> names;
  for (std::size_t a = 0; a < S; ++a) {
    const SpeciesSpec& sp = sys.species[a];
    ok.species = check_one_species(sp, a, names, err, ok) && ok.species;
    ok.max_diameter = std::max(ok.max_diameter, sp.diameter);
    min_mass = a == 0 ? sp.mass : std::min(min_mass, sp.mass);
    max_mass = std::max(max_mass, sp.mass);
    fraction_sum += sp.fraction;
  }
  if (S > 0 && ok.fractions_finite && std::abs(fraction_sum - 1.0) > 1e-9)
    err.push_back("species fractions must sum to 1 (got " + approx(fraction_sum) + ")");
  check_packing(sys, err, ok);
  if (ok.species && max_mass / min_mass > kMaxMassRatio)
    err.push_back("species masses may differ by at most a factor of 1e6 (got " + approx(max_mass / min_mass) + ")");
}

// A cell edge chosen by hand in a dilute box: every cell costs memory,
// occupied or not (the automatic edge makes about 2.6 cells per particle).
void check_cell_count(const SystemSpec& sys, const std::array<double, 3>& edges, double max_diameter, Errors& err) {
  if (!(std::isfinite(sys.cell_size) && sys.cell_size >= 1.0)) return;
  double cells = 1.0;
  for (double edge : edges) cells *= std::max(1.0, std::floor(edge / (sys.cell_size * max_diameter)));
  const double most = 64.0 * static_cast<double>(sys.particles) + 1e6;
  if (cells > most)
    err.push_back("system.cell_size = " + num(sys.cell_size) + " diameters asks for " + brief(cells) + " cells for " +
                  std::to_string(sys.particles) +
                  " particles, more than 64 per particle + 1e6 (0 chooses the edge from the density)");
}

// The box's edges, as the simulation will make them (volume N / n with the
// aspect's proportions), against the largest diameter: a periodic edge
// needs three cells at least one diameter wide, and a vibrated box room
// above the plate's highest point.
void check_box_edges(const SystemSpec& sys, Errors& err, const Checked& ok) {
  const bool amplitude_ok = std::isfinite(sys.base.amplitude) && sys.base.amplitude >= 0.0;
  if (!(ok.density && ok.aspect && ok.species && sys.particles >= 1 && amplitude_ok)) return;
  const std::array<double, 3> edges = box_edges(sys);
  const bool vibrated = sys.boundary == Boundary::vibrated;
  const double d_max = ok.max_diameter;
  for (int d = 0; d < 3; ++d) {
    const double edge = edges[static_cast<std::size_t>(d)];
    const bool periodic = d < 2 || !vibrated;
    if (periodic && edge < 3.0 * d_max)
      err.push_back(std::string("the box is too small: its ") + kAxis[d] + " edge (" + brief(edge) +
                    ", from system.particles, number_density and box_aspect) is periodic and must be at least 3 "
                    "diameters long");
    if (!periodic && edge < sys.base.amplitude + 2.0 * d_max)
      err.push_back("the box is too low: its height (" + brief(edge) +
                    ", from system.particles, number_density and box_aspect) must be at least base.amplitude + 2 "
                    "diameters");
  }
  check_cell_count(sys, edges, d_max, err);
}

// A pair matrix's entries: each in range, and the matrix symmetric. `key`
// names it, `range` says what its entries must be ("(0, 1]").
using EntryOk = bool (*)(double);
void check_matrix_entries(const std::vector<double>& m, std::size_t S, const std::string& key, EntryOk ok,
                          const std::string& range, Errors& err) {
  // The upper triangle; the lower one only where it differs (asymmetric).
  for (std::size_t i = 0; i < S; ++i)
    for (std::size_t j = 0; j < S; ++j) {
      const double e = m[i * S + j];
      if (i > j && (e == m[j * S + i] || (std::isnan(e) && std::isnan(m[j * S + i])))) continue;
      if (!ok(e))
        err.push_back(key + "[" + std::to_string(i) + "][" + std::to_string(j) + "] must be in " + range + " (got " +
                      num(e) + ")");
    }
  for (std::size_t i = 0; i < S; ++i)
    for (std::size_t j = i + 1; j < S; ++j) {
      const double a = m[i * S + j], b = m[j * S + i];
      if (a != b && !(std::isnan(a) && std::isnan(b)))
        err.push_back(key + " must be symmetric: [" + std::to_string(i) + "][" + std::to_string(j) + "] = " + num(a) +
                      " but [" + std::to_string(j) + "][" + std::to_string(i) + "] = " + num(b));
    }
}

// A pair matrix of the right size, with entries that pass `ok`; one value for
// every pair (the config's `restitution = 1.2`) is reported once.
Errors check_pair_matrix(const std::vector<double>& matrix, std::size_t S, const std::string& key, EntryOk ok,
                         const std::string& range) {
  Errors err;
  if (matrix.size() != S * S) {
    err.push_back(key + " must be a " + std::to_string(S) + " x " + std::to_string(S) + " matrix for " +
                  std::to_string(S) + " species (got " + std::to_string(matrix.size()) + " entries)");
  } else if (S > 0 && !ok(matrix[0]) &&
             std::all_of(matrix.begin(), matrix.end(), [&](double e) { return e == matrix[0]; })) {
    err.push_back(key + " must be in " + range + " (got " + num(matrix[0]) + ")");
  } else {
    check_matrix_entries(matrix, S, key, ok, range, err);
  }
  return err;
}

void check_base_and_lid(const SystemSpec& sys, Errors& err) {
  const PlateSpec& base = sys.base;
  const std::size_t S = sys.species.size();
  if (!(std::isfinite(base.amplitude) && base.amplitude >= 0.0))
    err.push_back("base.amplitude must be zero or positive (got " + num(base.amplitude) + ")");
  if (!(std::isfinite(base.frequency) && base.frequency > 0.0))
    err.push_back("base.frequency must be positive (got " + num(base.frequency) + ")");
  if (!base.restitution.empty() && base.restitution.size() != S)
    err.push_back("base.restitution must have one value per species (" + std::to_string(S) + "), got " +
                  std::to_string(base.restitution.size()));
  // A completely inelastic plate (e_w = 0) leaves a grain at rest on it: only
  // a plate that carries grains can have it.
  const bool carries = rest_speed_of(sys) > 0.0;
  for (std::size_t a = 0; a < base.restitution.size(); ++a) {
    const double e = base.restitution[a];
    const std::string key = "base.restitution[" + std::to_string(a) + "]";
    if (e == 0.0 && !carries)
      err.push_back(key + " = 0 (completely inelastic) needs a plate that carries the grains it stops: "
                          "system.gravity > 0, base.model = \"moving\" and base.rest_speed > 0");
    else if (e != 0.0 && !restitution_ok(e))
      err.push_back(key + " must be in [0, 1] (got " + num(e) + ")");
  }
  if (!restitution_ok(sys.lid_restitution))
    err.push_back("lid.restitution must be in (0, 1] (got " + num(sys.lid_restitution) + ")");
  const std::vector<double>& beta = base.tangential_restitution;
  if (!beta.empty() && beta.size() != S)
    err.push_back("base.tangential_restitution must have one value per species (" + std::to_string(S) + "), got " +
                  std::to_string(beta.size()));
  for (std::size_t a = 0; a < beta.size(); ++a)
    if (!tangential_ok(beta[a]))
      err.push_back("base.tangential_restitution[" + std::to_string(a) + "] must be in [-1, 1] (got " + num(beta[a]) +
                    ")");
  if (!tangential_ok(sys.lid_tangential_restitution))
    err.push_back("lid.tangential_restitution must be in [-1, 1] (got " + num(sys.lid_tangential_restitution) + ")");
}

void check_restitution_model(const SystemSpec& sys, Errors& err) {
  if (!(std::isfinite(sys.viscoelastic_delta) && sys.viscoelastic_delta >= 0.0))
    err.push_back("collisions.viscoelastic_delta must be zero or positive (got " + num(sys.viscoelastic_delta) + ")");
}

// Grains carried by the plate: a speed of at least zero, and a plate that can
// carry them (the fixed velocity-kick plane has no motion to carry them with).
void check_rest_speed(const SystemSpec& sys, Errors& err) {
  if (!sys.base.rest_speed) return;
  const double v = *sys.base.rest_speed;
  if (!(std::isfinite(v) && v >= 0.0))
    err.push_back("base.rest_speed must be zero (no grain rides the plate) or positive (got " + num(v) + ")");
  else if (v > 0.0 && sys.base.model == PlateModel::velocity_kick)
    err.push_back("base.rest_speed = " + num(v) +
                  " asks the plate to carry grains, which the fixed velocity-kick plane cannot (it hands out "
                  "v_b(t) but does not move): use base.model = \"moving\", or leave base.rest_speed out");
  else if (v > 0.0 && is_rough(sys))
    err.push_back("base.rest_speed = " + num(v) +
                  " asks the plate to carry grains, which rough spheres cannot ride (a carried grain does not "
                  "spin): set every tangential_restitution to -1 (smooth), or leave base.rest_speed out");
}

void check_sample_interval(const RunSpec& run, bool time_ok, Errors& err) {
  if (!(std::isfinite(run.sample_interval) && run.sample_interval > 0.0)) {
    err.push_back("run.sample_interval must be positive (got " + num(run.sample_interval) + ")");
  } else if (time_ok && run.sample_interval > run.time) {
    err.push_back("run.sample_interval = " + num(run.sample_interval) + " is longer than run.time = " +
                  num(run.time) + ": there would be no sample after the start");
  } else if (time_ok && std::isfinite(run.relax_time) &&
             (run.time + std::max(run.relax_time, 0.0)) / run.sample_interval > kMaxSamples) {
    err.push_back("run.sample_interval = " + num(run.sample_interval) + " gives " +
                  approx((run.time + run.relax_time) / run.sample_interval) + " samples over the run; at most " +
                  approx(kMaxSamples) + " are allowed");
  }
}

void check_snapshot_interval(const RunSpec& run, std::size_t particles, bool time_ok, Errors& err) {
  if (!(std::isfinite(run.snapshot_interval) && run.snapshot_interval >= 0.0)) {
    err.push_back("run.snapshot_interval must be zero (no snapshots) or positive (got " +
                  num(run.snapshot_interval) + ")");
    return;
  }
  if (!(run.snapshot_interval > 0.0 && time_ok && std::isfinite(run.relax_time))) return;
  const double frames = std::floor((run.time + std::max(run.relax_time, 0.0)) / run.snapshot_interval) + 1.0;
  if (frames * static_cast<double>(particles) > kMaxSnapshotParticleFrames)
    err.push_back("run.snapshot_interval = " + num(run.snapshot_interval) + " stores " + approx(frames) +
                  " snapshots of " + std::to_string(particles) + " particles, too much data (at most " +
                  approx(kMaxSnapshotParticleFrames) + " particle-frames); choose a larger interval");
}

void check_run_times(const RunSpec& run, std::size_t particles, Errors& err) {
  if (!(std::isfinite(run.initial_temperature) && run.initial_temperature > 0.0))
    err.push_back("run.initial_temperature must be positive (got " + num(run.initial_temperature) + ")");
  if (!(std::isfinite(run.relax_time) && run.relax_time >= 0.0))
    err.push_back("run.relax_time must be zero or positive (got " + num(run.relax_time) + ")");
  const bool time_ok = std::isfinite(run.time) && run.time > 0.0;
  if (!time_ok) err.push_back("run.time must be positive (got " + num(run.time) + ")");
  check_sample_interval(run, time_ok, err);
  check_snapshot_interval(run, particles, time_ok, err);
}

// One waiting time of the VACF: on the sampling grid, with all its origins
// within the run.
void check_waiting_time(const RunSpec& run, double tw, bool spacing_ok, Errors& err) {
  const bool time_ok = std::isfinite(run.time) && run.time > 0.0;
  const bool sample_ok = std::isfinite(run.sample_interval) && run.sample_interval > 0.0;
  const std::string name = "vacf.waiting_times: " + num(tw);
  if (time_ok && tw > run.time) {
    err.push_back(name + " is beyond run.time = " + num(run.time));
  } else if (sample_ok && !sampling_grid::contains(tw, run.sample_interval)) {
    err.push_back(name + " is not a multiple of run.sample_interval = " + num(run.sample_interval) +
                  " (the velocities are correlated at the samples)");
  } else if (time_ok && spacing_ok && run.vacf_origins > 1) {
    const double last = tw + (run.vacf_origins - 1) * run.vacf_origin_spacing;
    if (last > run.time)
      err.push_back("vacf.waiting_times: the last time origin for " + num(tw) + " (" + num(tw) + " + " +
                    std::to_string(run.vacf_origins - 1) + " x vacf.origin_spacing = " + approx(last) +
                    ") is beyond run.time = " + num(run.time));
  }
}

void check_vacf(const RunSpec& run, Errors& err) {
  if (run.vacf_origins < 1)
    err.push_back("vacf.origins must be at least 1 (got " + std::to_string(run.vacf_origins) + ")");
  const bool sample_ok = std::isfinite(run.sample_interval) && run.sample_interval > 0.0;
  const bool spacing_ok = std::isfinite(run.vacf_origin_spacing) && run.vacf_origin_spacing > 0.0;
  if (!spacing_ok)
    err.push_back("vacf.origin_spacing must be positive (got " + num(run.vacf_origin_spacing) + ")");
  else if (run.vacf_origins > 1 && sample_ok && !sampling_grid::contains(run.vacf_origin_spacing, run.sample_interval))
    err.push_back("vacf.origin_spacing = " + num(run.vacf_origin_spacing) +
                  " is not a multiple of run.sample_interval = " + num(run.sample_interval) +
                  " (the origins must be samples)");
  std::set<double> seen;
  for (double tw : run.vacf_waiting_times) {
    if (!(std::isfinite(tw) && tw >= 0.0)) {
      err.push_back("vacf.waiting_times: " + num(tw) + " must be zero or positive");
      continue;
    }
    if (!seen.insert(tw).second) err.push_back("vacf.waiting_times: " + num(tw) + " appears twice");
    check_waiting_time(run, tw, spacing_ok, err);
  }
}

void check_profiles(const RunSpec& run, Errors& err) {
  if (run.profile_bins < 1)
    err.push_back("profiles.bins must be at least 1 (got " + std::to_string(run.profile_bins) + ")");
  else if (run.profile_bins > kMaxProfileBins)
    err.push_back("profiles.bins must be at most " + std::to_string(kMaxProfileBins) + " (got " +
                  std::to_string(run.profile_bins) + ")");
}

}  // namespace

std::vector<std::string> validate_restitution(const std::vector<double>& matrix, std::size_t species) {
  return check_pair_matrix(matrix, species, "collisions.restitution", restitution_ok, "(0, 1]");
}

std::vector<std::string> validate_tangential_restitution(const std::vector<double>& matrix, std::size_t species) {
  return check_pair_matrix(matrix, species, "collisions.tangential_restitution", tangential_ok, "[-1, 1]");
}

std::vector<std::string> validate(const Spec& spec) {
  const SystemSpec& sys = spec.system;
  Errors err;
  Checked ok;
  check_particles_and_density(sys, err, ok);
  check_box_aspect(sys, err, ok);
  check_gravity_and_cells(sys, err);
  check_species(sys, err, ok);
  check_box_edges(sys, err, ok);
  for (std::string& e : validate_restitution(sys.restitution, sys.species.size())) err.push_back(std::move(e));
  if (!sys.tangential_restitution.empty())
    for (std::string& e : validate_tangential_restitution(sys.tangential_restitution, sys.species.size()))
      err.push_back(std::move(e));
  check_restitution_model(sys, err);
  if (!(std::isfinite(sys.tc) && sys.tc >= 0.0))
    err.push_back("collisions.tc must be zero (off) or positive (got " + num(sys.tc) + ")");
  check_base_and_lid(sys, err);
  check_rest_speed(sys, err);
  check_run_times(spec.run, sys.particles, err);
  check_vacf(spec.run, err);
  check_profiles(spec.run, err);
  return err;
}

}  // namespace granmix
