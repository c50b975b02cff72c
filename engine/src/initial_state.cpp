#include "initial_state.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>

#include "granmix/simulation.hpp"
#include "random.hpp"

namespace granmix {
namespace {

// Where particle centres may go: inside the box, a radius away from walls.
struct Region {
  std::array<double, 3> lo, hi;
};

Region placement_region(const Model& model) {
  Region reg{};
  for (int d = 0; d < 3; ++d) {
    reg.lo[d] = 0.0;
    reg.hi[d] = model.box[d];
  }
  if (model.vibrated) {
    const double half = 0.5 * model.max_diameter;
    reg.lo[2] = half;
    reg.hi[2] = model.box[2] - half;
  }
  return reg;
}

}  // namespace

std::array<int, 3> insertion_grid_counts(const Model& model, std::size_t n) {
  const double volume = model.box[0] * model.box[1] * model.box[2];
  const double width = std::max(model.max_diameter, std::cbrt(volume / (2.0 * static_cast<double>(std::max<std::size_t>(n, 1)))));
  std::array<int, 3> count{};
  for (int d = 0; d < 3; ++d) count[d] = std::max(1, static_cast<int>(std::floor(model.box[d] / width)));
  return count;
}

namespace {

// A hash grid for the overlap test while inserting.
class InsertionGrid {
 public:
  InsertionGrid(const Model& model, std::size_t n) {
    count_ = insertion_grid_counts(model, n);
    for (int d = 0; d < 3; ++d) width_[d] = model.box[d] / count_[d];
    head_.assign(static_cast<std::size_t>(count_[0]) * count_[1] * count_[2], -1);
    next_.assign(n, -1);
  }
  bool fits(const double* r, double sigma_i, const std::vector<double>& pos, const std::vector<std::uint8_t>& sp,
            const Model& m) const {
    const auto c = coords(r);
    for (int oz = -1; oz <= 1; ++oz)
      for (int oy = -1; oy <= 1; ++oy)
        for (int ox = -1; ox <= 1; ++ox) {
          std::array<int, 3> nc{c[0] + ox, c[1] + oy, c[2] + oz};
          bool skip = false;
          for (int d = 0; d < 3; ++d) {
            if (nc[d] >= 0 && nc[d] < count_[d]) continue;
            if (m.periodic[d]) {
              nc[d] = (nc[d] + count_[d]) % count_[d];
            } else {
              skip = true;
            }
          }
          if (skip) continue;
          for (int j = head_[index(nc)]; j >= 0; j = next_[j]) {
            double d2 = 0.0;
            for (int d = 0; d < 3; ++d) {
              double dx = pos[3 * j + d] - r[d];
              if (m.periodic[d]) dx -= m.box[d] * std::round(dx / m.box[d]);
              d2 += dx * dx;
            }
            const double contact = 0.5 * (sigma_i + m.diameter[sp[j]]);
            if (d2 < contact * contact) return false;
          }
        }
    return true;
  }
  void add(int i, const double* r) {
    const std::size_t cell = index(coords(r));
    next_[i] = head_[cell];
    head_[cell] = i;
  }

 private:
  std::array<int, 3> coords(const double* r) const {
    std::array<int, 3> c;
    for (int d = 0; d < 3; ++d) c[d] = std::clamp(static_cast<int>(r[d] / width_[d]), 0, count_[d] - 1);
    return c;
  }
  std::size_t index(const std::array<int, 3>& c) const {
    return (static_cast<std::size_t>(c[2]) * count_[1] + c[1]) * count_[0] + c[0];
  }
  std::array<int, 3> count_{};
  std::array<double, 3> width_{};
  std::vector<int> head_, next_;
};

// Heights from a species' barometric distribution between the region's
// bottom and top, n_a(z) ~ exp(-m_a g z / T0) (the ideal gas in equilibrium
// under gravity at temperature T0), by inverting its cumulative
// distribution; one uniform number per height, as a uniform height takes.
// Without gravity or at T0 = 0 (no height scale) the height is uniform.
class HeightDraw {
 public:
  HeightDraw(const Model& model, const Region& reg, double temperature, bool barometric)
      : lo_(reg.lo[2]), extent_(reg.hi[2] - reg.lo[2]) {
    for (double m : model.mass)
      rate_.push_back(barometric && model.vibrated && model.gravity > 0.0 && temperature > 0.0
                          ? m * model.gravity / temperature
                          : 0.0);
  }
  bool active() const {
    return std::any_of(rate_.begin(), rate_.end(), [&](double k) { return k * extent_ > 1e-12; });
  }
  double operator()(std::uint8_t species, double u) const {
    const double k = rate_[species];
    if (!(k * extent_ > 1e-12)) return lo_ + u * extent_;
    // z - lo = -ln(1 - u (1 - exp(-k L))) / k, within [0, L]
    return lo_ + std::min(extent_, -std::log1p(-u * -std::expm1(-k * extent_)) / k);
  }

