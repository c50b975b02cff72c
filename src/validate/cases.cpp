// The reference cases. Conventions: lengths in sigma, masses in m_A, k_B = 1,
// T_a = m_a <v^2>_a / 3; every simulation starts at T = 1 with a fixed seed
// (case_seed). "collisions per particle" is 2 x pair collisions / N.
//
// Statistical errors are one standard error, from
//   * "blocks": contiguous pieces of one run, each many collision times long
//     (the block length is stated per case and chosen from the theoretical
//     relaxation time of the measured quantity), or
//   * "seeds": independent replicas with different seeds.
//
// Every theory comparison passes when |measured - theory| <= systematic
// allowance + 3 standard errors. The systematic allowance is what the theory
// is known to leave out at that state point; each is justified where it is set.
#include "validate/cases.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <memory>
#include <mutex>
#include <numbers>
#include <set>
#include <sstream>
#include <thread>

#include "granmix/simulation.hpp"
#include "granmix/rough_theory.hpp"
#include "granmix/theory.hpp"
#include "validate/statistics.hpp"

namespace granmix::validation {

namespace th = granmix::theory;

std::uint64_t case_seed(std::uint64_t base, int c, int k) {
  return base * 100000ULL + static_cast<std::uint64_t>(c) * 1000ULL + static_cast<std::uint64_t>(k);
}

void run_parallel(std::vector<std::function<void()>>& tasks, int jobs) {
  std::atomic<std::size_t> next{0};
  std::exception_ptr first_error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= tasks.size()) return;
      try {
        tasks[i]();
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!first_error) first_error = std::current_exception();
      }
    }
  };
  const int n = std::max(1, std::min<int>(jobs, static_cast<int>(tasks.size())));
  std::vector<std::thread> threads;
  for (int t = 1; t < n; ++t) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  if (first_error) std::rethrow_exception(first_error);
}

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kMassRatio = 0.1;  // m_B / m_A of the paper's mixture

// ---------------------------------------------------------------------------
// Sizes of the two modes
// ---------------------------------------------------------------------------

struct Params {
  // case 1: elastic one-species gas
  std::size_t c1_particles;
  int c1_blocks;
  double c1_block_collisions;  // collisions per particle in one block
  // case 2: elastic binary relaxation
  std::size_t c2_particles;
  int c2_blocks;
  // case 3: self-diffusion
  std::size_t c3_particles;
  int c3_blocks;
  int c3_origins;  // VACF time origins per block
  // case 4: one-species HCS
  double c4_density;
  std::size_t c4_max_particles;
  int c4_replicas;
  double c4_collisions;  // collisions per particle at the end of the run
  // case 5: binary HCS
  std::size_t c5_particles;
  int c5_replicas;
  int c5_blocks;  // blocks of 3 relaxation times after skipping 6
  // vibrated runs (cases 5 and 6)
  std::size_t vib_particles;
  double vib_relax, vib_time;
  int vib_blocks;
  // case 7: rough HCS and the elastic perfectly rough gas
  std::size_t c7_particles;
  int c7_replicas;
  int c7_blocks;
  // case 8: viscoelastic and constant-e cooling to late times
  std::size_t c8_particles;
  int c8_replicas;
  double c8_time;  // in units of the Haff time 2/zeta(T0)
};

Params params_for(bool quick) {
  if (quick) return Params{4000, 16, 10.0, 4000, 10, 4000, 12, 8, 0.05, 4000, 8, 40.0,
                           8000, 3, 3, 2000, 20.0, 1000.0, 5,
                           2000, 3, 4, 2000, 3, 100.0};
  return Params{8000, 24, 25.0, 10000, 24, 8000, 24, 10, 0.02, 20000, 8, 60.0,
                20000, 4, 8, 10000, 100.0, 3000.0, 10,
                8000, 4, 8, 8000, 4, 300.0};
}

// ---------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------

struct Context {
  Options options;
  Params p;
  std::mutex log_mutex;
  std::atomic<int> done{0};
  int total = 0;
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();

  void log(const std::string& what, double seconds) {
    if (!options.progress) return;
    std::lock_guard<std::mutex> lock(log_mutex);
    const int k = ++done;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    std::fprintf(stderr, "[validate %3d/%d, %6.1f s] %s (%.1f s)\n", k, total, wall, what.c_str(), seconds);
  }
};

struct Timer {
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); }
};

std::string fmt(const char* f, double a) {
  char buf[128];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}
std::string fmt(const char* f, double a, double b) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

double density_of(double phi) { return 6.0 * phi / kPi; }  // unit spheres

std::vector<SpeciesSpec> one_species() { return {SpeciesSpec{"A", 1.0, 1.0, 1.0}}; }
std::vector<SpeciesSpec> binary_species() {
  return {SpeciesSpec{"A", 1.0, 1.0, 0.5}, SpeciesSpec{"B", kMassRatio, 1.0, 0.5}};
}

// A fully periodic box of unit spheres, every pair with restitution e.
Spec periodic_spec(std::size_t particles, double n, const std::vector<SpeciesSpec>& species, double e,
                   std::uint64_t seed) {
  Spec s = default_binary_spec();
  s.system.particles = particles;
  s.system.number_density = n;
  s.system.boundary = Boundary::periodic;
  s.system.gravity = 0.0;
  s.system.species = species;
  s.system.restitution.assign(species.size() * species.size(), e);
  s.system.base.restitution.clear();
  s.run.seed = seed;
  s.run.initial_temperature = 1.0;
  s.run.relax_time = 0.0;
  s.run.time = 1.0;
  s.run.sample_interval = 1.0;
  s.run.snapshot_interval = 0.0;
  s.run.vacf_waiting_times.clear();
  return s;
}

// Per-species temperatures m_a <v^2>_a / 3 of a snapshot.
std::vector<double> species_temperatures(const Snapshot& s, const std::vector<SpeciesSpec>& species) {
  std::vector<double> sum(species.size(), 0.0), count(species.size(), 0.0);
  for (std::size_t i = 0; i < s.species.size(); ++i) {
    const std::size_t a = s.species[i];
    const double* v = &s.velocity[3 * i];
    sum[a] += species[a].mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    count[a] += 1.0;
  }
  for (std::size_t a = 0; a < sum.size(); ++a) sum[a] /= 3.0 * count[a];
  return sum;
}

void append_components(const Snapshot& s, std::size_t species, std::vector<double>& out) {
  for (std::size_t i = 0; i < s.species.size(); ++i)
    if (s.species[i] == species)
      for (int d = 0; d < 3; ++d) out.push_back(s.velocity[3 * i + static_cast<std::size_t>(d)]);
}

// Index of dispersion of cell counts, Var(N_c) / <N_c> / (1 - 1/M) on an m^3
// grid (the factor removes the multinomial constraint sum N_c = N). For a
// homogeneous fluid it tends to the structure factor S(k -> 0); a clustering
// gas gives values well above it.
double density_dispersion(const Snapshot& s, int m) {
  const std::size_t cells = static_cast<std::size_t>(m) * m * m;
  std::vector<double> count(cells, 0.0);
  const std::size_t n = s.species.size();
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t idx = 0;
    for (int d = 0; d < 3; ++d) {
      double x = s.position[3 * i + static_cast<std::size_t>(d)] / s.box[static_cast<std::size_t>(d)];
      x -= std::floor(x);
      const int c = std::min(m - 1, static_cast<int>(x * m));
      idx = idx * static_cast<std::size_t>(m) + static_cast<std::size_t>(c);
    }
    count[idx] += 1.0;
  }
  const double mean = static_cast<double>(n) / static_cast<double>(cells);
  double var = 0.0;
  for (double c : count) var += (c - mean) * (c - mean);
  var /= static_cast<double>(cells);
  return var / mean / (1.0 - 1.0 / static_cast<double>(cells));
}

// Carnahan-Starling structure factor at k -> 0, S(0) = n T kappa_T =
// (1 - phi)^4 / (1 + 4 phi + 4 phi^2 - 4 phi^3 + phi^4) (from d(phi Z)/d phi).
double cs_structure_factor_zero(double phi) {
  const double den = 1.0 + 4.0 * phi + 4.0 * phi * phi - 4.0 * phi * phi * phi + phi * phi * phi * phi;
  return std::pow(1.0 - phi, 4) / den;
}

// Grid size for density_dispersion: at least ~50 particles a cell, 3..6 cells a side.
int dispersion_grid(std::size_t particles) {
  int m = 6;
  while (m > 3 && static_cast<double>(particles) / (m * m * m) < 50.0) --m;
  return m;
}
int grid_cells(std::size_t particles) {
  const int m = dispersion_grid(particles);
  return m * m * m;
}

std::string blocks_text(std::size_t n) { return std::to_string(n) + " blocks"; }

// A row of `quantity` measured as `est` (mean and standard error), the
// error from `error_source` ("16 blocks", "4 seeds"); theory and check to set.
Row measured_row(const std::string& name, const std::string& quantity, const stats::Estimate& est,
                 const std::string& error_source) {
  Row row{name, quantity};
  row.measured = est.mean;
  row.error = est.error;
  row.error_source = error_source;
  return row;
}

// The two Maxwell-Boltzmann rows of a set of velocity components: chi-square
// (40 bins) and Kolmogorov-Smirnov against N(0, sd^2) with sd fixed, not fitted.
// `what` names the set ("MB" or "MB A"); `note` goes on the chi-square row.
void add_maxwell_boltzmann_rows(std::vector<Row>& rows, const std::string& name, const std::string& what,
                                const std::vector<double>& components, double sd, const std::string& note) {
  const stats::GofResult chi = stats::chi_square_normal(components, 0.0, sd, 40);
  Row c{name, what + ": v components, χ²/dof (40 bins)"};
  c.measured = chi.statistic / chi.dof;
  c.error = std::sqrt(2.0 / chi.dof);
  c.error_source = std::to_string(chi.n) + " values";
  c.theory = 1.0;
  c.check = gof();
  c.p_value = chi.p_value;
  c.note = note;
  rows.push_back(c);
  const stats::GofResult ks = stats::ks_normal(components, 0.0, sd);
  Row d{name, what + ": v components, KS √n·D"};
  d.measured = ks.statistic;
  d.error_source = std::to_string(ks.n) + " values";
  d.theory = std::sqrt(kPi / 2.0) * std::log(2.0);  // mean of the Kolmogorov distribution
  d.check = gof();
  d.p_value = ks.p_value;
  rows.push_back(d);
}

// Relative energy drift of an elastic run: round-off only, ~1e-16 per
// collision with random signs over <= 1e7 collisions.
Row energy_drift_row(const std::string& name, const std::string& quantity, double drift) {
  Row e{name, quantity};
  e.measured = drift;
  e.error_source = "exact";
  e.theory = 0.0;
  e.check = upper_bound(1e-10);
  return e;
}
std::string seeds_text(std::size_t n) { return std::to_string(n) + " seeds"; }

// A case: independent simulations (tasks) and what turns their results into rows.
struct Plan {
  std::vector<std::function<void()>> tasks;
  std::vector<double> cost;  // rough relative cost, to start the longest first
  std::function<std::vector<Row>()> finish;
};

// One task per restitution value and replica, each of the same cost:
// run(slot, e, ie, rep) with slot = ie * replicas + rep.
template <class Run>
void add_replica_tasks(Plan& plan, const std::vector<double>& es, int replicas, double cost, Run run) {
  for (std::size_t ie = 0; ie < es.size(); ++ie)
    for (int rep = 0; rep < replicas; ++rep) {
      const std::size_t slot = ie * static_cast<std::size_t>(replicas) + static_cast<std::size_t>(rep);
      plan.cost.push_back(cost);
      plan.tasks.push_back([run, slot, e = es[ie], ie, rep] { run(slot, e, ie, rep); });
    }
}

// ===========================================================================
// Case 1: elastic one-species gas at phi = 0.01, 0.2, 0.4
// ===========================================================================
//
// Theory. For elastic hard spheres in equilibrium the collision frequency is
// exactly nu = 4 sqrt(pi) n sigma^2 g(sigma) sqrt(T/m) and the pressure
// exactly Z = p/(nT) = 1 + 4 phi g(sigma) (both follow from the contact
// theorem; Chapman & Cowling ch. 16, Hansen & McDonald). The only
// approximation is the contact value: Carnahan-Starling (J. Chem. Phys. 51,
// 635 (1969)). Against accurate MD (Kolafa's fit, quoted by Boublik &
// Nezbeda, Collect. Czech. Chem. Commun. 51, 2301 (1986); the MD data of
// Kolafa, Labik & Malijevsky, PCCP 6, 2335 (2004) agree with it to 1e-4 here)
// CS is low by < 0.01% at phi = 0.01, 0.13% in Z (0.22% in g) at 0.2 and
// 0.29% in Z (0.33% in g) at 0.4. Finite-N (N >= 2000, NVE) corrections are
// O(1/N) ~ 0.05%. Allowances: 0.2%, 0.3%, 0.6%.
//
// Maxwell-Boltzmann: at phi = 0.4 random insertion fails and the engine
// starts from an FCC lattice; it melts within a few collisions per particle
// (phi = 0.4 is below freezing, 0.494). After 50 collisions per particle the
// velocity components are tested against N(0, T/m), T the conserved
// temperature, with a chi-square (40 equal-probability bins) and a KS test,
// pooling snapshots one block (>= 10 collisions per particle, velocity
// memory exp(-6.7)) apart so the values are independent.

struct ElasticRun {
  double phi = 0;
  std::vector<double> nu, z;
  double T = 0, drift = 0;
  bool lattice = false;
  std::vector<double> components;
};

bool looks_like_lattice(const Snapshot& s) {
  std::set<long> xs;
  for (std::size_t i = 0; i < s.species.size(); ++i) xs.insert(std::lround(s.position[3 * i] * 1e6));
  return xs.size() < s.species.size() / 8;
}

