// The summary of a run, as `granmix run` prints it at the end and `granmix
// info` prints it again from the run's file: the system, the events, the
// energy books, each species, rotation, the velocity distributions' shape,
// cooling, the height profile and the VACF at a few lags.
#include "run_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "granmix/theory.hpp"
#include "render_common.hpp"

namespace granmix::cli {
namespace {

template <class Get>
double mean_over_last_half(const std::vector<Sample>& samples, double time, Get get) {
  double sum = 0.0;
  int n = 0;
  for (const Sample& s : samples) {
    if (s.tau >= 0.5 * time) {
      sum += get(s);
      ++n;
    }
  }
  return n ? sum / n : NAN;
}

// The energy line: E(tau_end)/E(0), what the plate put in and the
// collisions took out, and the balance's residual (E translational plus,
// for rough spheres, rotational, in the balance).
void print_energy(const std::vector<Sample>& samples) {
  const Sample& first = samples.front();
  const Sample& last = samples.back();
  const Sample* at_zero = &first;
  for (const Sample& s : samples)
    if (s.tau <= 0.0) at_zero = &s;
  const double e0 = at_zero->total_kinetic_energy();
  const double balance = (last.total_energy_of_motion() + last.potential_energy) -
                         (first.total_energy_of_motion() + first.potential_energy) -
                         (last.counters.energy_injected - first.counters.energy_injected) +
                         (last.counters.energy_dissipated - first.counters.energy_dissipated);
  if (e0 > 0.0) {
    std::printf("  energy      E(tau_end)/E(0) = %.4f; injected %.4g, dissipated %.4g, balance residual %.2e\n",
                last.total_kinetic_energy() / e0, last.counters.energy_injected, last.counters.energy_dissipated,
                balance / e0);
  } else {  // e.g. initial_temperature = 0
    std::printf("  energy      E(0) = 0 (no motion at tau = 0); E(tau_end) = %.4g, injected %.4g, dissipated %.4g\n",
                last.total_kinetic_energy(), last.counters.energy_injected, last.counters.energy_dissipated);
  }
}

// The label of the summary's ratio of the first two species' temperatures,
// in their own names: "T_big/T_small".
std::string temperature_ratio_label(const Spec& spec) {
  const auto& sp = spec.system.species;
  return "T_" + sp[0].name + "/T_" + sp[1].name;
}

// The summary's label column: 12 characters, or the label and a space when
// it is longer (a ratio of long species names).
std::string label(const std::string& text) {
  return text.size() < 12 ? text + std::string(12 - text.size(), ' ') : text + " ";
}

// Each species at the end, in columns as wide as the longest name, and the
// temperature ratio of the first two at the end and over the second half.
void print_species(const Spec& spec, const std::vector<Sample>& samples) {
  const Sample& last = samples.back();
  const auto& sp = spec.system.species;
  const std::vector<std::size_t> counts = species_counts(spec.system);
  std::size_t name_width = 3, mass_width = 5;
  for (const SpeciesSpec& s : sp) {
    name_width = std::max(name_width, s.name.size());
    mass_width = std::max(mass_width, num(s.mass, "%g").size());
  }
  const int nw = static_cast<int>(name_width), mw = static_cast<int>(mass_width);
  for (std::size_t a = 0; a < sp.size(); ++a) {
    std::printf("  species %-*s m = %-*s N = %-8zu T(tau_end) = %-10.4g <v^2>/3 = %.4g\n", nw, sp[a].name.c_str(), mw,
                num(sp[a].mass, "%g").c_str(), counts[a], last.temperature[a], last.mean_square_velocity[a]);
  }
  if (sp.size() < 2) return;
  const std::string ratio = "  " + label(temperature_ratio_label(spec));
  const double mean = mean_over_last_half(samples, spec.run.time, [](const Sample& s) { return s.temperature_ratio; });
  if (std::isfinite(last.temperature_ratio) && std::isfinite(mean))
    std::printf("%s%.4f at the end, %.4f averaged over the second half\n", ratio.c_str(), last.temperature_ratio, mean);
  else
    std::printf("%sundefined (a species without particles, or at rest)\n", ratio.c_str());
}

// Rough spheres: E_rot/E_tr, and each species' T_rot / T at the end and over
// the second half.
void print_rotation(const Spec& spec, const std::vector<Sample>& samples) {
  const Sample& last = samples.back();
  if (last.rotational_temperature.empty()) return;
  std::printf("  rotation    E_rot/E_tr = %.4g;", last.total_rotational_energy() / last.total_kinetic_energy());
  for (std::size_t a = 0; a < spec.system.species.size(); ++a) {
    const double mean = mean_over_last_half(samples, spec.run.time, [a](const Sample& s) { return s.rotation_ratio(a); });
    std::printf(" T_rot/T %s %.4f (end), %.4f (second half)", spec.system.species[a].name.c_str(), last.rotation_ratio(a),
                mean);
    if (a + 1 < spec.system.species.size()) std::printf(",");
  }
  std::printf("\n");
}

// Each species' Sonine a2 and component kurtosis at the end and averaged over
// the second half, with kinetic theory's values where they apply
// (theory_sonine_a2; the kurtosis of an isotropic distribution is 3 (1 + a2)).
void print_distributions(const Spec& spec, const std::vector<Sample>& samples) {
  const Sample& last = samples.back();
  const std::size_t S = spec.system.species.size();
  if (last.sonine_a2.size() != S) return;  // a file written before the distributions were
  std::printf("  velocities  Sonine a2 and kurtosis <v_x^4>/<v_x^2>^2 at the end (second-half mean):");
  for (std::size_t a = 0; a < S; ++a) {
    const double a2 = mean_over_last_half(samples, spec.run.time, [a](const Sample& s) { return s.sonine_a2[a]; });
    const double k = mean_over_last_half(samples, spec.run.time, [a](const Sample& s) { return s.velocity_kurtosis[a]; });
    std::printf(" %s a2 = %.4f (%.4f), kurtosis = %.4f (%.4f)%s", spec.system.species[a].name.c_str(),
                last.sonine_a2[a], a2, last.velocity_kurtosis[a], k, a + 1 < S ? ";" : "");
  }
  std::printf("\n");
  const double theory = theory_sonine_a2(spec);
  if (std::isnan(theory)) return;
  const bool elastic = theory == 0.0;
  std::printf("              theory: a2 = %.4f, kurtosis = 3 (1 + a2) = %.4f (%s)\n", theory, 3.0 * (1.0 + theory),
              elastic ? "an elastic gas: the Maxwellian"
                      : "the homogeneous cooling state, van Noije & Ernst, Granular Matter 1, 57 (1998)");
}

// The self-diffusion coefficient of each species from the slope of its
// mean-square displacement over the second half of the run, MSD = 2 d D tau
// (d = 3 axes in a periodic box, the 2 horizontal ones in a vibrated box;
// docs/model.md), with Chapman-Enskog's value where it applies: one species
// of elastic smooth spheres in a periodic box, [D]_1 = 3/(8 n sigma^2 g)
// sqrt(T/(pi m)) (Chapman & Cowling 1970, Carnahan-Starling g) times the
// higher-Sonine factor 1.019. In a cooling gas D falls with T: the slope is
// the second half's mean.
void print_diffusion(const Spec& spec, const std::vector<Sample>& samples) {
  const std::size_t S = spec.system.species.size();
  if (samples.back().mean_square_displacement.size() != S) return;  // a file from before the MSD
  const int axes = spec.system.boundary == Boundary::periodic ? 3 : 2;
  std::string line;
  for (std::size_t a = 0; a < S; ++a) {
    const double D = msd_diffusion(samples, a, 0.5 * spec.run.time, axes);
    if (std::isnan(D)) return;
    line += " " + spec.system.species[a].name + " " + num(D, "%.4g") + (a + 1 < S ? "," : "");
  }
  std::printf("  diffusion   D = slope of the MSD / %d over the second half (%s):%s\n", 2 * axes,
              axes == 3 ? "x, y, z" : "x, y: the vibrated box's horizontal axes", line.c_str());
  const SystemSpec& sys = spec.system;
  const bool elastic = std::all_of(sys.restitution.begin(), sys.restitution.end(), [](double e) { return e == 1.0; });
  if (S != 1 || sys.boundary != Boundary::periodic || !elastic || is_rough(sys)) return;
  const double n = sys.number_density, sigma = sys.species[0].diameter, m = sys.species[0].mass;
  const double g = theory::cs_contact_value(theory::packing_fraction(n, sigma));
  const double T = samples.back().temperature[0];
  if (!(T > 0.0)) return;
  std::printf("              Chapman-Enskog: D = %.4g (1.019 [D]_1, elastic hard spheres at the final T)\n",
              theory::kSelfDiffusionSonineCorrection * theory::enskog_self_diffusion(n, sigma, g, T, m));
}

// A vibrated box: each species' mean height above the plate and its spread
// at the end, and the ratio of the first two over the second half.
void print_heights(const Spec& spec, const std::vector<Sample>& samples) {
  const Sample& last = samples.back();
  if (last.mean_height.size() != spec.system.species.size()) return;
  std::printf("  heights     <z - z_b> (spread) at the end:");
  for (std::size_t a = 0; a < spec.system.species.size(); ++a)
    std::printf(" %s %.4g (%.3g)%s", spec.system.species[a].name.c_str(), last.mean_height[a], last.height_spread[a],
                a + 1 < spec.system.species.size() ? "," : "");
  if (spec.system.species.size() >= 2) {
    const double mean = mean_over_last_half(samples, spec.run.time, [](const Sample& s) { return s.height_ratio; });
    std::printf("; %s/%s %.4f at the end, %.4f averaged over the second half", spec.system.species[0].name.c_str(),
                spec.system.species[1].name.c_str(), last.height_ratio, mean);
  }
  std::printf("\n");
}

// Why the Enskog cooling rate, that of a homogeneous gas at the box's mean
// density, does not describe this run; "" when it does. The criterion
// (docs/model.md): the density varies by more than about 20 % over the box, either
// by the barometric law, m_a g L_z / T_a > 0.2 for some species at the last
// sample, or, measured, the densest height bin of the profiles holding more
// than 1.2 times the box's mean density.
std::string enskog_caveat(const io::RunOutput& out, const Sample& last) {
  const Spec& spec = out.spec;
  if (spec.system.boundary != Boundary::vibrated) return "";
  const double g = spec.system.gravity, height = out.box[2];
  for (std::size_t a = 0; a < spec.system.species.size() && g > 0.0; ++a) {
    const double T = last.temperature[a], m = spec.system.species[a].mass;
    if (T > 0.0 && m * g * height / T > 0.2)
      return "under gravity the density falls with height (m g L_z / T = " + num(m * g * height / T, "%.3g") +
             " for species " + spec.system.species[a].name + ", over 0.2)";
  }
  const HeightProfiles& p = out.profiles;
  const std::size_t S = spec.system.species.size(), B = p.z.size();
  if (p.samples == 0 || B == 0 || S == 0 || p.density.size() != B * S) return "";
  double densest = 0.0;
  for (std::size_t b = 0; b < B; ++b) {
    double n = 0.0;
    for (std::size_t a = 0; a < S; ++a) n += p.density[b * S + a];
    densest = std::max(densest, n);
  }
  const double mean = spec.system.number_density;
  if (mean > 0.0 && densest > 1.2 * mean)
    return "the height profile's densest bin holds " + num(densest / mean, "%.3g") +
           " times the mean density (over 1.2)";
  return "";
}

// The measured cooling rate beside Enskog's, with the reason when Enskog's
// does not apply to the run.
void print_cooling(const io::RunOutput& out, const Sample& last) {
  std::printf("  cooling     measured zeta = %.4g, Enskog zeta = %.4g (last sample)\n", last.cooling_rate,
              last.enskog_cooling_rate);
  const std::string caveat = enskog_caveat(out, last);
  if (!caveat.empty())
    std::printf("              Enskog's zeta is that of a homogeneous gas at the mean density and does not apply: "
                "%s\n", caveat.c_str());
}

void print_profile(const HeightProfiles& p, int bins) {
  if (p.samples > 0 && !std::isfinite(p.fit_lambda)) {
    std::printf("  profile     no fit of T(z) (it needs 3 or more height bins with particles; profiles.bins = %d)\n",
                bins);
  } else if (p.samples > 0) {
    const double lambda = p.fit_lambda;  // negative when T grows with height
    std::printf("  profile     T(z) = %.4g exp(%c%.4g z), lambda = %.4g +- %.2g (%llu samples; error from %zu time blocks)\n",
                p.fit_t0, lambda < 0.0 ? '+' : '-', std::abs(lambda), lambda, p.fit_lambda_stderr,
                (unsigned long long)p.samples, p.fit_lambda_blocks);
  }
}

// A(tau_w, tau_w + lag) per species at the sampled lags nearest to 1, 5 and
// 20 (never 0, where A = 1), each labelled with its own value: with
// sample_interval = 3 they are 3 and 6.
void print_vacf(const VacfResult& v, double sample_interval) {
  for (std::size_t w = 0; w < v.waiting_times.size(); ++w) {
    std::printf("  VACF tw=%-5g", v.waiting_times[w]);
    int shown = 0;
    std::size_t previous = 0;
    for (double lag : {1.0, 5.0, 20.0}) {
      const auto k = static_cast<std::size_t>(std::max(1L, std::lround(lag / sample_interval)));
      if (k >= v.lag.size() || k == previous) continue;
      previous = k;
      bool inside = false;  // NaN for every species: tau_w + lag lies beyond the run
      for (std::size_t a = 0; a < v.species; ++a) inside = inside || std::isfinite(v.at(v.normalized, w, k, a));
      if (!inside) continue;
      std::printf("  A(+%g) =", v.lag[k]);
      for (std::size_t a = 0; a < v.species; ++a) std::printf(" %.3f", v.at(v.normalized, w, k, a));
      ++shown;
    }
    if (shown == 0) std::printf("  (no lag near 1, 5 or 20 left before the end of the run)");
    std::printf("\n");
  }
}

}  // namespace

double theory_sonine_a2(const Spec& spec) {
  const SystemSpec& sys = spec.system;
  if (sys.boundary != Boundary::periodic || is_rough(sys) || sys.restitution.empty()) return NAN;
  const double e = sys.restitution.front();
  for (double x : sys.restitution)
    if (x != e) return NAN;
  if (e == 1.0) return 0.0;
  if (sys.species.size() != 1 || sys.restitution_model != RestitutionModel::constant) return NAN;
  return theory::sonine_a2(e);
}

void print_run_summary(const io::RunOutput& out, const std::string& path) {
  const Spec& spec = out.spec;
  const Counters& c = out.counters;
  const auto& samples = out.samples;
  std::printf("granmix run: %zu particles, %zu species, %s box %.2f x %.2f x %.2f, n = %g\n", spec.system.particles,
              spec.system.species.size(), spec.system.boundary == Boundary::vibrated ? "vibrated" : "periodic",
              out.box[0], out.box[1], out.box[2], spec.system.number_density);
  std::printf("  time        relaxation %g + inelastic %g, wall %.1f s, %.3g collisions/s\n", spec.run.relax_time,
              spec.run.time, out.wall_seconds, out.collisions_per_second);
  std::printf("  events      %llu (collisions %llu, cell crossings %llu, plate %llu, lid %llu, stale %llu)\n",
              (unsigned long long)c.events, (unsigned long long)c.pair_collisions,
              (unsigned long long)c.cell_crossings, (unsigned long long)c.plate_contacts,
              (unsigned long long)c.lid_contacts, (unsigned long long)c.stale_events);
  std::printf("  TC model    %llu collisions made elastic, %llu of them at the walls (tc = %g)\n",
              (unsigned long long)c.tc_activations, (unsigned long long)c.tc_wall_activations, spec.system.tc);
  if (c.rides > 0)
    std::printf("  riding      %llu rides on the plate (a grain that came to rest on it; one grain may ride "
                "many times), %llu ended in a takeoff\n",
                (unsigned long long)c.rides, (unsigned long long)c.takeoffs);
  if (samples.empty()) return;
  // run.time need not be a multiple of sample_interval: then the last sample,
  // which the lines below quote as tau_end, comes before the run's end (the
  // counts on the events line are the end's).
  const Sample& last = samples.back();
  if (std::abs(last.tau - spec.run.time) > 1e-9 * std::max(1.0, spec.run.time))
    std::printf("  samples     the last at tau = %g, before the end (run.time = %g, sample_interval = %g): it is the "
                "tau_end below\n",
                last.tau, spec.run.time, spec.run.sample_interval);
  print_energy(samples);
  print_species(spec, samples);
  print_rotation(spec, samples);
  print_distributions(spec, samples);
  print_diffusion(spec, samples);
  print_cooling(out, last);
  print_heights(spec, samples);
  print_profile(out.profiles, spec.run.profile_bins);
  print_vacf(out.vacf, spec.run.sample_interval);
  std::printf("  output      %s\n", path.c_str());
}

}  // namespace granmix::cli