 private:
  double lo_, extent_;
  std::vector<double> rate_;
};

bool insert_randomly(const Model& model, Random& rng, InitialState& s, const HeightDraw& height) {
  const Region reg = placement_region(model);
  const std::size_t n = model.particles;
  InsertionGrid grid(model, n);
  constexpr int kAttempts = 2000;
  // The largest spheres first: a big sphere finds no room among many small
  // ones long before the gas is dense (diameters 5 and 1, small ones first:
  // refused at packing fraction 0.175). Stable, so that equal diameters keep
  // the particles' order (and the pinned trajectories).
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return model.diameter[s.species[a]] > model.diameter[s.species[b]];
  });
  for (const std::size_t i : order) {
    const double sigma = model.diameter[s.species[i]];
    bool placed = false;
    for (int attempt = 0; attempt < kAttempts && !placed; ++attempt) {
      double r[3];
      for (int d = 0; d < 2; ++d) r[d] = reg.lo[d] + rng.uniform() * (reg.hi[d] - reg.lo[d]);
      r[2] = height(s.species[i], rng.uniform());
      if (grid.fits(r, sigma, s.position, s.species, model)) {
        for (int d = 0; d < 3; ++d) s.position[3 * i + d] = r[d];
        grid.add(static_cast<int>(i), r);
        placed = true;
      }
    }
    if (!placed) return false;
  }
  return true;
}

// Face-centred cubic sites filling the region, a random subset of them taken.
bool place_on_lattice(const Model& model, Random& rng, InitialState& s) {
  const Region reg = placement_region(model);
  const std::size_t n = model.particles;
  const double extent[3] = {reg.hi[0] - reg.lo[0], reg.hi[1] - reg.lo[1], reg.hi[2] - reg.lo[2]};
  // the largest lattice constant a with enough sites: 4 sites per a^3 cell
  double a = std::cbrt(4.0 * extent[0] * extent[1] * extent[2] / static_cast<double>(n));
  std::array<int, 3> cells{};
  for (;;) {
    std::size_t sites = 4;
    for (int d = 0; d < 3; ++d) {
      cells[d] = std::max(1, static_cast<int>(std::floor(extent[d] / a)));
      sites *= static_cast<std::size_t>(cells[d]);
    }
    if (sites >= n) break;
    a *= 0.99;
  }
  std::array<double, 3> spacing{};
  for (int d = 0; d < 3; ++d) spacing[d] = extent[d] / cells[d];
  const double nearest = 0.5 * std::sqrt(spacing[0] * spacing[0] + spacing[1] * spacing[1]);
  const double nearest_min = std::min({nearest, 0.5 * std::hypot(spacing[1], spacing[2]),
                                       0.5 * std::hypot(spacing[0], spacing[2])});
  if (nearest_min < model.max_diameter) return false;
  static constexpr double kBasis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  std::vector<std::array<double, 3>> sites;
  for (int z = 0; z < cells[2]; ++z)
    for (int y = 0; y < cells[1]; ++y)
      for (int x = 0; x < cells[0]; ++x)
        for (const auto& b : kBasis) {
          const int c[3] = {x, y, z};
          std::array<double, 3> r{};
          for (int d = 0; d < 3; ++d) r[d] = reg.lo[d] + (c[d] + b[d] + 0.25) * spacing[d];
          sites.push_back(r);
        }
  // Fisher-Yates with our own generator (std::shuffle is implementation-defined)
  for (std::size_t i = sites.size() - 1; i > 0; --i) {
    const std::size_t j = static_cast<std::size_t>(rng.uniform() * static_cast<double>(i + 1));
    std::swap(sites[i], sites[std::min(j, i)]);
  }
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) s.position[3 * i + d] = sites[i][d];
  return true;
}

void draw_velocities(const Model& model, double temperature, Random& rng, InitialState& s) {
  const std::size_t n = model.particles;
  double momentum[3] = {0, 0, 0};
  double total_mass = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double m = model.mass[s.species[i]];
    const double width = std::sqrt(temperature / m);
    for (int d = 0; d < 3; ++d) {
      s.velocity[3 * i + d] = width * rng.normal();
      momentum[d] += m * s.velocity[3 * i + d];
    }
    total_mass += m;
  }
  // Zero total momentum, except for a single particle (a ball on the plate),
  // which it would leave at rest whatever the temperature.
  const double keep = n == 1 ? 0.0 : 1.0;
  double twice_kinetic = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double m = model.mass[s.species[i]];
    for (int d = 0; d < 3; ++d) {
      s.velocity[3 * i + d] -= keep * momentum[d] / total_mass;
      twice_kinetic += m * s.velocity[3 * i + d] * s.velocity[3 * i + d];
    }
  }
  if (twice_kinetic <= 0.0) return;  // zero temperature
  const double scale = std::sqrt(3.0 * static_cast<double>(n) * temperature / twice_kinetic);
  for (double& v : s.velocity) v *= scale;
}