// One elastic gas at packing fraction phi: collision frequency, pressure
// and (phi > 0.3) velocity components, block by block.
void run_elastic(Context& ctx, ElasticRun& r, double phi, std::size_t k) {
  const Params& P = ctx.p;
  Timer timer;
  const double n = density_of(phi);
  const double g = th::cs_contact_value(phi);
  const double nu0 = th::enskog_collision_frequency(n, 1.0, g, 1.0, 1.0);
  const double block = P.c1_block_collisions / nu0;
  Spec spec = periodic_spec(P.c1_particles, n, one_species(), 1.0, case_seed(ctx.options.seed, 1, static_cast<int>(k)));
  spec.run.relax_time = (phi > 0.3 ? 50.0 : 20.0) / nu0;  // collisions per particle to relax
  spec.run.time = P.c1_blocks * block;
  spec.run.sample_interval = block;
  Simulation sim(spec);
  r.phi = phi;
  r.lattice = looks_like_lattice(sim.snapshot());
  const double e_start = sim.kinetic_energy();
  sim.advance_to(0.0);
  const double N = static_cast<double>(P.c1_particles);
  r.T = 2.0 * sim.kinetic_energy() / (3.0 * N);
  for (int b = 0; b < P.c1_blocks; ++b) {
    const Counters c0 = sim.counters();
    const double t0 = sim.tau();
    sim.advance_to((b + 1) * block);
    const Counters& c1 = sim.counters();
    const double dt = sim.tau() - t0;
    r.nu.push_back(2.0 * static_cast<double>(c1.pair_collisions - c0.pair_collisions) / (N * dt));
    r.z.push_back(1.0 + (c1.virial - c0.virial) / (3.0 * N * r.T * dt));
    if (phi > 0.3) append_components(sim.snapshot(), 0, r.components);
  }
  r.drift = std::abs(sim.kinetic_energy() / e_start - 1.0);
  ctx.log("case 1: elastic gas phi = " + fmt("%g", phi), timer.seconds());
}

std::vector<Row> elastic_rows(const std::vector<ElasticRun>& runs, const Params& P) {
  std::vector<Row> rows;
  double worst_drift = 0.0;
  for (const ElasticRun& r : runs) {
    const double n = density_of(r.phi);
    const double g = th::cs_contact_value(r.phi);
    // CS error vs accurate MD (Kolafa et al. 2004) plus O(1/N): see above.
    const double allowance = r.phi < 0.1 ? 0.002 : r.phi < 0.3 ? 0.003 : 0.006;
    const std::string name = "1 elastic gas φ=" + fmt("%g", r.phi);
    const stats::Estimate nu = stats::mean_and_error(r.nu);
    Row a = measured_row(name, "collision frequency ν (Enskog, CS g)", nu, blocks_text(nu.pieces));
    a.theory = th::enskog_collision_frequency(n, 1.0, g, r.T, 1.0);
    a.check = band(allowance);
    a.precision = 5;
    if (r.lattice) a.note = "started from the engine's FCC lattice (random insertion impossible), melted over 50 collisions per particle";
    rows.push_back(a);
    const stats::Estimate z = stats::mean_and_error(r.z);
    Row b = measured_row(name, "Z = p/(nT), collision virial vs CS", z, blocks_text(z.pieces));
    b.theory = th::cs_compressibility(r.phi);
    b.check = band(allowance);
    b.precision = 5;
    if (r.phi > 0.1) {
      // The more accurate MD-based formula of Kolafa (quoted by Boublik &
      // Nezbeda, Collect. Czech. Chem. Commun. 51, 2301 (1986)), for context.
      const double f = r.phi;
      const double zk = (1 + f + f * f - 2.0 / 3.0 * f * f * f * (1 + f)) / std::pow(1 - f, 3);
      b.note = "Kolafa's MD-fitted Z = " + fmt("%.5f", zk) + " (CS is low by " +
               fmt("%.2f%%", 100.0 * (zk / b.theory - 1.0)) + "); measured − Kolafa = " +
               fmt("%+.1fσ", (z.mean - zk) / z.error);
    }
    rows.push_back(b);
    worst_drift = std::max(worst_drift, r.drift);
    if (!r.components.empty()) {
      add_maxwell_boltzmann_rows(rows, name, "MB", r.components, std::sqrt(r.T / 1.0),
                                 "variance fixed at T/m with T the conserved temperature (not fitted); snapshots " +
                                     fmt("%g", P.c1_block_collisions) + " collisions per particle apart");
    }
  }
  rows.push_back(energy_drift_row("1 elastic gas", "energy drift |E_end/E_0 - 1|, worst φ", worst_drift));
  return rows;
}

Plan case1(Context& ctx) {
  const std::vector<double> phis{0.01, 0.2, 0.4};
  auto runs = std::make_shared<std::vector<ElasticRun>>(phis.size());
  Plan plan;
  for (std::size_t k = 0; k < phis.size(); ++k) {
    const double phi = phis[k];
    plan.cost.push_back(phi < 0.1 ? 3.0 : 1.0);
    plan.tasks.push_back([&ctx, runs, k, phi] { run_elastic(ctx, (*runs)[k], phi, k); });
  }
  plan.finish = [runs, &P = ctx.p] { return elastic_rows(*runs, P); };
  return plan;
}

// ===========================================================================
// Case 2: elastic binary mixture m_B/m_A = 0.1, relaxing to equilibrium
// ===========================================================================
//
// The engine's initial state is already Maxwellian at equipartition, which
// would make this test trivial. So the mixture (phi = 0.1, x = 1/2, equal
// sizes) is first cooled inelastically (e = 0.5 for 3 equipartition times,
// ~4 collisions per particle), which makes the heavy species much hotter
// (T_A/T_B ~ 3.7) and both distributions non-Maxwellian; then every
// restitution is set to 1 and the elastic gas relaxes for 20 equipartition times (from then on the energy, so
// T = 2E/3N, is conserved exactly). Theory (Boltzmann H-theorem): each species
// becomes Maxwellian with the common T: T_A/T_B = 1, v components ~ N(0, T/m_a).
// The equipartition time 1/lambda_eq is the linearised Enskog relaxation rate of
// ln(T_A/T_B) (from theory::partial_cooling_rates at e = 1). Blocks are
// max(3/lambda_eq, 5/nu_A) long (nu_A: velocity persistence rate of the slow
// heavy species), so block means and snapshot velocities are independent.
// Finite N: the fixed total momentum lowers <T_a> by a factor (1 - m_a/M),
// M = total mass; T_A/T_B = 1 - 4e-4 at N = 4000. Allowance 0.1%.

struct BinaryRelaxRun {
  double ratio_at_switch = 0, T = 0, drift = 0, t_eq = 0, block = 0;
  std::vector<double> ratio_blocks;
  std::vector<double> comp_a, comp_b;
};

// The mixture cooled at e = 0.5, made elastic, and left to relax: T_A/T_B
// in blocks and the species' velocity components.
void run_binary_relaxation(Context& ctx, BinaryRelaxRun& r) {
  const Params& P = ctx.p;
  Timer timer;
  const double phi = 0.1, n = density_of(phi);
  const th::Mixture mix = th::binary_mixture(n, 0.5, 1.0, 1.0, 1.0, kMassRatio, 1.0, 1.0, 1.0);
  const std::vector<double> g = th::contact_values(mix);
  auto f = [&](double u) {
    const auto z = th::partial_cooling_rates(mix, {std::exp(u), 1.0}, g);
    return z[0] - z[1];
  };
  const double h = 1e-3;
  const double lambda_eq = (f(h) - f(-h)) / (2.0 * h);  // at T = 1
  const double nu_a = th::species_velocity_persistence_rates(mix, {1.0, 1.0}, g)[0];
  Spec spec = periodic_spec(P.c2_particles, n, binary_species(), 0.5, case_seed(ctx.options.seed, 2, 0));
  spec.run.relax_time = 2.0 / lambda_eq;  // structure from random insertion
  spec.run.time = 1e7;                    // stopped by hand; samples are not used
  spec.run.sample_interval = 1e6;
  Simulation sim(spec);
  const double t_prep = 3.0 / lambda_eq;
  sim.advance_to(t_prep);
  const Snapshot at_switch = sim.snapshot();
  const auto temps = species_temperatures(at_switch, binary_species());
  r.ratio_at_switch = temps[0] / temps[1];
  sim.set_restitution({1.0, 1.0, 1.0, 1.0});
  const double e_switch = sim.kinetic_energy();
  const double N = static_cast<double>(P.c2_particles);
  r.T = 2.0 * e_switch / (3.0 * N);
  // rates scale as sqrt(T)
  const double slow = 1.0 / std::sqrt(r.T);
  r.t_eq = slow / lambda_eq;
  r.block = std::max(3.0 * r.t_eq, 5.0 * slow / nu_a);
  double t = t_prep + 20.0 * r.t_eq;
  sim.advance_to(t);
  constexpr int kPerBlock = 10;  // ratio samples per block
  for (int b = 0; b < P.c2_blocks; ++b) {
    double sum = 0.0;
    for (int s = 0; s < kPerBlock; ++s) {
      t += r.block / kPerBlock;
      sim.advance_to(t);
      const Snapshot snap = sim.snapshot();
      const auto tt = species_temperatures(snap, binary_species());
      sum += tt[0] / tt[1];
      if (s == kPerBlock - 1) {
        append_components(snap, 0, r.comp_a);
        append_components(snap, 1, r.comp_b);
      }
    }
    r.ratio_blocks.push_back(sum / kPerBlock);
  }
  r.drift = std::abs(sim.kinetic_energy() / e_switch - 1.0);
  ctx.log("case 2: elastic binary relaxation", timer.seconds());
}

std::vector<Row> binary_relaxation_rows(const BinaryRelaxRun& run) {
  std::vector<Row> rows;
  const std::string name = "2 elastic binary";
  Row a{name, "T_A/T_B when made elastic (prepared)"};
  a.measured = run.ratio_at_switch;
  a.error_source = "1 snapshot";
  a.check = info();
  a.note = "cooled at e = 0.5 first so that the relaxation to equipartition is tested; equipartition time " +
           fmt("%.3g", run.t_eq) + ", relaxed 20 of them, blocks " + fmt("%.3g", run.block) + " long";
  rows.push_back(a);
  const stats::Estimate r = stats::mean_and_error(run.ratio_blocks);
  Row b = measured_row(name, "T_A/T_B after relaxation", r, blocks_text(r.pieces));
  b.theory = 1.0;
  b.check = band(0.001);  // finite-N momentum constraint, see above
  b.precision = 5;
  rows.push_back(b);
  const double masses[2] = {1.0, kMassRatio};
  const std::vector<double>* comps[2] = {&run.comp_a, &run.comp_b};
  const char* label[2] = {"A", "B"};
  for (int s = 0; s < 2; ++s) {
    add_maxwell_boltzmann_rows(rows, name, std::string("MB ") + label[s], *comps[s], std::sqrt(run.T / masses[s]),
                               s == 0 ? "variance T/m_a with T = 2E/3N, conserved after the switch (not fitted)" : "");
  }
  rows.push_back(energy_drift_row(name, "energy drift after the switch", run.drift));
  return rows;
}

Plan case2(Context& ctx) {
  auto run = std::make_shared<BinaryRelaxRun>();
  Plan plan;
  plan.cost.push_back(2.0);
  plan.tasks.push_back([&ctx, run] { run_binary_relaxation(ctx, *run); });
  plan.finish = [run] { return binary_relaxation_rows(*run); };
  return plan;
}

// ===========================================================================
// Case 3: self-diffusion in the dilute elastic gas (phi = 0.01)
// ===========================================================================
//
// Theory. Chapman-Enskog, first Sonine approximation (Chapman & Cowling,
// The Mathematical Theory of Non-Uniform Gases, 3rd ed. 1970, ch. 10 and 16):
//   [D]_1 = 3 / (8 n sigma^2 g) sqrt(T / (pi m)),
// and the VACF of this approximation is (3T/m) exp(-t/tau_v), tau_v = m D/T.
// Two statements are exact for hard spheres in equilibrium, given g:
//   * the initial decay rate, -d ln C/dt at 0+, equals 1/tau_v (the collision
//     integral of v over a Maxwellian, Enskog);
//   * the converged Sonine series raises D: [D]_inf = 1.019 [D]_1 for rigid
//     spheres (Chapman & Cowling ch. 10). So the Green-Kubo integral
//     D = (1/3) int_0^inf C dt is expected ~1.9% above [D]_1.
// Beyond Enskog: correlated (ring) collisions and the t^(-3/2) long-time tail
// raise D above Enskog at liquid densities (10-25% near phi ~ 0.2-0.35, Alder,
// Gass & Wainwright, J. Chem. Phys. 53, 3813 (1970)); at phi = 0.01 they are
// O(phi) ~ < 1%. The periodic box lowers D by ~2.84 T/(6 pi eta L) (Dunweg &
// Kremer 1993; Yeh & Hummer 2004), ~0.2% here; the trapezoid rule with
// dt = tau_v/10 adds +0.08%. Allowance 1% for D and 1% for the initial rate
// (quadratic fit of ln C over [0, 0.6 tau_v]).
//
// Measurement: K blocks, each with O time origins tau_v apart, lags to
// 8 tau_v (the remaining e^-8 of the integral added as C(8 tau_v) tau_v).

struct DiffusionRun {
  std::vector<double> D, rate, c_at_tau;
  double tau_v = 0, D1 = 0;
};

Plan case3(Context& ctx) {
  const Params& P = ctx.p;
  auto run = std::make_shared<DiffusionRun>();
  Plan plan;
  plan.cost.push_back(6.0);
  plan.tasks.push_back([&ctx, &P, run] {
    Timer timer;
    const double phi = 0.01, n = density_of(phi), g = th::cs_contact_value(phi);
    run->D1 = th::enskog_self_diffusion(n, 1.0, g, 1.0, 1.0);
    run->tau_v = th::velocity_relaxation_time(run->D1, 1.0, 1.0);
    const double dt = run->tau_v / 10.0;
    constexpr int kLagSteps = 80, kOriginSteps = 10, kFitSteps = 6;
    const int block_steps = kLagSteps + P.c3_origins * kOriginSteps;
    Spec spec = periodic_spec(P.c3_particles, n, one_species(), 1.0, case_seed(ctx.options.seed, 3, 0));
    const double nu0 = th::enskog_collision_frequency(n, 1.0, g, 1.0, 1.0);
    spec.run.relax_time = 20.0 / nu0;
    spec.run.sample_interval = dt;
    spec.run.time = P.c3_blocks * block_steps * dt;
    for (int b = 0; b < P.c3_blocks; ++b) spec.run.vacf_waiting_times.push_back(b * block_steps * dt);
    spec.run.vacf_origins = P.c3_origins;
    spec.run.vacf_origin_spacing = kOriginSteps * dt;
    Simulation sim(spec);
    sim.advance_to(spec.run.time);
    const VacfResult v = sim.vacf();
    for (std::size_t w = 0; w < v.waiting_times.size(); ++w) {
      std::vector<double> c;
      for (int k = 0; k <= kLagSteps; ++k) c.push_back(v.at(v.raw, w, static_cast<std::size_t>(k), 0));
      run->D.push_back((stats::trapezoid(c, dt) + c.back() * run->tau_v) / 3.0);
      std::vector<double> x, y;
      for (int k = 0; k <= kFitSteps; ++k) {
        x.push_back(k * dt);
        y.push_back(std::log(c[static_cast<std::size_t>(k)] / c[0]));
      }
      run->rate.push_back(-stats::fit_polynomial(x, y, 2)[1]);
      run->c_at_tau.push_back(c[kOriginSteps] / c[0]);
    }
    ctx.log("case 3: self-diffusion", timer.seconds());
  });
  plan.finish = [run] {
    std::vector<Row> rows;
    const std::string name = "3 diffusion φ=0.01";
    const stats::Estimate d = stats::mean_and_error(run->D);
    Row a = measured_row(name, "D, Green-Kubo ∫VACF/3 vs 1.019·[D]_1", d, blocks_text(d.pieces));
    a.theory = th::kSelfDiffusionSonineCorrection * run->D1;
    a.check = band(0.01);
    a.note = "[D]_1 (first Sonine) = " + fmt("%.4g", run->D1) + "; measured D/[D]_1 = " +
             fmt("%.4f ± %.4f", d.mean / run->D1, d.error / run->D1) + " (expected 1.019)";
    rows.push_back(a);
    const stats::Estimate r = stats::mean_and_error(run->rate);
    Row b = measured_row(name, "VACF initial decay rate vs 1/τ_v (Enskog)", r, blocks_text(r.pieces));
    b.theory = 1.0 / run->tau_v;
    b.check = band(0.01);
    rows.push_back(b);
    const stats::Estimate c = stats::mean_and_error(run->c_at_tau);
    Row e = measured_row(name, "VACF C(τ_v)/C(0) vs exp(-1)", c, blocks_text(c.pieces));
    e.theory = std::exp(-1.0);
    e.check = info();
    e.note = "the exact Boltzmann VACF decays more slowly than the first-Sonine exponential after t ~ tau_v";
    rows.push_back(e);
    return rows;
  };
  return plan;
}

// ===========================================================================
// Case 4: homogeneous cooling state, one species, e = 0.9 and 0.8
// ===========================================================================
//
// Theory. Enskog cooling rate in the Maxwellian approximation
//   zeta_M(T) = (4 sqrt(pi)/3)(1 - e^2) n sigma^2 g sqrt(T/m)
// (Brilliantov & Poeschel, Kinetic Theory of Granular Gases, OUP 2004;
// Garzo & Dufty, PRE 59, 5895 (1999)), with the first Sonine correction
// zeta = zeta_M (1 + 3 a2/16), a2 = 16(1-e)(1-2e^2)/(81-17e+30e^2(1-e))
// (van Noije & Ernst, Granular Matter 1, 57 (1998)): -0.27% at e = 0.9 and
// -0.24% at e = 0.8. Haff's law (J. Fluid Mech. 134, 401 (1983)):
// T(t) = T0 / (1 + zeta(T0) t/2)^2.
// Clustering. The HCS is linearly unstable to shear modes of wavelength
// > L_c = 2 pi / k_perp (Brey, Ruiz-Montero & Cubero, PRE 60, 3150 (1999);
// theory::shear_mode_critical_length). The box side is L <= 0.6 L_c, so every
// mode that fits decays relative to the thermal speed: in linear theory the
// box never clusters; the clustering time is infinite. That is checked, not
// assumed: the density dispersion over cells at the end must equal the
// homogeneous-fluid value S(0), and the ratio measured/theory must stay flat
// (late half minus early half of the window).
// Allowances: 1% on the local cooling rate (velocity correlations beyond
// molecular chaos at phi ~ 0.01-0.03 reduce zeta by well under 1%; higher
// Sonine orders ~0.1%), 1% on the Haff fit, 2% on T(t_end)/T_Haff (the
// integrated law accumulates up to twice the rate error, plus the Maxwellian
// start, a2 = 0, during the first collisions), 0.005 absolute on the drift of
// the ratio between the two halves of the window. The density dispersion is
// compared with the same measurement on the elastic gas at tau <= 0 (which
// absorbs the finite-cell corrections to S(0)); it must stay below 1.5 times
// that: the HCS builds up mild long-range correlations even in a stable box
// (van Noije, Ernst, Brito & Orza, PRL 79, 411 (1997)), while a clustered
// state gives several times the homogeneous value.

struct HcsRun {
  double e = 0, L = 0, Lc = 0;
  std::size_t N = 0;
  double local_ratio = 0, early = 0, late = 0, zeta_fit = 0, haff_ratio = 0, dispersion = 0, dispersion_start = 0;
  double collisions_end = 0;
};

// The cooling of one HCS run from its samples (from tau = 0): the energy
// lost against zeta_M(T) over the window after the first 5 collisions per
// particle, and over its two halves; zeta from Haff's law fitted to
// T^-1/2(t); T(t_end) against Haff with the Sonine-corrected rate.
void measure_hcs_cooling(const std::vector<Sample>& samples, double zeta0, double n, double g, double e, HcsRun& r) {
  const double N = static_cast<double>(r.N);
  std::vector<const Sample*> s;
  for (const Sample& x : samples)
    if (x.tau >= -1e-12) s.push_back(&x);
  auto temp = [&](const Sample* x) { return 2.0 * x->kinetic_energy[0] / (3.0 * N); };
  auto coll = [&](const Sample* x) { return 2.0 * static_cast<double>(x->counters.pair_collisions) / N; };
  const double c_start = coll(s.front());
  const double T0 = temp(s.front());
  r.collisions_end = coll(s.back()) - c_start;
  // local ratio: energy dissipated / integral of zeta_M(T) E dt over the
  // window after 5 collisions per particle (the a2 transient)
  std::size_t first = 0;
  while (first < s.size() && coll(s[first]) - c_start < 5.0) ++first;
  auto window_ratio = [&](std::size_t i0, std::size_t i1) {
    double lost = s[i1]->counters.pair_energy_dissipated - s[i0]->counters.pair_energy_dissipated;
    double expected = 0.0;
    for (std::size_t i = i0; i < i1; ++i) {
      const double ea = zeta0 * std::sqrt(temp(s[i])) * s[i]->kinetic_energy[0];
      const double eb = zeta0 * std::sqrt(temp(s[i + 1])) * s[i + 1]->kinetic_energy[0];
      expected += 0.5 * (ea + eb) * (s[i + 1]->tau - s[i]->tau);
    }
    return lost / expected;
  };
  const std::size_t last = s.size() - 1;
  r.local_ratio = window_ratio(first, last);
  const double c_mid = 0.5 * (coll(s[first]) + coll(s[last]));
  std::size_t mid = first;
  while (mid < last && coll(s[mid]) < c_mid) ++mid;
  r.early = window_ratio(first, mid);
  r.late = window_ratio(mid, last);
  // Haff: 1/sqrt(T) = (1 + zeta t/2)/sqrt(T0) is linear in t; the line
  // goes through the known start (0, 1/sqrt(T0)) and is fitted with
  // weights 1/y^2 (T fluctuates by a constant relative amount, so the
  // error of y grows as y). A free intercept would be pulled around by
  // the slow, correlated late-time fluctuations of T.
  std::vector<double> x, y, w;
  for (const Sample* q : s) {
    x.push_back(q->tau);
    y.push_back(1.0 / std::sqrt(temp(q)));
    w.push_back(1.0 / (y.back() * y.back()));
  }
  const double y0 = 1.0 / std::sqrt(T0);
  r.zeta_fit = 2.0 * stats::fit_slope_through(0.0, y0, x, y, w) / y0;
  const double zeta_s = th::hcs_cooling_rate_sonine(n, 1.0, g, T0, 1.0, e);
  r.haff_ratio = temp(s.back()) / th::haff_temperature(s.back()->tau, T0, zeta_s);
}

// One HCS run at e (replica rep of the ie-th value): the box just below
// the clustering threshold, the density dispersion at the start and the end.
void run_hcs(Context& ctx, HcsRun& r, double e, std::size_t ie, int rep) {
  const Params& P = ctx.p;
  Timer timer;
  const double n = P.c4_density;
  const double phi = th::packing_fraction(n, 1.0);
  const double g = th::cs_contact_value(phi);
  r.e = e;
  r.Lc = th::shear_mode_critical_length(n, 1.0, e, g);
  r.N = std::min<std::size_t>(P.c4_max_particles,
                              static_cast<std::size_t>(n * std::pow(0.6 * r.Lc, 3)));
  r.L = std::cbrt(static_cast<double>(r.N) / n);
  const double nu0 = th::enskog_collision_frequency(n, 1.0, g, 1.0, 1.0);
  const double zeta0 = th::hcs_cooling_rate(n, 1.0, g, 1.0, 1.0, e);
  const double t_end = 2.0 / zeta0 * std::expm1(P.c4_collisions * zeta0 / (2.0 * nu0));
  Spec spec = periodic_spec(r.N, n, one_species(), e,
                            case_seed(ctx.options.seed, 4, static_cast<int>(ie) * 100 + rep));
  spec.run.relax_time = 10.0 / nu0;
  spec.run.time = t_end;
  spec.run.sample_interval = t_end / 400.0;
  Simulation sim(spec);
  const int grid = dispersion_grid(r.N);
  for (double tau : {-spec.run.relax_time, -0.5 * spec.run.relax_time, 0.0}) {
    sim.advance_to(tau);
    r.dispersion_start += density_dispersion(sim.snapshot(), grid) / 3.0;
  }
  double disp = 0.0;
  const double fractions[5] = {0.8, 0.85, 0.9, 0.95, 1.0};
  for (double fr : fractions) {
    sim.advance_to(fr * t_end);
    disp += density_dispersion(sim.snapshot(), grid);
  }
  r.dispersion = disp / 5.0;
  measure_hcs_cooling(sim.samples(), zeta0, n, g, e, r);
  ctx.log("case 4: HCS e = " + fmt("%g", e) + " seed " + std::to_string(rep), timer.seconds());
}

std::vector<Row> hcs_rows(const std::vector<HcsRun>& runs, const Params& P, const std::vector<double>& es, int R) {
  std::vector<Row> rows;
  for (std::size_t ie = 0; ie < es.size(); ++ie) {
    const double e = es[ie];
    std::vector<double> local, early_late, fit, haff, disp, disp0, colls;
    const HcsRun& r0 = runs[ie * static_cast<std::size_t>(R)];
    for (int rep = 0; rep < R; ++rep) {
      const HcsRun& r = runs[ie * static_cast<std::size_t>(R) + static_cast<std::size_t>(rep)];
      local.push_back(r.local_ratio);
      early_late.push_back(r.late - r.early);
      fit.push_back(r.zeta_fit);
      haff.push_back(r.haff_ratio);
      disp.push_back(r.dispersion);
      disp0.push_back(r.dispersion_start);
      colls.push_back(r.collisions_end);
    }
    const double n = P.c4_density, phi = th::packing_fraction(n, 1.0), g = th::cs_contact_value(phi);
    const std::string name = "4 HCS e=" + fmt("%g", e);
    const double sonine = 1.0 + 3.0 * th::sonine_a2(e) / 16.0;
    auto add = [&](const std::string& q, const std::vector<double>& v, double theory, Check check, int prec) {
      const stats::Estimate est = stats::mean_and_error(v);
      Row row = measured_row(name, q, est, seeds_text(est.pieces));
      row.theory = theory;
      row.check = check;
      row.precision = prec;
      rows.push_back(row);
      return rows.size() - 1;
    };
    const std::size_t i0 = add("ζ/ζ_M(T) local, vs 1+3a2/16", local, sonine, band(0.01), 5);
    rows[i0].note = "N = " + std::to_string(r0.N) + ", n = " + fmt("%g", n) + ", " +
                    fmt("%.0f", stats::mean_and_error(colls).mean) +
                    " collisions per particle; window after the first 5";
    add("ζ0 from Haff fit of T^-1/2(t)", fit, th::hcs_cooling_rate_sonine(n, 1.0, g, 1.0, 1.0, e), band(0.01), 5);
    add("T(t_end)/T_Haff(t_end)", haff, 1.0, band(0.02), 5);
    add("homogeneity: ζ ratio late − early half", early_late, 0.0, band(0.0, 3.0, 0.005), 3);
    const double ref = stats::mean_and_error(disp0).mean;
    const std::size_t i4 = add("homogeneity: cell density Var/mean, end", disp, ref, upper_bound(1.5 * ref), 4);
    rows[i4].note = "5 snapshots in the last 20% of the run, " + std::to_string(grid_cells(r0.N)) +
                    " cells; theory column: the same on 3 snapshots at tau <= 0 (elastic; CS S(0) = " +
                    fmt("%.3f", cs_structure_factor_zero(phi)) + "); bound 1.5 times it";
    Row lc{name, "box L / L_c (shear-mode threshold)"};
    lc.theory = r0.L / r0.Lc;
    lc.error_source = "theory";
    lc.check = info();
    lc.note = "L_c = " + fmt("%.1f", r0.Lc) + " (theory::shear_mode_critical_length); L < L_c: no mode grows, clustering time infinite in linear theory";
    rows.push_back(lc);
  }
  return rows;
}

Plan case4(Context& ctx) {
  const std::vector<double> es{0.9, 0.8};
  const int R = ctx.p.c4_replicas;
  auto runs = std::make_shared<std::vector<HcsRun>>(es.size() * static_cast<std::size_t>(R));
  Plan plan;
  add_replica_tasks(plan, es, R, 2.0, [&ctx, runs](std::size_t slot, double e, std::size_t ie, int rep) {
    run_hcs(ctx, (*runs)[slot], e, ie, rep);
  });
  plan.finish = [runs, &P = ctx.p, es, R] { return hcs_rows(*runs, P, es, R); };
  return plan;
}