// Rough spheres: Gaussian angular velocities at the rotational temperature
// T (each component of variance T / I_a), scaled so that sum I w^2 = 3 N T
// exactly, as the velocities are. Drawn after the velocities, so that the
// positions and velocities of a seed are those of smooth spheres.
void draw_angular_velocities(const Model& model, double temperature, Random& rng, InitialState& s) {
  const std::size_t n = model.particles;
  s.angular_velocity.assign(3 * n, 0.0);
  double twice_rotational = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double inertia = model.moment_of_inertia(s.species[i]);
    const double width = std::sqrt(temperature / inertia);
    for (int d = 0; d < 3; ++d) {
      const double w = width * rng.normal();
      s.angular_velocity[3 * i + d] = w;
      twice_rotational += inertia * w * w;
    }
  }
  if (twice_rotational <= 0.0) return;
  const double scale = std::sqrt(3.0 * static_cast<double>(n) * temperature / twice_rotational);
  for (double& w : s.angular_velocity) w *= scale;
}

// The lowest initial temperature, 2^k T0 (k = 1 ... 12), at which the
// barometric heights fit, or 0 when none does: tried on a copy of the
// generator and of the state, so the run's own start is unchanged.
double barometric_temperature(const Model& model, double t0, const Random& rng, const InitialState& s) {
  const Region reg = placement_region(model);
  for (int k = 1; k <= 12; ++k) {
    const double t = std::ldexp(t0, k);
    Random trial_rng = rng;
    InitialState trial = s;
    if (insert_randomly(model, trial_rng, trial, HeightDraw(model, reg, t, true))) return t;
  }
  return 0.0;
}

// Under gravity a bed too dense for the barometric heights at T0 starts at
// heights spread evenly (or on the lattice) and falls in the relaxation,
// which heats it: the note says so and names the key that avoids it.
std::string barometric_fallback_note(const Model& model, double t0, const Random& rng, const InitialState& s,
                                     bool lattice) {
  char text[512];
  const double fits = barometric_temperature(model, t0, rng, s);
  char cure[160];
  if (fits > 0.0)
    std::snprintf(cure, sizeof cure, "run.initial_temperature = %g fits them (%g does not)", fits, 0.5 * fits);
  else
    std::snprintf(cure, sizeof cure, "no run.initial_temperature up to %g fits them: lower system.number_density",
                  std::ldexp(t0, 12));
  std::snprintf(text, sizeof text,
                "the barometric heights at run.initial_temperature = %g do not fit at the bottom of this bed; its "
                "grains start %s and the relaxation heats them as they fall, so T at tau = 0 is above %g; %s",
                t0, lattice ? "on a lattice" : "at heights spread evenly", t0, cure);
  return text;
}

}  // namespace

InitialState make_initial_state(const Model& model, const RunSpec& run) {
  Random rng(run.seed);
  InitialState s;
  const std::size_t n = model.particles;
  s.position.assign(3 * n, 0.0);
  s.velocity.assign(3 * n, 0.0);
  s.species.reserve(n);
  const auto counts = species_counts(model.particles, model.fraction);
  for (std::size_t a = 0; a < counts.size(); ++a) s.species.insert(s.species.end(), counts[a], static_cast<std::uint8_t>(a));
  // Under gravity the barometric heights first; where the bed is too dense
  // for them (the hard spheres do not fit at the bottom) uniform heights, and
  // the lattice when even those do not fit, with a note (s.note). Without
  // gravity the first try is the uniform one.
  const Region reg = placement_region(model);
  const HeightDraw barometric(model, reg, run.initial_temperature, true);
  const Random before = rng;
  bool placed = insert_randomly(model, rng, s, barometric);
  const bool fell_back = !placed && barometric.active();
  if (fell_back) placed = insert_randomly(model, rng, s, HeightDraw(model, reg, run.initial_temperature, false));
  const bool lattice = !placed;
  if (!placed) placed = place_on_lattice(model, rng, s);
  if (fell_back && placed) s.note = barometric_fallback_note(model, run.initial_temperature, before, s, lattice);
  if (!placed) {
    double occupied = 0.0;  // volume of the spheres
    for (std::size_t a = 0; a < counts.size(); ++a)
      occupied += static_cast<double>(counts[a]) * M_PI / 6.0 * std::pow(model.diameter[a], 3);
    char fraction[32];
    std::snprintf(fraction, sizeof fraction, "%.3g", occupied / (model.box[0] * model.box[1] * model.box[2]));
    throw SpecError("cannot place " + std::to_string(n) +
                    " non-overlapping particles in the box: the number density is too high (packing fraction " +
                    fraction + ")");
  }
  draw_velocities(model, run.initial_temperature, rng, s);
  if (model.rough) draw_angular_velocities(model, run.initial_temperature, rng, s);
  return s;
}

}  // namespace granmix