// ===========================================================================
// Case 5: HCS of the binary mixture m_B/m_A = 0.1, e = 0.8, 0.85, 0.9, 0.95
// ===========================================================================
//
// Theory. Garzo & Dufty, PRE 60, 5706 (1999): in the HCS all partial
// temperatures decay at one rate, zeta_A(T_A, T_B) = zeta_B(T_A, T_B), which
// fixes T_A/T_B (theory::hcs_temperature_ratio solves it, Maxwellian
// approximation, BMCSL contact values). The Maxwellian approximation
// neglects the Sonine coefficients c_i of each species; Garzo & Dufty (1999)
// and the DSMC of Montanero & Garzo (Granular Matter 4, 17 (2002)) find their
// effect on the temperature ratio to be of order 1% for moderate
// dissipation, growing with the mass ratio and with 1 - e; MD at low density
// (Dahl, Hrenya, Garzo & Dufty, PRE 66, 041301 (2002)) agrees with the
// theory at e = 0.95 and departs at e = 0.8 at higher density. Allowance 3%.
// Density n = 0.02 (the paper's), box L <= 0.5 L_c of the one-species
// estimate (the mass ratio shifts L_c by a factor of order one). The ratio
// starts at 1 and relaxes at the rate lambda = d(zeta_A - zeta_B)/d ln(T_A/T_B)
// (1/lambda ~ 4 collisions per particle, from the theory); the first 8/lambda
// are skipped and the rest averaged in blocks of 3/lambda (equal collision
// counts, since the HCS clock runs at the collision rate).
//
// Beside it (information, no verdict): the time-averaged T_A/T_B of the
// paper's vibrated system (small N, moving plate A = 0.1, f = 1, n = 0.02,
// second half of the run, time blocks). It is a driven, inhomogeneous state:
// no reason to equal the HCS value.

struct BinaryHcsRun {
  std::vector<double> blocks;
  double dispersion = 0, dispersion_start = 0, collisions_end = 0, relax_c = 0;
};

struct VibratedRun {
  double e = 0;
  stats::Estimate ratio;
  double balance = 0;  // worst |energy residual| / energy scale
  std::vector<double> lambda_blocks;
  double engine_lambda = 0, engine_lambda_err = 0;
  double T_bottom = 0;
  std::size_t bins_used = 0;
  double ke_early = 0, ke_late = 0;  // mean kinetic energy, 1st and 2nd half of the window
};

// The paper's vibrated mixture at restitution e, small.
Spec vibrated_spec(const Params& P, double e, std::uint64_t seed) {
  Spec spec = default_binary_spec();
  spec.system.particles = P.vib_particles;
  spec.system.number_density = 0.02;
  spec.system.restitution = restitution_from_like({e, e});
  spec.system.base.restitution.clear();
  spec.system.base.amplitude = 0.1;
  spec.system.base.frequency = 1.0;
  spec.system.base.model = PlateModel::moving;
  spec.run.seed = seed;
  spec.run.relax_time = P.vib_relax;
  spec.run.time = P.vib_time;
  spec.run.sample_interval = 1.0;
  spec.run.vacf_waiting_times.clear();
  spec.run.profile_bins = 32;
  return spec;
}

// T(z) from snapshots every 2 time units over the second half (sim stands at
// its start), fitted in time blocks; and the engine's own fit.
void measure_temperature_profile(Simulation& sim, const Params& P, VibratedRun& r) {
  const Spec& spec = sim.spec();
  const double half = 0.5 * P.vib_time;
  const int bins = spec.run.profile_bins;
  const double snap_dt = 2.0;
  const int snaps = static_cast<int>(std::floor(half / snap_dt + 1e-9));
  const int per_block = std::max(1, snaps / P.vib_blocks);
  const double lz = sim.box()[2];
  const double bin_w = lz / bins;
  std::vector<double> count(static_cast<std::size_t>(bins)), mv2(static_cast<std::size_t>(bins));
  auto flush_block = [&] {
    std::vector<double> x, y, w;
    double total = 0;
    for (double c : count) total += c;
    for (int b = 0; b < bins; ++b) {
      const double c = count[static_cast<std::size_t>(b)];
      if (c < 0.002 * total || c < 20) continue;  // empty or nearly empty bins
      x.push_back((b + 0.5) * bin_w);
      y.push_back(std::log(mv2[static_cast<std::size_t>(b)] / (3.0 * c)));
      w.push_back(c);
    }
    if (x.size() >= 3) r.lambda_blocks.push_back(-stats::fit_line(x, y, w).slope);
    r.bins_used = x.size();
    std::fill(count.begin(), count.end(), 0.0);
    std::fill(mv2.begin(), mv2.end(), 0.0);
  };
  for (int s = 1; s <= snaps; ++s) {
    sim.advance_to(half + s * snap_dt);
    const Snapshot snap = sim.snapshot();
    const std::vector<SpeciesSpec>& sp = spec.system.species;
    for (std::size_t i = 0; i < snap.species.size(); ++i) {
      const int b = std::clamp(static_cast<int>(std::floor(snap.position[3 * i + 2] / bin_w)), 0, bins - 1);
      const double* v = &snap.velocity[3 * i];
      count[static_cast<std::size_t>(b)] += 1.0;
      mv2[static_cast<std::size_t>(b)] += sp[snap.species[i]].mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    }
    if (s % per_block == 0 && static_cast<int>(r.lambda_blocks.size()) < P.vib_blocks) flush_block();
  }
  const HeightProfiles hp = sim.height_profiles();
  r.engine_lambda = hp.fit_lambda;
  r.engine_lambda_err = hp.fit_lambda_stderr;
  r.T_bottom = hp.fit_t0;
}

// The energy balance E(t) - E(0) = injected - dissipated at every sample:
// the worst residual relative to E(0) + |injected| + |dissipated|.
double worst_energy_residual(const std::vector<Sample>& samples) {
  auto energy = [](const Sample& s) {
    double x = s.potential_energy;
    for (double k2 : s.kinetic_energy) x += k2;
    return x;
  };
  const Sample& s0 = samples.front();
  double worst = 0.0;
  for (const Sample& s : samples) {
    const double d_inj = s.counters.energy_injected - s0.counters.energy_injected;
    const double d_diss = s.counters.energy_dissipated - s0.counters.energy_dissipated;
    const double resid = (energy(s) - energy(s0)) - (d_inj - d_diss);
    const double scale = energy(s0) + std::abs(d_inj) + std::abs(d_diss);
    worst = std::max(worst, std::abs(resid) / scale);
  }
  return worst;
}

// T_A/T_B in time blocks over the second half of the run, and the mean
// kinetic energy over the two halves of that window.
void late_ratio_and_energy(const std::vector<Sample>& samples, double half, int blocks, VibratedRun& r) {
  std::vector<double> ratio;
  double n_early = 0, n_late = 0;
  for (const Sample& s : samples) {
    if (s.tau < half) continue;
    ratio.push_back(s.temperature_ratio);
    double ke = 0.0;
    for (double k2 : s.kinetic_energy) ke += k2;
    if (s.tau < 1.5 * half) {
      r.ke_early += ke;
      n_early += 1;
    } else {
      r.ke_late += ke;
      n_late += 1;
    }
  }
  r.ke_early /= n_early;
  r.ke_late /= n_late;
  r.ratio = stats::block_average(ratio, static_cast<std::size_t>(blocks));
}

void run_vibrated(Context& ctx, VibratedRun& r, double e, int k, bool profiles) {
  Timer timer;
  const Params& P = ctx.p;
  Simulation sim(vibrated_spec(P, e, case_seed(ctx.options.seed, 6, k)));
  r.e = e;
  const double half = 0.5 * P.vib_time;
  sim.advance_to(half);
  if (profiles) measure_temperature_profile(sim, P, r);
  sim.advance_to(P.vib_time);
  r.balance = worst_energy_residual(sim.samples());
  late_ratio_and_energy(sim.samples(), half, P.vib_blocks, r);
  ctx.log("vibrated e = " + fmt("%g", e), timer.seconds());
}

struct VibratedSet {
  std::vector<VibratedRun> runs;
};

// The sampling window of a binary HCS run, from the theory's relaxation rate
// of ln(T_A/T_B), lambda = d(zeta_A - zeta_B)/d ln(T_A/T_B) at the fixed
// point, in collisions per particle (both scale as sqrt(T)): skip 8/lambda
// (the start at T_A = T_B decays to e^-8), then `blocks` blocks of 3/lambda
// each (consecutive block means of this Ornstein-Uhlenbeck-like quantity are
// then correlated by less than ~0.15).
struct HcsWindow {
  double relax_c = 0;  // 1/lambda in collisions per particle
  double skip = 0, block_c = 0;
  double nu_bar = 0;  // collisions per particle per time at T = 1
  double t_end = 0;
};

HcsWindow binary_hcs_window(const th::Mixture& mix, const std::vector<double>& g, int blocks) {
  HcsWindow w;
  const double gamma = th::hcs_temperature_ratio(mix, g);
  const std::vector<double> theta{2.0 * gamma / (1.0 + gamma), 2.0 / (1.0 + gamma)};  // T = 1
  const std::vector<double> nus = th::species_collision_frequencies(mix, theta, g);
  w.nu_bar = 0.5 * (nus[0] + nus[1]);
  auto dz = [&](double u) {
    const auto z = th::partial_cooling_rates(mix, {theta[0] * std::exp(u), theta[1]}, g);
    return z[0] - z[1];
  };
  w.relax_c = w.nu_bar / ((dz(1e-4) - dz(-1e-4)) / 2e-4);
  w.skip = 8.0 * w.relax_c;
  w.block_c = 3.0 * w.relax_c;
  const double c_end = w.skip + blocks * w.block_c;
  const double zeta = th::total_cooling_rate(mix, theta, g);
  // Haff: collisions per particle (2 nu/zeta) ln(1 + zeta t/2); 10% extra
  // time for the transient from equipartition
  w.t_end = 1.1 * 2.0 / zeta * std::expm1(c_end * zeta / (2.0 * w.nu_bar));
  return w;
}

// T_A/T_B averaged over each block of the window (the samples from tau = 0),
// and the collisions per particle at the end.
void hcs_ratio_blocks(const std::vector<Sample>& samples, std::size_t N, const HcsWindow& w, int B,
                      BinaryHcsRun& r) {
  const double Nd = static_cast<double>(N);
  std::vector<const Sample*> s;
  for (const Sample& x : samples)
    if (x.tau >= -1e-12) s.push_back(&x);
  auto coll = [&](const Sample* x) { return 2.0 * static_cast<double>(x->counters.pair_collisions) / Nd; };
  const double c0 = coll(s.front());
  r.collisions_end = coll(s.back()) - c0;
  std::vector<double> sum(static_cast<std::size_t>(B), 0.0), cnt(static_cast<std::size_t>(B), 0.0);
  for (const Sample* q : s) {
    const double c = coll(q) - c0;
    if (c < w.skip) continue;
    const int b = static_cast<int>((c - w.skip) / w.block_c);
    if (b >= B) break;
    sum[static_cast<std::size_t>(b)] += q->temperature_ratio;
    cnt[static_cast<std::size_t>(b)] += 1.0;
  }
  for (int b = 0; b < B; ++b)
    if (cnt[static_cast<std::size_t>(b)] > 0)
      r.blocks.push_back(sum[static_cast<std::size_t>(b)] / cnt[static_cast<std::size_t>(b)]);
}

// One binary HCS run at e (replica rep of the ie-th value).
void run_binary_hcs(Context& ctx, BinaryHcsRun& r, double e, std::size_t ie, int rep) {
  const Params& P = ctx.p;
  Timer timer;
  const double n = 0.02;
  const std::size_t N = P.c5_particles;
  const th::Mixture mix = th::binary_mixture(n, 0.5, 1.0, 1.0, 1.0, kMassRatio, e, e, e);
  const HcsWindow w = binary_hcs_window(mix, th::contact_values(mix), P.c5_blocks);
  Spec spec = periodic_spec(N, n, binary_species(), e,
                            case_seed(ctx.options.seed, 5, static_cast<int>(ie) * 100 + rep));
  spec.run.relax_time = 5.0 / w.nu_bar;
  spec.run.time = w.t_end;
  spec.run.sample_interval = w.t_end / 1000.0;
  Simulation sim(spec);
  // density dispersion: 3 snapshots of the elastic start (tau = -relax,
  // -relax/2, 0) and 3 at the end (0.9, 0.95, 1 t_end)
  const int grid = dispersion_grid(N);
  for (double tau : {-spec.run.relax_time, -0.5 * spec.run.relax_time, 0.0}) {
    sim.advance_to(tau);
    r.dispersion_start += density_dispersion(sim.snapshot(), grid) / 3.0;
  }
  for (double fr : {0.9, 0.95, 1.0}) {
    sim.advance_to(fr * w.t_end);
    r.dispersion += density_dispersion(sim.snapshot(), grid) / 3.0;
  }
  r.relax_c = w.relax_c;
  hcs_ratio_blocks(sim.samples(), N, w, P.c5_blocks, r);
  ctx.log("case 5: binary HCS e = " + fmt("%g", e) + " seed " + std::to_string(rep), timer.seconds());
}

// The vibrated system's T_A/T_B beside the HCS value (information only).
Row vibrated_ratio_row(const VibratedRun& run, const std::string& name, double theory, const Params& P) {
  const stats::Estimate v = run.ratio;
  Row b = measured_row(name, "T_A/T_B of the vibrated system (info)", v, blocks_text(v.pieces));
  b.theory = theory;
  b.check = info();
  b.precision = 4;
  b.note = "vibrated box, N = " + std::to_string(P.vib_particles) + ", n = 0.02, A = 0.1, f = 1, moving plate, second half of " +
           fmt("%g", P.vib_time) + " time units (kinetic energy changes by " +
           fmt("%+.1f%%", 100.0 * (run.ke_late / run.ke_early - 1.0)) +
           " between its halves); theory column: the HCS value, for comparison only";
  return b;
}

std::vector<Row> binary_hcs_rows(const std::vector<BinaryHcsRun>& runs, const VibratedSet* vib,
                                 const std::vector<double>& es, int R, const Params& P) {
  std::vector<Row> rows;
  for (std::size_t ie = 0; ie < es.size(); ++ie) {
    const double e = es[ie];
    const th::Mixture mix = th::binary_mixture(0.02, 0.5, 1.0, 1.0, 1.0, kMassRatio, e, e, e);
    const double theory = th::hcs_temperature_ratio(mix);
    std::vector<double> all;
    double disp = 0.0, disp0 = 0.0, colls = 0.0, relax_c = 0.0;
    for (int rep = 0; rep < R; ++rep) {
      const BinaryHcsRun& r = runs[ie * static_cast<std::size_t>(R) + static_cast<std::size_t>(rep)];
      all.insert(all.end(), r.blocks.begin(), r.blocks.end());
      disp += r.dispersion / R;
      disp0 += r.dispersion_start / R;
      colls += r.collisions_end / R;
      relax_c = r.relax_c;
    }
    const stats::Estimate est = stats::mean_and_error(all);
    const std::string name = "5 binary HCS e=" + fmt("%g", e);
    const std::string source =
        std::to_string(R) + " seeds × " + std::to_string(all.size() / static_cast<std::size_t>(R)) + " blocks";
    Row a = measured_row(name, "T_A/T_B vs Garzó-Dufty (1999)", est, source);
    a.theory = theory;
    a.check = band(0.03);
    a.precision = 5;
    const double L = std::cbrt(static_cast<double>(P.c5_particles) / 0.02);
    const double Lc = th::shear_mode_critical_length(0.02, 1.0, e, th::contact_values(mix)[0]);
    a.note = "N = " + std::to_string(P.c5_particles) + ", L/L_c(one-species) = " + fmt("%.2f", L / Lc) + ", " +
             fmt("%.0f", colls) + " collisions per particle; relaxation time of T_A/T_B " + fmt("%.2f", relax_c) +
             " collisions per particle (theory): first 8 skipped, blocks of 3; cell density Var/mean " +
             fmt("%.3f", disp0) + " at the start, " + fmt("%.3f", disp) + " at the end";
    rows.push_back(a);
    if (e == 0.8) {
      Row d{name, "homogeneity: cell density Var/mean, end"};
      d.measured = disp;
      d.error_source = seeds_text(static_cast<std::size_t>(R));
      d.theory = disp0;
      d.check = upper_bound(1.5 * disp0);  // see case 4
      d.note = "3 snapshots at the end; theory column: the same measurement on 3 snapshots at tau <= 0 (elastic); bound 1.5 times it";
      rows.push_back(d);
    }
    if (vib && ie < vib->runs.size()) rows.push_back(vibrated_ratio_row(vib->runs[ie], name, theory, P));
  }
  return rows;
}

Plan case5(Context& ctx, std::shared_ptr<VibratedSet> vib) {
  const std::vector<double> es{0.8, 0.85, 0.9, 0.95};
  const int R = ctx.p.c5_replicas;
  auto runs = std::make_shared<std::vector<BinaryHcsRun>>(es.size() * static_cast<std::size_t>(R));
  Plan plan;
  add_replica_tasks(plan, es, R, 3.0, [&ctx, runs](std::size_t slot, double e, std::size_t ie, int rep) {
    run_binary_hcs(ctx, (*runs)[slot], e, ie, rep);
  });
  if (vib) {
    vib->runs.resize(es.size());
    for (std::size_t ie = 0; ie < es.size(); ++ie) {
      const double e = es[ie];
      plan.cost.push_back(4.0);
      plan.tasks.push_back([&ctx, vib, ie, e] { run_vibrated(ctx, vib->runs[ie], e, static_cast<int>(ie), e == 0.9); });
    }
  }
  plan.finish = [runs, vib, es, R, &P = ctx.p] { return binary_hcs_rows(*runs, vib.get(), es, R, P); };
  return plan;
}

// ===========================================================================
// Case 6: the vibrated system: energy balance and T(z)
// ===========================================================================
//
// Energy balance: the engine books the plate's work and every loss, so
// E(t) - E(0) = injected - dissipated must hold to round-off at every sample
// (relative to E(0) + |injected| + |dissipated|; bound 1e-10, ~1e-16 per event
// over <= 1e7 events with random signs gives ~1e-13).
// T(z): the paper's T(z) = T0 exp(-lambda z) fitted (least squares of ln T,
// weights = particles per bin) to the granular temperature sum m v^2/(3 N_bin)
// in 32 bins, in independent time blocks of the second half; lambda is
// reported with its block error. No kinetic theory gives lambda for this box
// (the exponential is the paper's ansatz), so the row is informational.

std::vector<Row> case6_rows(const VibratedSet& vib, const Params& P) {
  std::vector<Row> rows;
  const VibratedRun* r09 = nullptr;
  double worst = 0.0;
  for (const VibratedRun& r : vib.runs) {
    worst = std::max(worst, r.balance);
    if (r.e == 0.9) r09 = &r;
  }
  Row a{"6 vibrated", "energy balance |ΔE − (inj − diss)|/scale"};
  a.measured = worst;
  a.error_source = "exact";
  a.theory = 0.0;
  a.check = upper_bound(1e-10);
  a.note = "worst sample of the four vibrated runs (e = 0.8 ... 0.95)";
  rows.push_back(a);
  if (r09) {
    const stats::Estimate l = stats::mean_and_error(r09->lambda_blocks);
    Row b = measured_row("6 vibrated e=0.9", "T(z) = T0 exp(−λz): λ", l, blocks_text(l.pieces));
    b.check = info();
    b.note = "decay length 1/λ = " + fmt("%.3g", 1.0 / l.mean) + " σ (box height " +
             fmt("%.3g", std::cbrt(static_cast<double>(P.vib_particles) / 0.02)) + "); engine's own fit λ = " +
             fmt("%.4g ± %.2g", r09->engine_lambda, r09->engine_lambda_err) + " (its block error), T0 = " +
             fmt("%.4g", r09->T_bottom) + "; " + std::to_string(r09->bins_used) + " bins fitted";
    rows.push_back(b);
  }
  return rows;
}

// ===========================================================================
// Case 7: rough spheres: T_rot/T_tr of the HCS, and equipartition
// ===========================================================================
//
// Theory. One species of rough spheres with constant normal restitution e,
// tangential restitution beta and moment of inertia I = q m (sigma/2)^2
// (solid spheres, q = 2/5) cools homogeneously with a fixed ratio
// T_rot/T_tr, the positive root of B r^2 + (C - A) r - B = 0 in the
// Maxwellian approximation (Huthmann & Zippelius, PRE 56, R6275 (1997);
// Luding, Huthmann, McNamara & Zippelius, PRE 58, 3416 (1998);
// theory::rough_hcs_rotation_ratio). The same Maxwellian theory gives the
// cooling rate of E = (3/2) n (T_tr + T_rot) (theory::energy_cooling_rate),
// checked here as the energy lost over the window (E at its start minus E at
// its end) / the prediction integrated over the measured T_tr(t), T_rot(t),
// and the collision rate as the collisions over the window / the Enskog
// frequency integrated the same way. The run is read on the collision clock
// (run_on_collision_clock): at beta = 0 the energy falls by 16 orders of
// magnitude over the window, and readings evenly spaced in time, integrated
// by the trapezoid in time, would overstate the prediction by 10-30%.
// Beyond Maxwell: the cooling gas's distribution has non-zero fourth-degree
// cumulants a20 (of v), a02 (of w) and a11 (v-w correlation), reported here
// from the last snapshot. Santos, Kremer & dos Santos (Phys. Fluids 23, 030604
// (2011)) find the cumulants "cannot be ignored, especially in the homogeneous
// cooling state for medium and small roughness"; Vega Reyes, Santos & Kremer
// (PRE 89, 020202(R) (2014)) that the roughness can "produce a huge
// distortion from the Maxwellian". At beta = 0 the measured T_rot/T_tr lies
// 4% (e = 0.9) and 7.5% (e = 0.7) below the Maxwellian value, steady over
// the window, with a02 = 0.2-0.5 and a11 = 0.07-0.14; a DSMC solution of the
// Boltzmann equation with the engine's collision rule
// (tests/rough_theory_test.cpp) puts it at the same place, so the gap is the
// Maxwellian approximation's, not the engine's: the ratio is shown, not
// judged, at beta = 0, judged at beta >= 0.5 with an allowance of 3% (there
// the cumulants are below ~0.08; the Sonine corrections to the rates go as
// ~3a/16, plus the ~1% v-w correlation Brilliantov, Poeschel, Kranz &
// Zippelius, PRL 98, 128001 (2007) find beyond them), plus 3 standard errors
// over seeds. The rates at the measured temperatures are judged at every
// beta: the loss per collision depends on the distribution only through
// collision-weighted averages of v^2 and w^2, whose corrections are of order
// a11/9 and a20/16 (1-2% here); allowance 3%. The collision rate depends on
// the translational distribution only, its Sonine factor 1 - a20/16 is
// within 0.2% of 1 (|a20| <= 0.03): allowance 1%.
// Window: ln(T_rot/T_tr) relaxes to its HCS value at the rate lambda of the
// linearised theory (derived numerically from theory::temperature_rates);
// skip 8/lambda (e^-8 of the start at T_rot = T_tr remains), then blocks of
// 3/lambda collisions per particle. The box is small (L well below the
// shear-mode length of the smooth gas at the same e): it stays homogeneous
// over the few tens of collisions per particle the window needs; the drift
// of the ratio between the first and the last block is reported.
//
// The elastic perfectly rough gas (e = 1, beta = 1) conserves energy and
// reaches equipartition T_rot = T_tr (Huthmann & Zippelius 1997: the only
// stationary state); started without spin, the ratio is measured after
// 10/lambda. Finite N: the fixed total momentum removes 3 of the 3N
// translational degrees of freedom, T_rot/T_tr = 1 + 1/N (< 5e-4); allowance
// 0.1%. Energy drift: round-off only.

constexpr double kSolidSphere = 0.4;  // I = (2/5) m (sigma/2)^2

th::Contacts rough_contacts(double beta) { return th::Contacts{{kSolidSphere}, {beta}, {}}; }

struct RoughWindow {
  double ratio = 1;    // Maxwellian T_rot/T_tr of the HCS
  double relax_c = 0;  // 1/lambda in collisions per particle
  double skip = 0, block_c = 0;
  double nu0 = 0;      // collisions per particle per time at T_tr = 1
  double t_end = 0;
};

RoughWindow rough_window(double n, double g, double e, double beta, int blocks, double skip_relax) {
  RoughWindow w;
  const th::Mixture mix = th::single_species(n, 1.0, 1.0, e);
  const th::Contacts c = rough_contacts(beta);
  const std::vector<double> gv{g};
  w.ratio = th::rough_hcs_rotation_ratio(e, beta, kSolidSphere);
  // d ln(T_rot/T_tr)/dt at T_tr = 1, T_rot = ratio e^u: 0 at u = 0, slope -lambda
  auto drift = [&](double u) {
    const double tr = w.ratio * std::exp(u);
    const th::TemperatureRates k = th::temperature_rates(mix, c, {1.0}, {tr}, gv);
    return k.rotational[0] / tr - k.translational[0];
  };
  const double lambda = -(drift(1e-4) - drift(-1e-4)) / 2e-4;
  w.nu0 = th::enskog_collision_frequency(n, 1.0, g, 1.0, 1.0);
  w.relax_c = w.nu0 / lambda;
  w.skip = skip_relax * w.relax_c;
  w.block_c = 3.0 * w.relax_c;
  const double c_end = w.skip + blocks * w.block_c;
  // collisions per particle in Haff's law: (2 nu0/zeta) ln(1 + zeta t/2),
  // with 10% extra time for the transient; c_end / nu0 when elastic
  const double zeta = th::energy_cooling_rate(mix, c, {1.0}, {w.ratio});
  w.t_end = zeta > 1e-12 ? 1.1 * 2.0 / zeta * std::expm1(c_end * zeta / (2.0 * w.nu0)) : 1.1 * c_end / w.nu0;
  return w;
}

// The cumulants of the fourth-degree moments (Santos, Kremer & dos Santos,
// Phys. Fluids 23, 030604 (2011)): a20 = (3/5)<v^4>/<v^2>^2 - 1 (the smooth
// gas's a2), a02 the same of w, a11 = <v^2 w^2>/(<v^2><w^2>) - 1; all 0 for
// the Maxwellian. a02 and a11 are 0 without spins.
struct Cumulants {
  double a20 = 0, a02 = 0, a11 = 0;
};
Cumulants velocity_cumulants(const Snapshot& s) {
  double v2 = 0, v4 = 0, w2 = 0, w4 = 0, vw = 0;
  const std::size_t n = s.species.size();
  const bool spins = !s.angular_velocity.empty();
  for (std::size_t i = 0; i < n; ++i) {
    double a = 0, b = 0;
    for (std::size_t d = 0; d < 3; ++d) {
      a += s.velocity[3 * i + d] * s.velocity[3 * i + d];
      if (spins) b += s.angular_velocity[3 * i + d] * s.angular_velocity[3 * i + d];
    }
    v2 += a;
    v4 += a * a;
    w2 += b;
    w4 += b * b;
    vw += a * b;
  }
  const double N = static_cast<double>(n);
  Cumulants c;
  c.a20 = 0.6 * v4 * N / (v2 * v2) - 1.0;
  if (spins) {
    c.a02 = 0.6 * w4 * N / (w2 * w2) - 1.0;
    c.a11 = vw * N / (v2 * w2) - 1.0;
  }
  return c;
}

// The state of a cooling run read every dc collisions per particle from
// tau = 0, "the collision clock" of the HCS. The rough HCS at beta = 0 loses
// 16 orders of magnitude of energy over the window while t grows as
// exp(collisions): samples evenly spaced in time would all fall in its last
// few collisions, and a trapezoid in time between them overestimates the
// integral of E ~ t^-2 by tens of percent. On the collision clock E changes
// by a fraction of a percent from one reading to the next.
struct ClockSample {
  double tau = 0, collisions = 0;  // collisions per particle since tau = 0
  double energy = 0;               // translational plus rotational
  std::vector<double> T, T_rot;    // per species
};

ClockSample clock_sample(const Simulation& sim, std::uint64_t pairs0) {
  const Snapshot s = sim.snapshot();
  const std::vector<SpeciesSpec>& sp = sim.spec().system.species;
  ClockSample c;
  c.tau = s.tau;
  c.collisions = 2.0 * static_cast<double>(sim.counters().pair_collisions - pairs0) / static_cast<double>(s.species.size());
  c.energy = sim.kinetic_energy() + sim.rotational_energy();
  c.T = species_temperatures(s, sp);
  c.T_rot.assign(sp.size(), 0.0);
  std::vector<double> count(sp.size(), 0.0);
  for (std::size_t i = 0; i < s.species.size() && !s.angular_velocity.empty(); ++i) {
    const std::size_t a = s.species[i];
    const double* w = &s.angular_velocity[3 * i];
    const double I = sp[a].inertia * sp[a].mass * 0.25 * sp[a].diameter * sp[a].diameter;
    c.T_rot[a] += I * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) / 3.0;
    count[a] += 1.0;
  }
  for (std::size_t a = 0; a < sp.size(); ++a)
    if (count[a] > 0) c.T_rot[a] /= count[a];
  return c;
}

// Runs to tau = 0, then reads the state every dc collisions per particle
// until c_end (or the end of the run). The events run between two readings
// are bounded by the collisions still missing, so no reading overshoots.
std::vector<ClockSample> run_on_collision_clock(Simulation& sim, double c_end, double dc) {
  sim.advance_to(0.0);
  const std::uint64_t pairs0 = sim.counters().pair_collisions;
  const double half_n = 0.5 * static_cast<double>(sim.spec().system.particles);
  std::vector<ClockSample> out{clock_sample(sim, pairs0)};
  for (int k = 1; out.back().collisions < c_end && !sim.finished(); ++k) {
    const auto target = pairs0 + static_cast<std::uint64_t>(std::ceil(k * dc * half_n));
    while (sim.counters().pair_collisions < target && !sim.finished())
      sim.advance_events(target - sim.counters().pair_collisions);
    out.push_back(clock_sample(sim, pairs0));
  }
  return out;
}

// The trapezoid over the clock's readings [first, last] of f(reading) dt.
template <class F>
double clock_integral(const std::vector<ClockSample>& s, std::size_t first, std::size_t last, F f) {
  double sum = 0.0;
  for (std::size_t i = first; i < last; ++i) sum += 0.5 * (f(s[i]) + f(s[i + 1])) * (s[i + 1].tau - s[i].tau);
  return sum;
}

struct RoughRun {
  std::size_t N = 0;
  double L = 0, Lc = 0;
  std::vector<double> blocks;  // T_rot/T_tr over each block
  double loss_ratio = 0;       // energy lost / Maxwellian prediction over the window
  double collision_ratio = 0;  // collisions / Enskog prediction over the window
  double drift = 0;            // relative energy change (elastic run)
  double collisions_end = 0;
  Cumulants cumulants;  // at the end
};

// The indices of the clock's readings in the window [skip, skip + B block).
std::pair<std::size_t, std::size_t> window_of(const std::vector<ClockSample>& s, double skip, double block, int B) {
  std::size_t first = s.size(), last = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s[i].collisions >= skip && s[i].collisions < skip + B * block) {
      first = std::min(first, i);
      last = i;
    }
  return {first, last};
}

// The mean of f over the readings of each of the B blocks of the window.
template <class F>
std::vector<double> clock_blocks(const std::vector<ClockSample>& s, double skip, double block, int B, F f) {
  std::vector<double> sum(static_cast<std::size_t>(B), 0.0), cnt(static_cast<std::size_t>(B), 0.0), out;
  for (const ClockSample& x : s) {
    if (x.collisions < skip) continue;
    const int b = static_cast<int>((x.collisions - skip) / block);
    if (b >= B) break;
    sum[static_cast<std::size_t>(b)] += f(x);
    cnt[static_cast<std::size_t>(b)] += 1.0;
  }
  for (int b = 0; b < B; ++b)
    if (cnt[static_cast<std::size_t>(b)] > 0) out.push_back(sum[static_cast<std::size_t>(b)] / cnt[static_cast<std::size_t>(b)]);
  return out;
}

// T_rot/T_tr block means and, for an inelastic run, the energy lost and the
// collisions over the window against the Maxwellian (Enskog) predictions
// integrated over the measured T_tr(t), T_rot(t). The second separates the
// collision rate from the loss per collision: their quotient is the loss per
// collision against the Maxwellian one.
void measure_rough_run(const std::vector<ClockSample>& s, const RoughWindow& w, int B, double n, double g, double e,
                       double beta, RoughRun& r) {
  r.collisions_end = s.back().collisions;
  r.blocks = clock_blocks(s, w.skip, w.block_c, B, [](const ClockSample& x) { return x.T_rot[0] / x.T[0]; });
  const auto [first, last] = window_of(s, w.skip, w.block_c, B);
  if (e >= 1.0 || first >= last) return;
  const th::Mixture mix = th::single_species(n, 1.0, 1.0, e);
  const th::Contacts c = rough_contacts(beta);
  const double expected = clock_integral(s, first, last, [&](const ClockSample& x) {
    return th::energy_cooling_rate(mix, c, x.T, x.T_rot) * x.energy;
  });
  r.loss_ratio = (s[first].energy - s[last].energy) / expected;
  const double collisions = clock_integral(s, first, last, [&](const ClockSample& x) {
    return th::enskog_collision_frequency(n, 1.0, g, x.T[0], 1.0);
  });
  r.collision_ratio = (s[last].collisions - s[first].collisions) / collisions;
}

struct RoughPoint {
  double e, beta;
};

void run_rough(Context& ctx, RoughRun& r, RoughPoint pt, std::size_t ip, int rep) {
  const Params& P = ctx.p;
  Timer timer;
  const double n = 0.02, g = th::cs_contact_value(th::packing_fraction(n, 1.0));
  const bool elastic = pt.e >= 1.0;
  const RoughWindow w = rough_window(n, g, pt.e, pt.beta, P.c7_blocks, elastic ? 10.0 : 8.0);
  r.N = P.c7_particles;
  r.L = std::cbrt(static_cast<double>(r.N) / n);
  r.Lc = elastic ? 0.0 : th::shear_mode_critical_length(n, 1.0, pt.e, g);
  Spec spec = periodic_spec(r.N, n, one_species(), pt.e, case_seed(ctx.options.seed, 7, static_cast<int>(ip) * 100 + rep));
  spec.system.species[0].inertia = kSolidSphere;
  if (!elastic) spec.system.tangential_restitution = {pt.beta};
  spec.run.relax_time = elastic ? 0.0 : 10.0 / w.nu0;
  spec.run.time = 10.0 * w.t_end;  // a bound: the clock below stops the run
  spec.run.sample_interval = spec.run.time;
  Simulation sim(spec);
  if (elastic) sim.set_tangential_restitution({pt.beta});  // from rest: T_rot = 0 at the start
  const double e0 = sim.kinetic_energy() + sim.rotational_energy();
  const double c_end = w.skip + P.c7_blocks * w.block_c;
  const std::vector<ClockSample> clock = run_on_collision_clock(sim, c_end, c_end / 2000.0);
  r.drift = std::abs((sim.kinetic_energy() + sim.rotational_energy()) / e0 - 1.0);
  r.cumulants = velocity_cumulants(sim.snapshot());
  measure_rough_run(clock, w, P.c7_blocks, n, g, pt.e, pt.beta, r);
  ctx.log("case 7: rough e = " + fmt("%g", pt.e) + ", beta = " + fmt("%g", pt.beta) + " seed " + std::to_string(rep),
          timer.seconds());
}

std::vector<Row> rough_rows(const std::vector<RoughRun>& runs, const std::vector<RoughPoint>& points, int R,
                            const Params& P) {
  std::vector<Row> rows;
  const double n = 0.02, g = th::cs_contact_value(th::packing_fraction(n, 1.0));
  for (std::size_t ip = 0; ip < points.size(); ++ip) {
    const RoughPoint pt = points[ip];
    const bool elastic = pt.e >= 1.0;
    // near the Maxwellian (judged) from beta = 0.5 up; below it the
    // cumulants grow large (see the case's comment) and the rows are shown
    const bool judged = pt.beta >= 0.5;
    const RoughWindow w = rough_window(n, g, pt.e, pt.beta, P.c7_blocks, elastic ? 10.0 : 8.0);
    std::vector<double> ratio, loss, rate, first_last, colls, a20, a02, a11;
    double worst_drift = 0.0;
    for (int rep = 0; rep < R; ++rep) {
      const RoughRun& r = runs[ip * static_cast<std::size_t>(R) + static_cast<std::size_t>(rep)];
      double mean = 0.0;
      for (double b : r.blocks) mean += b / static_cast<double>(r.blocks.size());
      ratio.push_back(mean);
      loss.push_back(r.loss_ratio);
      rate.push_back(r.collision_ratio);
      first_last.push_back(r.blocks.back() - r.blocks.front());
      colls.push_back(r.collisions_end);
      a20.push_back(r.cumulants.a20);
      a02.push_back(r.cumulants.a02);
      a11.push_back(r.cumulants.a11);
      worst_drift = std::max(worst_drift, r.drift);
    }
    const RoughRun& r0 = runs[ip * static_cast<std::size_t>(R)];
    const std::string name = elastic ? "7 rough elastic β=1" : "7 rough HCS e=" + fmt("%g", pt.e) + " β=" + fmt("%g", pt.beta);
    auto add = [&](const std::string& q, const std::vector<double>& v, double theory, Check check) {
      Row row = measured_row(name, q, stats::mean_and_error(v), seeds_text(v.size()));
      row.theory = theory;
      row.check = check;
      rows.push_back(row);
      return rows.size() - 1;
    };
    const std::size_t i0 = add(elastic ? "T_rot/T_tr, equipartition" : "T_rot/T_tr vs Maxwellian HCS", ratio,
                               elastic ? 1.0 : w.ratio, judged ? band(elastic ? 0.001 : 0.03) : info());
    rows[i0].note = "N = " + std::to_string(r0.N) + ", n = 0.02, q = 0.4; " + std::to_string(P.c7_blocks) +
                    " blocks of " + fmt("%.3g", w.block_c) + " collisions per particle after " + fmt("%.3g", w.skip) +
                    (elastic ? " (started without spin)" : "") + "; " +
                    fmt("%.0f", stats::mean_and_error(colls).mean) + " collisions per particle in all" +
                    (judged ? "" : "; not judged: beyond the Maxwellian approximation (a DSMC of the Boltzmann "
                                 "equation finds the same ratio), see the cumulants below");
    if (elastic) {
      rows.push_back(energy_drift_row(name, "energy drift |E_end/E_0 − 1| (with rotation), worst seed", worst_drift));
      continue;
    }
    // the rates at the measured temperatures are judged at every beta: the
    // cumulants enter them only through collision-weighted corrections (see
    // the case's comment), unlike the ratio, which they move at beta = 0
    add("energy lost / ∫ζ_M(T_tr,T_rot) E dt", loss, 1.0, band(0.03));
    const std::size_t ic = add("collisions / ∫ν_Enskog(T_tr) dt", rate, 1.0, band(0.01));
    rows[ic].note = "loss per collision / Maxwellian: " +
                    fmt("%.4f", stats::mean_and_error(loss).mean / stats::mean_and_error(rate).mean);
    const std::size_t i2 = add("homogeneity: T_rot/T_tr last − first block", first_last, 0.0,
                               judged ? band(0.0, 3.0, 0.02) : info());
    rows[i2].note = "L / L_c(smooth, same e) = " + fmt("%.2f", r0.L / r0.Lc);
    for (auto [q, v] : {std::pair{"cumulant a02 of ω, end (Maxwellian 0)", &a02},
                        std::pair{"cumulant a11 of v and ω, end (Maxwellian 0)", &a11},
                        std::pair{"cumulant a20 of v, end (Maxwellian 0)", &a20}}) {
      Row c = measured_row(name, q, stats::mean_and_error(*v), seeds_text(v->size()));
      c.theory = 0.0;
      c.check = info();
      c.precision = 2;
      rows.push_back(c);
    }
  }
  return rows;
}

Plan case7(Context& ctx) {
  const std::vector<RoughPoint> points{{0.9, 0.0}, {0.9, 0.5}, {0.9, 1.0}, {0.7, 0.0}, {0.7, 1.0}, {1.0, 1.0}};
  const int R = ctx.p.c7_replicas;
  auto runs = std::make_shared<std::vector<RoughRun>>(points.size() * static_cast<std::size_t>(R));
  Plan plan;
  for (std::size_t ip = 0; ip < points.size(); ++ip)
    for (int rep = 0; rep < R; ++rep) {
      const std::size_t slot = ip * static_cast<std::size_t>(R) + static_cast<std::size_t>(rep);
      plan.cost.push_back(1.0);
      plan.tasks.push_back([&ctx, runs, slot, pt = points[ip], ip, rep] { run_rough(ctx, (*runs)[slot], pt, ip, rep); });
    }
  plan.finish = [runs, points, R, &P = ctx.p] { return rough_rows(*runs, points, R, P); };
  return plan;
}

// ===========================================================================
// Case 8: viscoelastic cooling, T ~ tau^(-5/3), beside Haff's tau^-2
// ===========================================================================
//
// Theory. With e(g_n) = 1 - C1 delta g_n^(1/5) + ... (engine/src/viscoelastic.hpp)
// the cooling rate of a dilute gas grows as delta T^(1/10) sqrt(T), so at late
// times dT/dt ~ -T^(8/5) and T ~ tau^(-5/3) (Schwager & Poeschel, PRE 57, 650
// (1998); Brilliantov & Poeschel, Kinetic Theory of Granular Gases, OUP 2004,
// ch. 7), while constant e gives Haff's T ~ tau^-2. The test: the exponent
// d ln T / d ln tau fitted over the last decade of the run, measured and from
// the Maxwellian theory integrated over the same samples (dT/dt = -zeta(T) T
// with theory::energy_cooling_rate, the exact e(g_n) averaged over the
// collisions, RK4), for a viscoelastic gas (delta = 0.1: e = 0.89 at the
// start's thermal speed) and a constant-e gas (e = 0.9). The theory's
// exponent over a finite window lies a little short of the asymptotic -5/3
// and -2 (both quoted). Allowance 0.02 absolute on the exponent and 3% on
// T(tau_end): the Maxwellian rate leaves out the Sonine factor 1 + 3 a2/16;
// a2 is constant for constant e (-0.015 at e = 0.9, van Noije & Ernst 1998)
// and drops out of the exponent, while for viscoelastic particles it is small
// and changes slowly with T (Brilliantov & Poeschel, PRE 61, 5573 (2000));
// the measured a2 at the end is reported beside. Plus 3 standard errors over
// seeds. The box side stays below 0.2 L_c of the constant-e gas (shear modes
// decay); the viscoelastic gas becomes ever more elastic.

struct CoolingRun {
  std::size_t N = 0;
  double exponent = 0, theory_exponent = 0, T_end_ratio = 0, collisions_end = 0, L_over_Lc = 0;
  double a2_end = 0;
};

// The slope of ln T against ln tau over the samples with tau in [t_end/10, t_end].
double late_exponent(const std::vector<double>& tau, const std::vector<double>& T) {
  std::vector<double> x, y, w;
  const double t_end = tau.back();
  for (std::size_t i = 0; i < tau.size(); ++i)
    if (tau[i] >= 0.1 * t_end) {
      x.push_back(std::log(tau[i]));
      y.push_back(std::log(T[i]));
      w.push_back(1.0);
    }
  return stats::fit_line(x, y, w).slope;
}

// T(tau) of the Maxwellian theory from T(0) = T0 at the given times (RK4 in
// ln T, steps of at most 1/200 of the local cooling time).
std::vector<double> theory_cooling(const th::Mixture& mix, const th::Contacts& c, double T0,
                                   const std::vector<double>& times) {
  auto rate = [&](double lnT) { return -th::energy_cooling_rate(mix, c, {std::exp(lnT)}, {}); };
  std::vector<double> out;
  double t = 0.0, y = std::log(T0);
  for (double target : times) {
    while (t < target) {
      const double h = std::min(target - t, 0.005 / std::abs(rate(y)));
      const double k1 = rate(y), k2 = rate(y + 0.5 * h * k1), k3 = rate(y + 0.5 * h * k2), k4 = rate(y + h * k3);
      y += h * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0;
      t += h;
    }
    out.push_back(std::exp(y));
  }
  return out;
}

void run_cooling(Context& ctx, CoolingRun& r, bool viscoelastic, int rep) {
  const Params& P = ctx.p;
  Timer timer;
  const double n = 0.02, g = th::cs_contact_value(th::packing_fraction(n, 1.0));
  const double e = 0.9, delta = 0.1;
  const th::Mixture mix = th::single_species(n, 1.0, 1.0, e);
  const th::Contacts c = viscoelastic ? th::Contacts{{}, {}, {delta}} : th::Contacts{};
  const double zeta0 = th::energy_cooling_rate(mix, c, {1.0}, {});
  r.N = P.c8_particles;
  r.L_over_Lc = std::cbrt(static_cast<double>(r.N) / n) / th::shear_mode_critical_length(n, 1.0, e, g);
  Spec spec = periodic_spec(r.N, n, one_species(), e, case_seed(ctx.options.seed, 8, (viscoelastic ? 100 : 0) + rep));
  if (viscoelastic) {
    spec.system.restitution_model = RestitutionModel::viscoelastic;
    spec.system.viscoelastic_delta = delta;
  }
  const double nu0 = th::enskog_collision_frequency(n, 1.0, g, 1.0, 1.0);
  spec.run.relax_time = 10.0 / nu0;
  spec.run.time = P.c8_time * 2.0 / zeta0;
  spec.run.sample_interval = spec.run.time / 1000.0;
  Simulation sim(spec);
  sim.advance_to(1e300);
  std::vector<double> tau, T;
  const Sample* start = nullptr;
  for (const Sample& s : sim.samples()) {
    if (s.tau < -1e-12) continue;
    if (!start) start = &s;
    if (s.tau <= 0.0) continue;
    tau.push_back(s.tau);
    T.push_back(s.temperature[0]);
  }
  const std::vector<double> T_th = theory_cooling(mix, c, start->temperature[0], tau);
  r.exponent = late_exponent(tau, T);
  r.theory_exponent = late_exponent(tau, T_th);
  r.T_end_ratio = T.back() / T_th.back();
  r.a2_end = velocity_cumulants(sim.snapshot()).a20;
  r.collisions_end = 2.0 * static_cast<double>(sim.counters().pair_collisions - start->counters.pair_collisions) /
                     static_cast<double>(r.N);
  ctx.log(std::string("case 8: ") + (viscoelastic ? "viscoelastic" : "constant e") + " cooling seed " +
              std::to_string(rep),
          timer.seconds());
}

std::vector<Row> cooling_rows(const std::vector<CoolingRun>& runs, int R) {
  std::vector<Row> rows;
  for (int v = 1; v >= 0; --v) {
    const bool viscoelastic = v == 1;
    std::vector<double> expo, theory, t_end, colls, a2;
    for (int rep = 0; rep < R; ++rep) {
      const CoolingRun& r = runs[static_cast<std::size_t>(v * R + rep)];
      expo.push_back(r.exponent);
      theory.push_back(r.theory_exponent);
      t_end.push_back(r.T_end_ratio);
      colls.push_back(r.collisions_end);
      a2.push_back(r.a2_end);
    }
    const std::string name = viscoelastic ? "8 viscoelastic δ=0.1" : "8 constant e=0.9";
    Row a = measured_row(name, "d ln T / d ln τ, last decade", stats::mean_and_error(expo), seeds_text(expo.size()));
    a.theory = stats::mean_and_error(theory).mean;
    a.check = band(0.0, 3.0, 0.02);
    a.note = std::string("asymptote ") + (viscoelastic ? "−5/3 (Schwager & Pöschel 1998)" : "−2 (Haff 1983)") +
             "; theory: the Maxwellian T(τ) fitted the same way; N = " + std::to_string(runs[0].N) + ", L/L_c = " +
             fmt("%.2f", runs[0].L_over_Lc) + ", " + fmt("%.0f", stats::mean_and_error(colls).mean) +
             " collisions per particle";
    rows.push_back(a);
    Row b = measured_row(name, "T(τ_end) / T_Maxwell(τ_end)", stats::mean_and_error(t_end), seeds_text(t_end.size()));
    b.theory = 1.0;
    b.check = band(0.03);
    rows.push_back(b);
    Row c = measured_row(name, "Sonine a2 of v, end (Maxwellian 0)", stats::mean_and_error(a2), seeds_text(a2.size()));
    c.theory = viscoelastic ? 0.0 : th::sonine_a2(0.9);
    c.check = info();
    c.precision = 2;
    rows.push_back(c);
  }
  return rows;
}

Plan case8(Context& ctx) {
  const int R = ctx.p.c8_replicas;
  auto runs = std::make_shared<std::vector<CoolingRun>>(2 * static_cast<std::size_t>(R));
  Plan plan;
  for (int v = 0; v < 2; ++v)
    for (int rep = 0; rep < R; ++rep) {
      plan.cost.push_back(1.5);
      plan.tasks.push_back([&ctx, runs, v, rep, R] { run_cooling(ctx, (*runs)[static_cast<std::size_t>(v * R + rep)], v == 1, rep); });
    }
  plan.finish = [runs, R] { return cooling_rows(*runs, R); };
  return plan;
}

// ===========================================================================
// Case 9: the shape of the velocity distribution (the sampler's moments)
// ===========================================================================
//
// What the run file's /observables/sonine_a2 and velocity_kurtosis hold,
// measured by the sampler (docs/model.md), against kinetic theory, one
// species of unit spheres at n = 0.02 in a periodic box:
//   * elastic: equilibrium is Maxwellian, a2 = 0 and kurtosis 3 exactly
//     (finite N in the microcanonical ensemble shifts a2 by O(1/N) ~ 1e-4,
//     far below the errors): no allowance.
//   * the homogeneous cooling state at e = 0.5, a2 = 16(1-e)(1-2e^2)/(81 -
//     17e + 30e^2(1-e)) = 0.0525 (van Noije & Ernst, Granular Matter 1, 57
//     (1998), linear first Sonine approximation; theory::sonine_a2), the
//     kurtosis of an isotropic distribution 3 (1 + a2). Allowance 0.01 on a2
//     (0.03 on the kurtosis): what the linear first Sonine approximation
//     leaves out, the a2^2 terms and the third Sonine coefficient a3, of the
//     order of a2 at strong dissipation (Brilliantov & Poeschel, Europhys.
//     Lett. 74, 424 (2006)). The box (L ~ 0.3 L_c at N = 2000, 0.5 L_c at
//     10^4) is stable against clustering (case 4's argument); the run goes
//     from a relaxed elastic start to 60 collisions per particle, and the
//     samples after the first 15 (the Maxwellian start's transient), one per
//     collision per particle (the cooling gas's clock; a sample a fixed time
//     apart would crowd at the end), are averaged.
// Errors: each replica's mean over its samples, the error over the seeds.

struct DistributionRun {
  double a2 = 0, kurtosis = 0, collisions = 0;
  std::size_t samples = 0;
};

void run_distribution(Context& ctx, DistributionRun& r, double e, std::size_t N, int k) {
  Timer timer;
  const double n = 0.02, g = th::cs_contact_value(th::packing_fraction(n, 1.0));
  const double nu0 = th::enskog_collision_frequency(n, 1.0, g, 1.0, 1.0);
  Spec spec = periodic_spec(N, n, one_species(), e, case_seed(ctx.options.seed, 9, k));
  const bool elastic = e == 1.0;
  spec.run.relax_time = (elastic ? 20.0 : 10.0) / nu0;
  if (elastic) {  // a sample every 2 collisions per particle
    spec.run.sample_interval = 2.0 / nu0;
    spec.run.time = 100 * spec.run.sample_interval;
  } else {  // Haff: (2 nu0 / zeta0) ln(1 + zeta0 tau / 2) collisions per particle by tau
    const double zeta0 = th::hcs_cooling_rate(n, 1.0, g, 1.0, 1.0, e);
    spec.run.time = 2.0 / zeta0 * std::expm1(60.0 * zeta0 / (2.0 * nu0));
    spec.run.sample_interval = spec.run.time / 4000.0;  // under a collision per particle apart from 15 on
  }
  Simulation sim(spec);
  sim.advance_to(spec.run.time);
  const double per_particle = 2.0 / static_cast<double>(N);
  const Sample* start = nullptr;
  double a2 = 0, kurtosis = 0, next = 15.0;  // HCS: the first sample past each whole collision per particle
  for (const Sample& s : sim.samples()) {
    if (s.tau < -1e-12) continue;
    if (!start) start = &s;
    const double collisions = per_particle * static_cast<double>(s.counters.pair_collisions - start->counters.pair_collisions);
    if (s.tau <= 0.0 || (!elastic && collisions < next)) continue;
    next = std::floor(collisions) + 1.0;
    a2 += s.sonine_a2[0];
    kurtosis += s.velocity_kurtosis[0];
    ++r.samples;
    r.collisions = collisions;
  }
  r.a2 = a2 / static_cast<double>(r.samples);
  r.kurtosis = kurtosis / static_cast<double>(r.samples);
  ctx.log("case 9: velocity distribution e = " + fmt("%g", e) + " seed " + std::to_string(k), timer.seconds());
}

std::vector<Row> distribution_rows(const std::vector<DistributionRun>& runs, const std::vector<double>& es, int R,
                                   std::size_t N) {
  std::vector<Row> rows;
  for (std::size_t ie = 0; ie < es.size(); ++ie) {
    const double e = es[ie];
    std::vector<double> a2, kurtosis;
    for (int rep = 0; rep < R; ++rep) {
      const DistributionRun& r = runs[ie * static_cast<std::size_t>(R) + static_cast<std::size_t>(rep)];
      a2.push_back(r.a2);
      kurtosis.push_back(r.kurtosis);
    }
    const bool elastic = e == 1.0;
    const std::string name = elastic ? "9 distribution e=1" : "9 distribution HCS e=" + fmt("%g", e);
    const double theory = elastic ? 0.0 : th::sonine_a2(e);
    Row a = measured_row(name, elastic ? "Sonine a2 (Maxwellian 0)" : "Sonine a2 vs van Noije & Ernst",
                         stats::mean_and_error(a2), seeds_text(a2.size()));
    a.theory = theory;
    a.check = band(0.0, 3.0, elastic ? 0.0 : 0.01);
    a.precision = 3;
    const DistributionRun& r0 = runs[ie * static_cast<std::size_t>(R)];
    a.note = "N = " + std::to_string(N) + ", n = 0.02; the mean of " + std::to_string(r0.samples) + " samples" +
             (elastic ? " 2 collisions per particle apart"
                      : ", one per collision per particle from 15 to " + fmt("%.0f", r0.collisions));
    rows.push_back(a);
    Row b = measured_row(name, "kurtosis <v_x^4>/<v_x^2>^2 vs 3 (1 + a2)", stats::mean_and_error(kurtosis),
                         seeds_text(kurtosis.size()));
    b.theory = 3.0 * (1.0 + theory);
    b.check = band(0.0, 3.0, elastic ? 0.0 : 0.03);
    b.precision = 4;
    rows.push_back(b);
  }
  return rows;
}

Plan case9(Context& ctx) {
  const bool quick = ctx.options.quick;
  const std::size_t N = quick ? 2000 : 10000;
  const int R = quick ? 4 : 6;
  const std::vector<double> es = {1.0, 0.5};
  auto runs = std::make_shared<std::vector<DistributionRun>>(es.size() * static_cast<std::size_t>(R));
  Plan plan;
  add_replica_tasks(plan, es, R, 0.3, [&ctx, runs, N](std::size_t slot, double e, std::size_t ie, int rep) {
    run_distribution(ctx, (*runs)[slot], e, N, static_cast<int>(ie) * 100 + rep);
  });
  plan.finish = [runs, es, R, N] { return distribution_rows(*runs, es, R, N); };
  return plan;
}

// ===========================================================================
// Case 10: a binary rough mixture: T_1/T_2 and T_rot,i/T_i of the HCS
// ===========================================================================
//
// Theory. Two species of rough spheres cool homogeneously with all four
// temperatures decaying at one rate; in the Maxwellian approximation that
// fixes T_1/T_2 and theta_i = T_rot,i/T_i (Santos, Kremer & Garzo, Prog.
// Theor. Phys. Suppl. 184, 31 (2010); theory::binary_rough_hcs, the
// production rates (R1)-(R3) of rough_theory.cpp). The mixture: equal
// numbers, sigma_2 = 1.5 sigma_1, m_2 = m_1 / 2 (the larger spheres the
// lighter), solid spheres (kappa = 2/5), e = 0.9 for every pair, beta = 0 and
// 1; n = 0.02. The smooth mixture (Garzo & Dufty) would have T_1/T_2 = 1.11;
// rough, the theory gives 1.34 (beta = 0) and 1.04 (beta = 1), with theta_1
// and theta_2 apart by a factor two at beta = 0.
// What is judged: at beta = 1, where the one-species ratio and the smooth
// mixture's T_A/T_B agree with the Maxwellian theory within 0.8% (cases 5,
// 7), T_1/T_2 with an allowance of 2% (Garzo & Dufty 1999b and the DSMC of
// Montanero & Garzo 2002 put the Sonine corrections to the smooth mixture's
// ratio at ~1% for moderate dissipation) and theta_i at 3% as in case 7; at
// beta = 0 the Maxwellian theta is 4-8% off in one species (case 7, where a
// DSMC of the Boltzmann equation agrees with the engine), so the ratios are
// shown, not judged. The energy lost over the window against the Maxwellian
// rate at the measured temperatures is judged at both, 3% as in case 7.
// Window and clock as in case 7, from the one-species relaxation rate at
// the same (e, beta).

constexpr double kRoughSize2 = 1.5, kRoughMass2 = 0.5;

th::Mixture rough_binary_mixture(double n, double e) {
  return th::binary_mixture(n, 0.5, 1.0, kRoughSize2, 1.0, kRoughMass2, e, e, e);
}

struct RoughBinaryRun {
  std::vector<double> ratio, theta1, theta2;  // block means
  double loss_ratio = 0, collisions_end = 0, L = 0;
};

void run_rough_binary(Context& ctx, RoughBinaryRun& r, double beta, std::size_t ip, int rep) {
  const Params& P = ctx.p;
  Timer timer;
  const double n = 0.02, e = 0.9, g = th::cs_contact_value(th::packing_fraction(n, 1.0));
  const RoughWindow w = rough_window(n, g, e, beta, P.c7_blocks, 8.0);
  const std::vector<SpeciesSpec> species{SpeciesSpec{"A", 1.0, 1.0, 0.5}, SpeciesSpec{"B", kRoughMass2, kRoughSize2, 0.5}};
  Spec spec = periodic_spec(P.c7_particles, n, species, e, case_seed(ctx.options.seed, 10, static_cast<int>(ip) * 100 + rep));
  spec.system.tangential_restitution.assign(4, beta);
  spec.run.relax_time = 10.0 / w.nu0;
  spec.run.time = 10.0 * w.t_end;  // a bound: the clock stops the run
  spec.run.sample_interval = spec.run.time;
  Simulation sim(spec);
  r.L = sim.box()[0];
  const double c_end = w.skip + P.c7_blocks * w.block_c;
  const std::vector<ClockSample> s = run_on_collision_clock(sim, c_end, c_end / 2000.0);
  r.collisions_end = s.back().collisions;
  r.ratio = clock_blocks(s, w.skip, w.block_c, P.c7_blocks, [](const ClockSample& x) { return x.T[0] / x.T[1]; });
  r.theta1 = clock_blocks(s, w.skip, w.block_c, P.c7_blocks, [](const ClockSample& x) { return x.T_rot[0] / x.T[0]; });
  r.theta2 = clock_blocks(s, w.skip, w.block_c, P.c7_blocks, [](const ClockSample& x) { return x.T_rot[1] / x.T[1]; });
  const auto [first, last] = window_of(s, w.skip, w.block_c, P.c7_blocks);
  const th::Mixture mix = rough_binary_mixture(n, e);
  const th::Contacts c{{kSolidSphere, kSolidSphere}, {beta, beta, beta, beta}, {}};
  const double expected = clock_integral(s, first, last, [&](const ClockSample& x) {
    return th::energy_cooling_rate(mix, c, x.T, x.T_rot) * x.energy;
  });
  r.loss_ratio = (s[first].energy - s[last].energy) / expected;
  ctx.log("case 10: rough binary beta = " + fmt("%g", beta) + " seed " + std::to_string(rep), timer.seconds());
}

std::vector<Row> rough_binary_rows(const std::vector<RoughBinaryRun>& runs, const std::vector<double>& betas, int R,
                                   const Params& P) {
  std::vector<Row> rows;
  const double n = 0.02, e = 0.9;
  for (std::size_t ip = 0; ip < betas.size(); ++ip) {
    const double beta = betas[ip];
    const bool judged = beta >= 0.5;
    const th::BinaryRoughHcs h =
        th::binary_rough_hcs(rough_binary_mixture(n, e), {{kSolidSphere, kSolidSphere}, {beta, beta, beta, beta}, {}});
    std::vector<double> ratio, theta1, theta2, loss, colls;
    for (int rep = 0; rep < R; ++rep) {
      const RoughBinaryRun& r = runs[ip * static_cast<std::size_t>(R) + static_cast<std::size_t>(rep)];
      auto mean = [](const std::vector<double>& v) {
        double m = 0.0;
        for (double x : v) m += x / static_cast<double>(v.size());
        return m;
      };
      ratio.push_back(mean(r.ratio));
      theta1.push_back(mean(r.theta1));
      theta2.push_back(mean(r.theta2));
      loss.push_back(r.loss_ratio);
      colls.push_back(r.collisions_end);
    }
    const std::string name = "10 rough binary e=0.9 β=" + fmt("%g", beta);
    auto add = [&](const std::string& q, const std::vector<double>& v, double theory, Check check) {
      Row row = measured_row(name, q, stats::mean_and_error(v), seeds_text(v.size()));
      row.theory = theory;
      row.check = check;
      rows.push_back(row);
      return rows.size() - 1;
    };
    const std::size_t i0 = add("T_1/T_2 vs Santos-Kremer-Garzó (Maxwellian)", ratio, h.temperature_ratio,
                               judged ? band(0.02) : info());
    const RoughBinaryRun& r0 = runs[ip * static_cast<std::size_t>(R)];
    rows[i0].note = "N = " + std::to_string(P.c7_particles) + ", n = 0.02, x_1 = 0.5, σ_2 = 1.5, m_2 = 0.5, κ = 0.4, L = " +
                    fmt("%.1f", r0.L) + "; " + std::to_string(P.c7_blocks) + " blocks after the one-species skip; " +
                    fmt("%.0f", stats::mean_and_error(colls).mean) + " collisions per particle in all" +
                    (judged ? "" : "; not judged at β = 0: the Maxwellian θ is off by 4-8% (case 7)");
    add("T_rot,1/T_1 vs Santos-Kremer-Garzó (Maxwellian)", theta1, h.rotation_ratio[0], judged ? band(0.03) : info());
    add("T_rot,2/T_2 vs Santos-Kremer-Garzó (Maxwellian)", theta2, h.rotation_ratio[1], judged ? band(0.03) : info());
    add("energy lost / ∫ζ_M(T_i,T_rot,i) E dt", loss, 1.0, band(0.03));
  }
  return rows;
}

Plan case10(Context& ctx) {
  const std::vector<double> betas{0.0, 1.0};
  const int R = ctx.p.c7_replicas;
  auto runs = std::make_shared<std::vector<RoughBinaryRun>>(betas.size() * static_cast<std::size_t>(R));
  Plan plan;
  add_replica_tasks(plan, betas, R, 1.0, [&ctx, runs](std::size_t slot, double beta, std::size_t ip, int rep) {
    run_rough_binary(ctx, (*runs)[slot], beta, ip, rep);
  });
  plan.finish = [runs, betas, R, &P = ctx.p] { return rough_binary_rows(*runs, betas, R, P); };
  return plan;
}

// ===========================================================================
// Case 11: self-diffusion from the mean-square displacement (phi = 0.01)
// ===========================================================================
//
// The sampler's /observables/mean_square_displacement of an elastic one-
// species gas at phi = 0.01 against Chapman-Enskog: case 3's theory and
// allowance (1.019 [D]_1, 1%: ring collisions O(phi), the periodic box's
// -0.2%), measured the other way, by Einstein's relation instead of
// Green-Kubo. The MSD tends to 6 D (tau - tau_v (1 - exp(-tau/tau_v))),
// tau_v = m D / T: the slope of a straight line fitted over 10-40 tau_v
// (after 20 collisions per particle of relaxation) is 6 D to e^-10. One D per
// seed; the error over the seeds. The unwrapping (each step since the
// previous sample as the nearest periodic image) holds while no particle
// crosses half the box between samples: tau_v / 5 apart, under 1 % of the
// side at the thermal speed.

void run_msd(Context& ctx, double& D, double& ratio, std::size_t N, int k) {
  Timer timer;
  const double phi = 0.01, n = density_of(phi), g = th::cs_contact_value(phi);
  const double D1 = th::enskog_self_diffusion(n, 1.0, g, 1.0, 1.0), tau_v = th::velocity_relaxation_time(D1, 1.0, 1.0);
  Spec spec = periodic_spec(N, n, one_species(), 1.0, case_seed(ctx.options.seed, 11, k));
  spec.run.relax_time = 20.0 / th::enskog_collision_frequency(n, 1.0, g, 1.0, 1.0);
  spec.run.sample_interval = tau_v / 5.0;
  spec.run.time = 40.0 * tau_v;
  Simulation sim(spec);
  sim.advance_to(spec.run.time);
  D = msd_diffusion(sim.samples(), 0, 10.0 * tau_v - 1e-9, 3);
  const double T = sim.samples().back().temperature[0];  // elastic: the relaxed T, conserved
  ratio = D / th::enskog_self_diffusion(n, 1.0, g, T, 1.0);
  ctx.log("case 11: MSD seed " + std::to_string(k), timer.seconds());
}

Plan case11(Context& ctx) {
  const bool quick = ctx.options.quick;
  const std::size_t N = quick ? 2000 : 8000;
  const int R = quick ? 4 : 6;
  auto D = std::make_shared<std::vector<double>>(static_cast<std::size_t>(R));
  auto ratio = std::make_shared<std::vector<double>>(static_cast<std::size_t>(R));
  Plan plan;
  add_replica_tasks(plan, {1.0}, R, 0.2, [&ctx, D, ratio, N](std::size_t slot, double, std::size_t, int rep) {
    run_msd(ctx, (*D)[slot], (*ratio)[slot], N, rep);
  });
  plan.finish = [D, ratio, N] {
    const double n = density_of(0.01), D1 = th::enskog_self_diffusion(n, 1.0, th::cs_contact_value(0.01), 1.0, 1.0);
    const stats::Estimate r = stats::mean_and_error(*ratio);
    Row a = measured_row("11 MSD diffusion φ=0.01", "D/[D]_1, MSD slope over 10-40 τ_v, vs 1.019", r,
                         seeds_text(ratio->size()));
    a.theory = th::kSelfDiffusionSonineCorrection;
    a.check = band(0.01);
    a.precision = 4;
    a.note = "N = " + std::to_string(N) + "; [D]_1 (first Sonine, T = 1) = " + fmt("%.4g", D1) + ", measured D = " +
             fmt("%.4g", stats::mean_and_error(*D).mean) + " (each seed's D over its own [D]_1 at its relaxed T)";
    return std::vector<Row>{a};
  };
  return plan;
}

}  // namespace

Table run_validation(const Options& options) {
  Context ctx;
  ctx.options = options;
  ctx.p = params_for(options.quick);
  auto wanted = [&](int c) {
    return options.cases.empty() || std::find(options.cases.begin(), options.cases.end(), c) != options.cases.end();
  };
  std::vector<Plan> plans;
  std::shared_ptr<VibratedSet> vib;
  if (wanted(5) || wanted(6)) vib = std::make_shared<VibratedSet>();
  if (wanted(1)) plans.push_back(case1(ctx));
  if (wanted(2)) plans.push_back(case2(ctx));
  if (wanted(3)) plans.push_back(case3(ctx));
  if (wanted(4)) plans.push_back(case4(ctx));
  const bool want5 = wanted(5);
  if (want5 || vib) {
    Plan p5 = case5(ctx, vib);
    if (!want5) {
      // only the vibrated runs (case 6)
      const std::size_t hcs_tasks = p5.tasks.size() - vib->runs.size();
      p5.tasks.erase(p5.tasks.begin(), p5.tasks.begin() + static_cast<long>(hcs_tasks));
      p5.cost.erase(p5.cost.begin(), p5.cost.begin() + static_cast<long>(hcs_tasks));
      p5.finish = [] { return std::vector<Row>{}; };
    }
    plans.push_back(std::move(p5));
  }
  const std::size_t after_case6 = plans.size();  // the rows of the plans from here follow case 6's
  if (wanted(7)) plans.push_back(case7(ctx));
  if (wanted(8)) plans.push_back(case8(ctx));
  if (wanted(9)) plans.push_back(case9(ctx));
  if (wanted(10)) plans.push_back(case10(ctx));
  if (wanted(11)) plans.push_back(case11(ctx));
  // all simulations of all cases in one pool, longest first
  std::vector<std::pair<double, std::function<void()>*>> order;
  for (Plan& p : plans)
    for (std::size_t i = 0; i < p.tasks.size(); ++i) order.emplace_back(p.cost[i], &p.tasks[i]);
  std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<std::function<void()>> tasks;
  for (auto& o : order) tasks.push_back(*o.second);
  ctx.total = static_cast<int>(tasks.size());
  run_parallel(tasks, options.jobs);
  Table table;
  auto append = [&table](const std::vector<Row>& rows) { table.rows.insert(table.rows.end(), rows.begin(), rows.end()); };
  for (std::size_t k = 0; k < plans.size(); ++k) {
    if (k == after_case6 && wanted(6) && vib) append(case6_rows(*vib, ctx.p));
    append(plans[k].finish());
  }
  if (plans.size() == after_case6 && wanted(6) && vib) append(case6_rows(*vib, ctx.p));
  return table;
}

}  // namespace granmix::validation
