// `granmix figures`: the paper's figures (and the ones it lacks) from runs
// or a campaign's ensemble, as PNG and as vector PDF and SVG, drawn headless
// with the charts of the live viewer.
//
//   fig1_energy_semilog   E(tau)/E(0), semi-log, one curve per e (paper Fig. 1)
//   fig2_energy_loglog    the same on log-log axes (paper Fig. 2)
//   fig3_vacf             A(tau_w, tau) for each waiting time, a panel per e
//                         and species, e < 0.875 (paper Fig. 3: e = 0.80, 0.85)
//   fig4_vacf             the same for e >= 0.875 (paper Fig. 4: 0.90, 0.95)
//   fig5_temperature_ratio  T_A/T_B against tau, and its late-time mean against e
//                         beside the Garzo-Dufty HCS prediction
//   fig6_height_profiles  T(z) with the fit T0 exp(-lambda z), and n(z)
//   fig7_segregation      under gravity: each species' mean height above the
//                         plate (shaded over its spread) and the first two
//                         species' ratio against tau
//   fig8_rotation         rough spheres: T_rot/T_tr per species against tau,
//                         and its late-time mean against e beside the
//                         Maxwellian HCS theory (Luding et al. 1998)
//   fig9_velocity_distribution  each species' velocity-component density late
//                         in the run against the Maxwellian (log scale), and
//                         the Sonine a2 against tau with its theory value
// A figure with no data (fig3 when every e is >= 0.875, ...) is not written.
// With one input point the energy and profile figures also show each species.
// Ensemble inputs get shaded bands (lines) or error bars (points) of one
// standard error over the replicas.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>

#include "charts.hpp"
#include "commands.hpp"
#include "figure_input.hpp"
#include "figure_table.hpp"
#include "granmix/rough_theory.hpp"
#include "granmix/theory.hpp"
#include "io/atomic_file.hpp"
#include "offscreen_window.hpp"
#include "plot.hpp"
#include "render_common.hpp"
#include "run_summary.hpp"
#include "rich_text.hpp"
#include "style.hpp"
#include "viewer_io/png_file.hpp"

namespace granmix::cli {
namespace fs = std::filesystem;
using viewer::Curve;
using viewer::Figure;
using viewer::LegendCorner;
using viewer::LineStyle;
using viewer::Panel;
namespace rich = viewer::rich;

namespace {

std::size_t first_inelastic(const FigurePoint& p) {
  for (std::size_t i = 0; i < p.time.size(); ++i)
    if (p.time[i] >= 0.0) return i;
  return 0;
}

double end_time(const std::vector<FigurePoint>& points) {
  double t = 0.0;
  for (const FigurePoint& p : points)
    if (!p.time.empty()) t = std::max(t, p.time.back());
  return t;
}

// A panel of a quantity against tau, over the runs' whole inelastic phase.
Panel time_panel(std::string title, std::string y_label, const std::vector<FigurePoint>& points) {
  Panel panel;
  panel.title = std::move(title);
  panel.x_label = "tau";
  panel.y_label = std::move(y_label);
  panel.x_min = 0.0;
  panel.x_max = end_time(points);
  return panel;
}

std::string species_label(const FigurePoint& p, std::size_t a) {
  std::string s = "species " + rich::escape(a < p.species.size() ? p.species[a] : std::to_string(a));
  if (a < p.masses.size()) s += " (m = " + num(p.masses[a]) + ")";
  return s;
}

// ---- Figs. 1 and 2: E(tau)/E(0) --------------------------------------------

Panel energy_panel(const std::vector<FigurePoint>& points, bool loglog) {
  Panel panel;
  panel.x_label = "tau";
  panel.y_label = "E(tau) / E(0)";
  panel.log_y = true;
  panel.log_x = loglog;
  panel.legend = LegendCorner::top_right;  // both decay from 1 at the left: the top right is free (a bottom-left legend covered the axes)
  const bool one = points.size() == 1;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const FigurePoint& p = points[i];
    if (p.time.empty()) continue;
    const std::size_t i0 = first_inelastic(p), S = p.species_count();
    const double e0 = p.kinetic_energy_total[i0];
    Curve total{one ? "total, " + p.label : p.label, {}, {}, {}, one ? viewer::style::kBlack : viewer::style::series(i)};
    for (std::size_t k = i0; k < p.time.size(); ++k) {
      total.x.push_back(p.time[k]);
      total.y.push_back(p.kinetic_energy_total[k] / e0);
      if (!p.kinetic_energy_total_err.empty()) total.error.push_back(p.kinetic_energy_total_err[k] / e0);
    }
    panel.curves.push_back(std::move(total));
    if (one && S > 1) {
      for (std::size_t a = 0; a < S; ++a) {
        const double ea0 = p.kinetic_energy[i0 * S + a];
        if (!(ea0 > 0.0)) continue;
        // Each species against its own start, which the legend says (the
        // axis names the total's ratio).
        const std::string name = rich::escape(p.species[a]);
        Curve c{"E_{" + name + "} / E_{" + name + "}(0)", {}, {}, {}, viewer::style::species(a),
                LineStyle::dashed};
        for (std::size_t k = i0; k < p.time.size(); ++k) {
          c.x.push_back(p.time[k]);
          c.y.push_back(p.kinetic_energy[k * S + a] / ea0);
          if (!p.kinetic_energy_err.empty()) c.error.push_back(p.kinetic_energy_err[k * S + a] / ea0);
        }
        panel.curves.push_back(std::move(c));
      }
    }
  }
  return panel;
}

// ---- Figs. 3 and 4: the VACF -------------------------------------------------

Panel vacf_panel(const FigurePoint& p, std::size_t a, double x_max) {
  Panel panel;
  panel.title = p.label + ", " + species_label(p, a);
  panel.x_label = "tau";
  panel.y_label = "A(tau_w, tau)";
  panel.x_min = 0.0;
  panel.x_max = x_max;
  const VacfResult& v = p.vacf;
  double y_lo = 0.0;
  for (std::size_t w = 0; w < v.waiting_times.size(); ++w) {
    Curve c{"tau_w = " + num(v.waiting_times[w], "%g"), {}, {}, {}, viewer::style::series(w)};
    for (std::size_t k = 0; k < v.lag.size(); ++k) {
      const double y = v.at(v.normalized, w, k, a);
      if (!std::isfinite(y)) continue;
      c.x.push_back(v.waiting_times[w] + v.lag[k]);
      c.y.push_back(y);
      y_lo = std::min(y_lo, y);
      if (!p.vacf_normalized_err.empty()) c.error.push_back(v.at(p.vacf_normalized_err, w, k, a));
    }
    // A waiting time at the run's end has lag 0 alone: no curve, no legend entry
    if (c.x.size() > 1) panel.curves.push_back(std::move(c));
  }
  panel.y_min = std::min(-0.1, std::floor(y_lo * 10.0) / 10.0);
  panel.y_max = 1.05;
  return panel;
}

// ---- Fig. 5: non-equipartition ---------------------------------------------

struct MeanError {
  double mean = NAN, error = NAN;
};

// Mean of a series (column `j` of `width` per sample: T_A/T_B, a species'
// T_rot/T_tr, a height ratio) over the second half of the inelastic phase.
// Its error: the standard error from 10 time blocks (the samples are
// correlated in time) or, for an ensemble, the mean over the window of the
// replicas' standard error at each time when that is larger. The latter
// bounds the replicas' standard error of the time mean from above (the
// spread of a mean is at most the mean of the spreads), so the bar is never
// smaller than the scatter between runs.
MeanError late_time_mean(const std::vector<double>& time, const std::vector<double>& value,
                         const std::vector<double>& error, std::size_t width = 1, std::size_t j = 0) {
  if (time.empty() || value.size() < time.size() * width) return {};
  const double t_end = time.back();
  std::vector<double> v;
  double replica_error_sum = 0.0;
  std::size_t replica_errors = 0;
  for (std::size_t k = 0; k < time.size(); ++k) {
    const double x = value[k * width + j];
    if (time[k] < 0.5 * t_end || !std::isfinite(x)) continue;
    v.push_back(x);
    if (k * width + j < error.size() && std::isfinite(error[k * width + j])) {
      replica_error_sum += error[k * width + j];
      ++replica_errors;
    }
  }
  if (v.empty()) return {};
  MeanError r;
  r.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  const bool replicas = replica_errors > 0;
  if (replicas) r.error = replica_error_sum / static_cast<double>(replica_errors);  // their mean
  const std::size_t blocks = std::min<std::size_t>(10, v.size());
  if (blocks < 2) return r;
  std::vector<double> means(blocks, 0.0);
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t lo = b * v.size() / blocks, hi = (b + 1) * v.size() / blocks;
    for (std::size_t k = lo; k < hi; ++k) means[b] += v[k];
    means[b] /= static_cast<double>(hi - lo);
  }
  double ss = 0.0;
  for (double m : means) ss += (m - r.mean) * (m - r.mean);
  const double block_error = std::sqrt(ss / static_cast<double>(blocks - 1) / static_cast<double>(blocks));
  r.error = replicas ? std::max(block_error, r.error) : block_error;
  return r;
}

MeanError late_time_ratio(const FigurePoint& p) {
  return late_time_mean(p.time, p.temperature_ratio, p.temperature_ratio_err);
}

// T_A/T_B needs two species.
bool is_mixture(const FigurePoint& p) { return p.species_count() >= 2; }

// fig5(b)'s points: the mixtures' late-time means (those defined), computed
// once for the panel and for the lines the summary quotes.
struct LatePoint {
  const FigurePoint* point;
  MeanError ratio;
};
std::vector<LatePoint> late_points(const std::vector<FigurePoint>& points) {
  std::vector<LatePoint> out;
  for (const FigurePoint& p : points) {
    if (!is_mixture(p)) continue;
    const MeanError r = late_time_ratio(p);
    if (std::isfinite(r.mean)) out.push_back({&p, r});
  }
  return out;
}

bool uniform_restitution(const Spec& spec) {
  const auto& e = spec.system.restitution;
  return std::all_of(e.begin(), e.end(), [&](double x) { return std::abs(x - e.front()) < 1e-12; });
}

// Garzo-Dufty's HCS temperature ratio of the first two species of `spec`'s
// mixture with the given restitution (the theory is that of a binary mixture).
double hcs_ratio(const Spec& spec, double e_aa, double e_bb, double e_ab) {
  const SystemSpec& sys = spec.system;
  if (sys.species.size() != 2)
    throw std::invalid_argument("the theory is for two species; " + rich::plain(restitution_label(spec)) + " has " +
                                std::to_string(sys.species.size()));
  const auto mix = theory::binary_mixture(sys.number_density, sys.species[0].fraction, sys.species[0].diameter,
                                          sys.species[1].diameter, sys.species[0].mass, sys.species[1].mass, e_aa,
                                          e_bb, e_ab);
  return theory::hcs_temperature_ratio(mix);
}

// The distinct systems of the theory (FigurePoint::theory_key) among fig5(b)'s points, in order.
std::vector<std::string> theory_systems(const std::vector<LatePoint>& late) {
  std::vector<std::string> keys;
  for (const LatePoint& l : late)
    if (std::find(keys.begin(), keys.end(), l.point->theory_key) == keys.end()) keys.push_back(l.point->theory_key);
  return keys;
}

// Runs of one species have no T_A/T_B and are skipped; each curve keeps the
// colour its run has in the other figures (its index in `points`). At least
// one point must be a mixture.
std::vector<Panel> temperature_ratio_panels(const std::vector<FigurePoint>& points,
                                            const std::vector<LatePoint>& late, std::string* note) {
  const FigurePoint& p0 = *std::find_if(points.begin(), points.end(), is_mixture);
  const std::string ylab = "T_{" + rich::escape(p0.species[0]) + "} / T_{" + rich::escape(p0.species[1]) + "}";
  Panel in_time = time_panel("(a) in time", ylab, points);
  in_time.legend = std::count_if(points.begin(), points.end(), is_mixture) > 1 ? LegendCorner::bottom_right
                                                                              : LegendCorner::none;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const FigurePoint& p = points[i];
    if (!is_mixture(p)) continue;
    Curve c{p.label, {}, {}, {}, viewer::style::series(i)};
    for (std::size_t k = first_inelastic(p); k < p.time.size(); ++k) {
      c.x.push_back(p.time[k]);
      c.y.push_back(p.temperature_ratio[k]);
      if (!p.temperature_ratio_err.empty()) c.error.push_back(p.temperature_ratio_err[k]);
    }
    in_time.curves.push_back(std::move(c));
  }

  Panel against_e;
  against_e.title = "(b) late-time mean against e";
  against_e.x_label = "coefficient of restitution e";
  against_e.y_label = ylab;
  against_e.legend = LegendCorner::top_right;
  const std::vector<std::string> systems = theory_systems(late);
  const bool several = systems.size() > 1;
  double e_min = 1.0;
  for (const auto& [p, r] : late) e_min = std::min(e_min, p->e);
  const double lo = std::clamp(std::min(0.7, e_min - 0.05), 0.3, 0.95);
  against_e.x_min = lo;
  against_e.x_max = 1.0;
  std::vector<Curve> theory, simulated, matrices;
  for (std::size_t g = 0; g < systems.size(); ++g) {
    const auto members = [&](bool uniform) {
      std::vector<LatePoint> out;
      for (const LatePoint& l : late)
        if (l.point->theory_key == systems[g] && uniform_restitution(l.point->spec) == uniform) out.push_back(l);
      return out;
    };
    const FigurePoint& first = *std::find_if(late.begin(), late.end(), [&](const LatePoint& l) {
                                  return l.point->theory_key == systems[g];
                                })->point;
    const std::string which = several ? ", " + first.system : "";
    // Garzo & Dufty (1999): the homogeneous cooling state of the same mixture
    // (composition, masses, sizes, mean density), one curve per such system
    // with e_ij = e for every pair.
    Curve gd{"Garz\xc3\xb3-Dufty HCS (Enskog)" + which, {}, {}, {},
             several ? viewer::style::series(g) : viewer::style::series(1)};
    try {
      for (int k = 0; k <= 80; ++k) {
        const double e = lo + (1.0 - lo) * k / 80.0;
        gd.x.push_back(e);
        gd.y.push_back(hcs_ratio(first.spec, e, e, e));
      }
      theory.push_back(std::move(gd));
    } catch (const std::exception& ex) {
      *note = std::string("fig5: no Garzo-Dufty curve (") + ex.what() + ")";
    }
    // The runs of uniform restitution, a marker set per system (the inputs
    // may also differ in what the theory leaves out: N, gravity, the plate).
    std::vector<std::string> setups;
    for (const auto& [p, r] : members(true))
      if (std::find(setups.begin(), setups.end(), p->system) == setups.end()) setups.push_back(p->system);
    for (const std::string& setup : setups) {
      const std::size_t colour = simulated.size();
      Curve sim{"simulation, tau > tau_{end} / 2" + (setup.empty() ? "" : ", " + setup), {}, {}, {},
                colour == 0 ? viewer::style::kBlack : viewer::style::series(colour + 1)};
      sim.markers = true;
      for (const auto& [p, r] : members(true)) {
        if (p->system != setup) continue;
        sim.x.push_back(p->e);
        sim.y.push_back(r.mean);
        sim.error.push_back(std::isfinite(r.error) ? r.error : 0.0);
      }
      simulated.push_back(std::move(sim));
    }
    // A run whose pairs differ is named by its matrix and drawn at e_AA, which
    // the legend says, beside the theory's value for that very matrix.
    for (const auto& [p, r] : members(false)) {
      const std::string aa = "e_{" + rich::escape(p->species[0]) + rich::escape(p->species[0]) + "}";
      Curve m{restitution_label(p->spec) + (p->system.empty() ? "" : ", " + p->system) + ", at e = " + aa, {p->e}, {r.mean},
              {std::isfinite(r.error) ? r.error : 0.0}, viewer::style::series(4 + matrices.size() / 2)};
      m.markers = true;
      matrices.push_back(std::move(m));
      const auto& e = p->spec.system.restitution;
      const std::size_t S = p->spec.system.species.size();
      try {
        Curve t{"Garz\xc3\xb3-Dufty HCS for that matrix", {p->e}, {hcs_ratio(p->spec, e[0], e[S + 1], e[1])}, {},
                matrices.back().color};
        t.markers = true;
        t.width = 0.55;
        matrices.push_back(std::move(t));
      } catch (const std::exception&) {
      }
    }
  }
  for (auto* group : {&theory, &simulated, &matrices})
    for (Curve& c : *group) against_e.curves.push_back(std::move(c));
  return {in_time, against_e};
}

// ---- Fig. 6: height profiles ---------------------------------------------------

std::vector<Panel> profile_panels(const std::vector<FigurePoint>& points) {
  const std::string z = "z / sigma";
  Panel temp;
  temp.title = "(a) granular temperature";
  temp.x_label = z;
  temp.y_label = "T(z)";
  temp.log_y = true;
  Panel dens;
  dens.title = "(b) number density";
  dens.x_label = z;
  dens.y_label = "n(z) sigma^3";
  dens.legend = LegendCorner::top_left;
  const bool one = points.size() == 1;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const FigurePoint& p = points[i];
    const HeightProfiles& h = p.profiles;
    const std::size_t B = h.z.size(), S = p.species_count();
    if (B == 0 || h.temperature_total.size() != B) continue;
    const auto color = one ? viewer::style::kBlack : viewer::style::series(i);
    Curve t{one ? "mixture" : p.label, h.z, h.temperature_total, {}, color};
    if (p.temperature_total_err.size() == B) t.error = p.temperature_total_err;
    temp.curves.push_back(std::move(t));
    if (h.fit_t0 > 0.0) {
      Curve fit{one ? "T_0 exp(-lambda z), lambda = " + num(h.fit_lambda, "%.3g") : "",
                {}, {}, {}, color, LineStyle::dashed};
      // Over the heights the fitted data cover only (with gravity the top
      // bins are empty, and the fit would run on down by decades).
      for (std::size_t k = 0; k < B; ++k) {
        if (!(std::isfinite(h.temperature_total[k]) && h.temperature_total[k] > 0.0)) continue;
        fit.x.push_back(h.z[k]);
        fit.y.push_back(h.fit_t0 * std::exp(-h.fit_lambda * h.z[k]));
      }
      fit.width = 0.8;
      fit.data_name = "fit T_0 exp(-lambda z) to " + p.label + ", lambda = " + num(h.fit_lambda, "%.4g");
      temp.curves.push_back(std::move(fit));
    }
    Curve n{one ? "mixture" : p.label, {}, {}, {}, color};
    std::vector<double> nerr;
    for (std::size_t k = 0; k < B; ++k) {
      double sum = 0.0, var = 0.0;
      for (std::size_t a = 0; a < S && k * S + a < h.density.size(); ++a) {
        sum += h.density[k * S + a];
        if (p.density_err.size() == B * S) var += p.density_err[k * S + a] * p.density_err[k * S + a];
      }
      n.x.push_back(h.z[k]);
      n.y.push_back(sum);
      nerr.push_back(std::sqrt(var));
    }
    if (p.density_err.size() == B * S) n.error = nerr;
    dens.curves.push_back(std::move(n));
    if (one && S > 1) {
      for (std::size_t a = 0; a < S; ++a) {
        const std::string name = rich::escape(p.species[a]);
        Curve ta{"T_{" + name + "}", {}, {}, {}, viewer::style::species(a)};
        Curve na{"n_{" + name + "}", {}, {}, {}, viewer::style::species(a)};
        for (std::size_t k = 0; k < B; ++k) {
          ta.x.push_back(h.z[k]);
          ta.y.push_back(h.temperature[k * S + a]);
          na.x.push_back(h.z[k]);
          na.y.push_back(h.density[k * S + a]);
        }
        temp.curves.push_back(std::move(ta));
        dens.curves.push_back(std::move(na));
      }
    }
  }
  return {temp, dens};
}

// ---- Fig. 7: segregation under gravity ----------------------------------------

// A vibrated box under gravity whose file has the species' heights.
bool has_segregation(const FigurePoint& p) { return p.has_heights() && p.spec.system.gravity != 0.0; }

LineStyle species_line(std::size_t a) {
  constexpr LineStyle kStyles[] = {LineStyle::solid, LineStyle::dashed, LineStyle::dotted};
  return kStyles[a % 3];
}

// (a) each species' mean height h = <z - z_b> above the plate against tau, shaded over
// one spread (standard deviation of the heights; for an ensemble the
// replicas' mean spread); (b) the first two species' ratio, with the
// replicas' standard error for an ensemble. One point: a colour per
// species; several: a colour per point and a line style per species.
std::vector<Panel> segregation_panels(const std::vector<FigurePoint>& points) {
  Panel heights = time_panel("(a) mean height h above the plate", "h / sigma", points);
  heights.error_name = "spread";
  heights.y_min = 0.0;
  heights.note = "shaded: one spread (standard deviation) of the heights";
  Panel ratio;
  ratio.title = "(b) ratio of the mean heights";
  ratio.x_label = "tau";
  ratio.x_min = 0.0;
  ratio.x_max = heights.x_max;
  const std::size_t shown = static_cast<std::size_t>(std::count_if(points.begin(), points.end(), has_segregation));
  const bool one = shown == 1;
  ratio.legend = LegendCorner::bottom_right;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const FigurePoint& p = points[i];
    if (!has_segregation(p)) continue;
    const std::size_t i0 = first_inelastic(p), S = p.species_count();
    for (std::size_t a = 0; a < S; ++a) {
      const std::string name = rich::escape(p.species[a]);
      Curve c{one ? "h_{" + name + "}" : p.label + ", " + name, {}, {}, {},
              one ? viewer::style::species(a) : viewer::style::series(i), one ? LineStyle::solid : species_line(a)};
      for (std::size_t k = i0; k < p.time.size(); ++k) {
        c.x.push_back(p.time[k]);
        c.y.push_back(p.mean_height[k * S + a]);
        if (!p.height_spread.empty()) c.error.push_back(p.height_spread[k * S + a]);
      }
      heights.curves.push_back(std::move(c));
    }
    if (S < 2 || p.height_ratio.empty()) continue;
    if (ratio.y_label.empty())
      ratio.y_label = "h_{" + rich::escape(p.species[0]) + "} / h_{" + rich::escape(p.species[1]) + "}";
    Curve c{p.label, {}, {}, {}, one ? viewer::style::kBlack : viewer::style::series(i)};
    for (std::size_t k = i0; k < p.time.size(); ++k) {
      c.x.push_back(p.time[k]);
      c.y.push_back(p.height_ratio[k]);
      if (!p.height_ratio_err.empty()) c.error.push_back(p.height_ratio_err[k]);
    }
    ratio.curves.push_back(std::move(c));
    // Its mean over the second half (the summary's fig7(b) line).
    const MeanError late = late_time_mean(p.time, p.height_ratio, p.height_ratio_err);
    if (std::isfinite(late.mean)) {
      Curve m{one ? "mean over tau > tau_{end} / 2: " + num(late.mean, "%.3f") : "", {0.5 * p.time.back(), p.time.back()},
              {late.mean, late.mean}, {}, one ? viewer::style::series(1) : ratio.curves.back().color,
              one ? LineStyle::solid : LineStyle::dotted};
      m.width = 1.5;
      m.data_name = "mean of " + p.label + " over tau > tau_end / 2";
      ratio.curves.push_back(std::move(m));
    }
  }
  if (ratio.curves.empty()) return {heights};
  return {heights, ratio};
}

// fig7(b)'s late-time means, to quote:
// "h_L/h_S at e = 0.90: 0.6012 +- 0.004 (mean over tau >= 500)".
std::vector<std::string> late_height_ratio_lines(const std::vector<FigurePoint>& points) {
  std::vector<std::string> lines;
  for (const FigurePoint& p : points) {
    if (!has_segregation(p) || p.species_count() < 2) continue;
    const MeanError r = late_time_mean(p.time, p.height_ratio, p.height_ratio_err);
    if (!std::isfinite(r.mean)) continue;
    lines.push_back("h_" + p.species[0] + "/h_" + p.species[1] + " at " + rich::plain(p.label) + ": " +
                    num(r.mean, "%.4g") + " +- " + num(r.error, "%.4g") + " (mean over tau >= " +
                    num(0.5 * p.time.back(), "%.6g") + ")");
  }
  return lines;
}

// ---- Fig. 8: rotation of rough spheres -------------------------------------------

// The Maxwellian T_rot,a / T_a of the homogeneous cooling state of the
// system of `spec` with e_ij = e for every pair (the spec's tangential
// restitution and moments of inertia): Luding, Huthmann, McNamara &
// Zippelius, PRE 58, 3416 (1998) for one species (its closed form), the
// same rates' HCS for a mixture (rough_theory.hpp). Throws where the theory
// has no HCS (viscoelastic restitution, smooth pairs).
std::vector<double> rough_hcs_ratios(const Spec& spec, double e) {
  const SystemSpec& sys = spec.system;
  if (sys.restitution_model != RestitutionModel::constant)
    throw std::invalid_argument("the theory's cooling state is for a constant restitution");
  const std::size_t S = sys.species.size();
  const std::vector<double> beta = tangential_matrix(sys);
  if (S == 1) return {theory::rough_hcs_rotation_ratio(e, beta[0], sys.species[0].inertia)};
  theory::Mixture mix;
  theory::Contacts contacts;
  for (const SpeciesSpec& a : sys.species) {
    mix.number_density.push_back(sys.number_density * a.fraction);
    mix.diameter.push_back(a.diameter);
    mix.mass.push_back(a.mass);
    contacts.inertia.push_back(a.inertia);
  }
  mix.restitution.assign(S * S, e);
  contacts.tangential_restitution = beta;
  const theory::HcsTemperatures t = theory::rough_hcs_temperatures(mix, contacts);
  std::vector<double> r(S);
  for (std::size_t a = 0; a < S; ++a) r[a] = t.rotational[a] / t.translational[a];
  return r;
}

// What the theory of fig8(b) depends on beyond e: the system's theory key,
// the tangential restitution and the moments of inertia.
std::string rotation_key(const FigurePoint& p) {
  std::string key = p.theory_key + "beta=";
  for (double b : tangential_matrix(p.spec.system)) key += num(b) + ",";
  for (const SpeciesSpec& a : p.spec.system.species) key += "q=" + num(a.inertia) + ",";
  return key;
}

// "beta = 1" (every pair alike) or the matrix "beta_AA = 1, beta_AB = 0.5, ...".
std::string tangential_label(const Spec& spec) {
  const std::vector<double> beta = tangential_matrix(spec.system);
  const std::size_t S = spec.system.species.size();
  if (std::all_of(beta.begin(), beta.end(), [&](double b) { return b == beta.front(); }))
    return "beta = " + num(beta.front());
  std::string out;
  for (std::size_t a = 0; a < S; ++a)
    for (std::size_t b = a; b < S; ++b)
      out += (out.empty() ? "" : ", ") + std::string("beta_{") + rich::escape(spec.system.species[a].name) +
             rich::escape(spec.system.species[b].name) + "} = " + num(beta[a * S + b]);
  return out;
}

// (a) T_rot,a / T_a of each species against tau; (b) its mean over the
// second half against e, a marker set per system and species, beside the
// Maxwellian HCS theory with e_ij = e. One point: a colour per species;
// several: a colour per point and a line style per species in (a).
std::vector<Panel> rotation_panels(const std::vector<FigurePoint>& points, std::string* note) {
  Panel in_time = time_panel("(a) in time", "T_{rot} / T_{tr}", points);
  Panel against_e;
  against_e.title = "(b) late-time mean against e";
  against_e.x_label = "coefficient of restitution e";
  against_e.y_label = "T_{rot} / T_{tr}";
  const std::size_t shown = static_cast<std::size_t>(std::count_if(points.begin(), points.end(),
                                                                    [](const FigurePoint& p) { return p.rotating(); }));
  const bool one = shown == 1;
  std::vector<std::string> keys;  // the distinct systems of the theory, in order
  double e_min = 1.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const FigurePoint& p = points[i];
    if (!p.rotating()) continue;
    e_min = std::min(e_min, p.e);
    if (std::find(keys.begin(), keys.end(), rotation_key(p)) == keys.end()) keys.push_back(rotation_key(p));
    const std::size_t i0 = first_inelastic(p), S = p.species_count();
    for (std::size_t a = 0; a < S; ++a) {
      const std::string name = rich::escape(p.species[a]);
      Curve c{one ? (S > 1 ? "species " + name : p.label) : p.label + (S > 1 ? ", " + name : ""), {}, {}, {},
              one ? (S > 1 ? viewer::style::species(a) : viewer::style::kBlack) : viewer::style::series(i),
              one ? LineStyle::solid : species_line(a)};
      for (std::size_t k = i0; k < p.time.size(); ++k) {
        c.x.push_back(p.time[k]);
        c.y.push_back(p.rotation_ratio[k * S + a]);
        if (!p.rotation_ratio_err.empty()) c.error.push_back(p.rotation_ratio_err[k * S + a]);
      }
      in_time.curves.push_back(std::move(c));
    }
  }
  const double lo = std::clamp(std::min(0.7, e_min - 0.05), 0.3, 0.95);
  against_e.x_min = lo;
  against_e.x_max = 1.0;
  std::vector<Curve> theory, simulated;
  for (std::size_t g = 0; g < keys.size(); ++g) {
    const FigurePoint& first = *std::find_if(points.begin(), points.end(), [&](const FigurePoint& p) {
      return p.rotating() && rotation_key(p) == keys[g];
    });
    const std::size_t S = first.species_count();
    // The legend names beta, and what else sets the system apart.
    const std::string which = first.system.find("beta = ") != std::string::npos
                                  ? first.system
                                  : tangential_label(first.spec) + (first.system.empty() ? "" : ", " + first.system);
    const auto colour = [&](std::size_t a) { return viewer::style::series(g * S + a); };
    try {
      std::vector<Curve> curves;
      for (std::size_t a = 0; a < S; ++a)
        curves.push_back(Curve{"Maxwellian HCS (Luding et al.), " + which +
                                   (S > 1 ? ", " + rich::escape(first.species[a]) : ""),
                               {}, {}, {}, colour(a)});
      const int steps = S == 1 ? 80 : 40;
      for (int k = 0; k <= steps; ++k) {
        const double e = lo + (1.0 - lo) * k / steps;
        const std::vector<double> r = rough_hcs_ratios(first.spec, e);
        for (std::size_t a = 0; a < S; ++a) {
          curves[a].x.push_back(e);
          curves[a].y.push_back(r[a]);
        }
      }
      for (Curve& c : curves) theory.push_back(std::move(c));
    } catch (const std::exception& ex) {
      *note = "fig8: no theory curve for " + rich::plain(which) + " (" + ex.what() + ")";
    }
    for (std::size_t a = 0; a < S; ++a) {
      Curve sim{"simulation, tau > tau_{end} / 2, " + which + (S > 1 ? ", " + rich::escape(first.species[a]) : ""),
                {}, {}, {}, colour(a)};
      sim.markers = true;
      for (const FigurePoint& p : points) {
        if (!p.rotating() || rotation_key(p) != keys[g]) continue;
        const MeanError r = late_time_mean(p.time, p.rotation_ratio, p.rotation_ratio_err, S, a);
        if (!std::isfinite(r.mean)) continue;
        sim.x.push_back(p.e);
        sim.y.push_back(r.mean);
        sim.error.push_back(std::isfinite(r.error) ? r.error : 0.0);
      }
      if (!sim.x.empty()) simulated.push_back(std::move(sim));
    }
  }
  for (auto* group : {&theory, &simulated})
    for (Curve& c : *group) against_e.curves.push_back(std::move(c));
  return {in_time, against_e};
}

// ---- fig9: the velocity distribution --------------------------------------------

// The first sample of the last tenth of the inelastic phase (the last one
// at least).
std::size_t late_window_start(const FigurePoint& p) {
  std::size_t k = p.time.size() - 1;
  while (k > first_inelastic(p) && p.time[k - 1] >= 0.9 * p.time.back()) --k;
  return k;
}

// (a) Each species' density of a velocity component c_x = v_x / sqrt(2 T_a /
// m_a) (the three pooled), averaged over the samples of the last tenth of the
// run, on a log scale against the Maxwellian exp(-c_x^2) / sqrt(pi): a
// cooling granular gas's overpopulated tails lie above it. Empty bins are
// left out (log scale). (b) The Sonine a2 in time, with kinetic theory's value
// where it applies (theory_sonine_a2: the elastic gas's 0, the one-species
// cooling state's van Noije & Ernst a2).
std::vector<Panel> distribution_panels(const std::vector<FigurePoint>& points) {
  namespace vb = velocity_bins;
  Panel dist;
  dist.title = "(a) velocity component, last tenth of the run";
  dist.x_label = "c_{x}";
  dist.y_label = "f(c_{x})";
  dist.log_y = true;
  dist.x_min = -vb::kComponentMax;
  dist.x_max = vb::kComponentMax;
  dist.legend = LegendCorner::top_right;
  dist.note = "c_{x} = v_{x} / (2 T_{a} / m_{a})^{1/2}; dashed: the Maxwellian";
  Panel a2 = time_panel("(b) Sonine coefficient a_{2} in time", "a_{2}", points);
  a2.legend = LegendCorner::top_right;
  dist.curves.push_back(Curve{"Maxwellian", {}, {}, {}, viewer::style::kBlack, LineStyle::dashed});
  double lowest = 1.0;  // the smallest density measured: the bottom of the log scale
  const std::size_t shown = static_cast<std::size_t>(
      std::count_if(points.begin(), points.end(), [](const FigurePoint& p) { return p.has_distributions(); }));
  const bool one = shown == 1;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const FigurePoint& p = points[i];
    if (!p.has_distributions() || p.time.empty()) continue;
    const std::size_t S = p.species_count(), n = p.time.size(), k0 = late_window_start(p);
    for (std::size_t a = 0; a < S; ++a) {
      const std::string name = rich::escape(p.species[a]);
      const std::string label = one ? species_label(p, a) : p.label + ", " + name;
      const auto color = one ? viewer::style::species(a) : viewer::style::series(i);
      const LineStyle line = one ? LineStyle::solid : species_line(a);
      Curve c{label, {}, {}, {}, color, line};
      c.markers = true;
      for (std::size_t b = 0; b < vb::kComponentBins; ++b) {
        double sum = 0.0;
        for (std::size_t k = k0; k < n; ++k) sum += p.velocity_distribution[(k * S + a) * vb::kComponentBins + b];
        const double f = sum / static_cast<double>(n - k0);
        if (!(f > 0.0)) continue;
        c.x.push_back(-vb::kComponentMax + (static_cast<double>(b) + 0.5) * vb::kWidth);
        c.y.push_back(f);
        lowest = std::min(lowest, f);
      }
      dist.curves.push_back(std::move(c));
      Curve t{label, {}, {}, {}, color, line};
      for (std::size_t k = first_inelastic(p); k < n; ++k) {
        if (!std::isfinite(p.sonine_a2[k * S + a])) continue;
        t.x.push_back(p.time[k]);
        t.y.push_back(p.sonine_a2[k * S + a]);
      }
      a2.curves.push_back(std::move(t));
    }
    const double theory = theory_sonine_a2(p.spec);
    if (std::isfinite(theory) && p.time.back() > 0.0) {
      Curve th{(theory == 0.0 ? "Maxwellian: a_{2} = 0" : "van Noije-Ernst HCS: a_{2} = " + num(theory, "%.4f")) +
                   (one ? "" : ", " + p.label),
               {0.0, p.time.back()}, {theory, theory}, {}, viewer::style::kBlack, LineStyle::dashed};
      th.data_name = "theory of " + p.label;
      a2.curves.push_back(std::move(th));
    }
  }
  // The Maxwellian down to a third of the smallest density measured, which
  // sets the scale (its own tails would take the panel far below the data).
  dist.y_min = lowest / 3.0;
  Curve& maxwellian = dist.curves.front();
  for (int k = 0; k <= 200; ++k) {
    const double c = -vb::kComponentMax + 2.0 * vb::kComponentMax * k / 200.0;
    const double f = std::exp(-c * c) / std::sqrt(std::acos(-1.0));
    if (f < dist.y_min) continue;
    maxwellian.x.push_back(c);
    maxwellian.y.push_back(f);
  }
  return {dist, a2};
}

// ---- Assembly ------------------------------------------------------------------

struct Built {
  std::vector<Figure> figures;
  std::vector<std::string> notes;
  std::vector<std::string> late_ratios;  // fig5(b)'s points, to quote
  std::vector<std::string> late_height_ratios;  // fig7(b)'s, to quote
};

// fig5(b)'s points as text, to quote:
// "T_A/T_B at e = 0.80: 2.291 +- 0.04519 (mean over tau >= 100)".
std::vector<std::string> late_ratio_lines(const std::vector<LatePoint>& late) {
  std::vector<std::string> lines;
  for (const auto& [p, r] : late)
    lines.push_back("T_" + p->species[0] + "/T_" + p->species[1] + " at " + rich::plain(p->label) + ": " + num(r.mean, "%.4g") +
                    " +- " + num(r.error, "%.4g") + " (mean over tau >= " + num(0.5 * p->time.back(), "%.6g") + ")");
  return lines;
}

std::string letter(std::size_t k) { return "(" + std::string(1, static_cast<char>('a' + k % 26)) + ") "; }

Built build_figures(const std::vector<FigurePoint>& points, bool titles) {
  Built b;
  const double t_end = end_time(points);
  for (const FigurePoint& p : points)
    if (!p.complete)
      b.notes.push_back(p.source + " is not a finished run (completed = 0): its curves end at tau = " +
                        num(p.time.empty() ? 0.0 : p.time.back(), "%.6g"));
  {
    Figure f{"fig1_energy_semilog", 1, {energy_panel(points, false)}};
    if (titles) f.panels[0].title = "Kinetic energy, semi-logarithmic";
    b.figures.push_back(std::move(f));
    Figure g{"fig2_energy_loglog", 1, {energy_panel(points, true)}};
    if (titles) g.panels[0].title = "Kinetic energy, logarithmic";
    b.figures.push_back(std::move(g));
  }
  // VACF: e < 0.875 in Fig. 3 and the rest in Fig. 4, as in the paper;
  // panel letters run on from Fig. 3 into Fig. 4.
  std::size_t panel_letter = 0;
  for (const auto& [name, strong] : {std::pair<const char*, bool>{"fig3_vacf", true}, {"fig4_vacf", false}}) {
    Figure f{name, 2, {}};
    for (const FigurePoint& p : points) {
      if ((p.e < 0.875) != strong) continue;
      if (p.vacf.waiting_times.empty() || p.vacf.lag.empty()) continue;
      for (std::size_t a = 0; a < p.vacf.species; ++a) {
        Panel panel = vacf_panel(p, a, t_end);
        panel.title = letter(panel_letter++) + panel.title;
        f.panels.push_back(std::move(panel));
      }
    }
    if (f.panels.empty()) {
      b.notes.push_back(std::string(name) + ": no run with e " + (strong ? "< 0.875" : ">= 0.875") + " and a VACF; not written");
      continue;
    }
    if (f.panels.size() == 1) f.columns = 1;
    b.figures.push_back(std::move(f));
  }
  // T_A/T_B needs two species: runs of one species are left out of fig5.
  std::string single;
  for (const FigurePoint& p : points)
    if (!is_mixture(p)) single += (single.empty() ? "" : ", ") + rich::plain(p.label);
  if (std::any_of(points.begin(), points.end(), is_mixture)) {
    std::string note;
    const std::vector<LatePoint> late = late_points(points);
    Figure f{"fig5_temperature_ratio", 2, temperature_ratio_panels(points, late, &note)};
    if (!note.empty()) b.notes.push_back(note);
    if (!single.empty()) b.notes.push_back("fig5_temperature_ratio: leaves out " + single + " (one species)");
    b.figures.push_back(std::move(f));
    b.late_ratios = late_ratio_lines(late);
  } else {
    b.notes.push_back("fig5_temperature_ratio: one species only; not written");
  }
  {
    bool any = false;
    for (const FigurePoint& p : points) any = any || !p.profiles.z.empty();
    if (any) {
      b.figures.push_back(Figure{"fig6_height_profiles", 2, profile_panels(points)});
    } else {
      b.notes.push_back("fig6_height_profiles: no height profiles (periodic box?); not written");
    }
  }
  if (std::any_of(points.begin(), points.end(), has_segregation)) {
    Figure f{"fig7_segregation", 2, segregation_panels(points)};
    if (f.panels.size() == 1) f.columns = 1;
    b.figures.push_back(std::move(f));
    b.late_height_ratios = late_height_ratio_lines(points);
  } else {
    b.notes.push_back("fig7_segregation: no run under gravity with the species' heights; not written");
  }
  if (std::any_of(points.begin(), points.end(), [](const FigurePoint& p) { return p.rotating(); })) {
    std::string note;
    b.figures.push_back(Figure{"fig8_rotation", 2, rotation_panels(points, &note)});
    if (!note.empty()) b.notes.push_back(note);
  } else {
    b.notes.push_back("fig8_rotation: no run of rough spheres; not written");
  }
  if (std::any_of(points.begin(), points.end(), [](const FigurePoint& p) { return p.has_distributions(); })) {
    b.figures.push_back(Figure{"fig9_velocity_distribution", 2, distribution_panels(points)});
  } else {
    b.notes.push_back("fig9_velocity_distribution: no input has the velocity distributions (a file written before "
                      "they were sampled); not written");
  }
  // Inputs of different systems: every figure says so (its labels name each
  // curve's system).
  if (const std::string mixed = system_differences(points); !mixed.empty()) {
    b.notes.push_back("the inputs simulate different systems (" + rich::plain(mixed) +
                      "): each figure says so, and its labels name each curve's system");
    for (Figure& f : b.figures) f.panels.front().note = "systems differ: " + mixed;
  }
  if (!titles)
    for (Figure& f : b.figures)
      for (Panel& p : f.panels) {
        // Keep the panel letters, drop the words.
        if (p.title.size() > 4 && p.title[0] == '(' && p.title[2] == ')') p.title = p.title.substr(0, 3);
        else p.title.clear();
      }
  return b;
}

// --width: "single" (246 pt), "double" (510 pt), or a length in in, cm, mm or pt.
double parse_width(const std::string& s) {
  if (s == "single") return viewer::kSingleColumnPt;
  if (s == "double") return viewer::kDoubleColumnPt;
  const auto bad = [&] {
    return std::invalid_argument("--width must be single, double or a length such as 3.4in, 8.6cm, 86mm or 246pt, "
                                 "from 100 to 1000 pt (got '" + s + "')");
  };
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(s, &used);
  } catch (const std::exception&) {
    throw bad();
  }
  const std::string unit = s.substr(used);
  double pt = 0.0;
  if (unit == "in") pt = value * 72.0;
  else if (unit == "cm") pt = value * 72.0 / 2.54;
  else if (unit == "mm") pt = value * 72.0 / 25.4;
  else if (unit == "pt") pt = value;
  else throw bad();
  if (!(pt >= 100.0 && pt <= 1000.0)) throw bad();
  return pt;
}

std::vector<std::string> split_formats(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item.empty()) continue;
    if (item != "png" && item != "pdf" && item != "svg" && item != "eps")
      throw std::invalid_argument("--format takes png, pdf, svg and eps, comma-separated (got '" + item + "')");
    out.push_back(item);
  }
  if (out.empty()) throw std::invalid_argument("--format is empty");
  return out;
}

}  // namespace

int figures(const FiguresOptions& o) {
  std::vector<std::string> formats;
  double width_pt = viewer::kSingleColumnPt;
  std::vector<FigurePoint> points;
  const auto load = [&] {
    formats = split_formats(o.formats);
    width_pt = parse_width(o.width);
    if (!(o.dpi >= 36.0 && o.dpi <= 1200.0)) throw std::invalid_argument("--dpi must be 36 ... 1200");
    std::vector<fs::path> files(o.inputs.begin(), o.inputs.end());
    points = load_figure_points(files);
    if (points.empty()) throw io::OutputError("no data in the input files");
    io::make_output_dir(o.out_dir);
  };
  if (const int status = check_input(load); status != kExitOk) return status;
  Built built = build_figures(points, !o.no_titles);
  for (Figure& f : built.figures) f.columns = viewer::columns_at_width(f, width_pt);
  std::vector<std::string> written;
  try {
    const auto first = viewer::print_size_pt(built.figures.front(), width_pt);
    viewer::OffscreenWindow window(first[0], first[1]);
    // No multisampling for charts: with it VTK's 2-D text textures bleed (a
    // faint copy of each label's top under it). PNGs are drawn at twice the
    // size and averaged down instead, which smooths lines and text alike.
    window.set_multisamples(0);
    for (const Figure& fig : built.figures) {
      viewer::FigureView view;
      const auto pt = viewer::print_size_pt(fig, width_pt);
      for (const std::string& format : formats) {
        const fs::path out = fs::path(o.out_dir) / (fig.name + "." + format);
        if (format == "png") {
          const double k = o.dpi / 72.0;
          constexpr int kSuper = 2;
          window.set_size(kSuper * static_cast<int>(std::lround(pt[0] * k)),
                          kSuper * static_cast<int>(std::lround(pt[1] * k)));
          view.show(window.window(), fig, viewer::figure_scale(kSuper * k));
          const viewer::Image image = viewer::downsample(window.capture(), kSuper);
          viewer_io::write_png(image, out, o.dpi);  // under a temporary name, then renamed; says its dpi
        } else {
          window.set_size(pt[0], pt[1]);
          view.show(window.window(), fig, viewer::figure_scale(1.0));
          window.write_vector(out);
        }
        written.push_back(out.filename().string());
      }
      // The numbers behind it, beside it.
      const fs::path table = fs::path(o.out_dir) / (fig.name + ".csv");
      io::write_text_atomically(table, figure_table_csv(fig));
      written.push_back(table.filename().string());
    }
  } catch (const std::exception& e) {
    print_error(std::string("figures: ") + e.what());
    return kExitFailure;
  }
  if (!o.quiet) {
    std::size_t ens = 0;
    for (const FigurePoint& p : points) ens += p.ensemble ? 1 : 0;
    const std::size_t single = points.size() - ens;
    std::string kinds;
    if (ens) kinds = std::to_string(ens) + " ensemble mean" + (ens == 1 ? "" : "s") + " +- one standard error";
    if (ens && single) kinds += ", ";
    if (single) kinds += std::to_string(single) + " single run" + (single == 1 ? "" : "s");
    std::printf("granmix figures: %zu figures from %zu point%s (%s) into %s\n", built.figures.size(), points.size(),
                points.size() == 1 ? "" : "s", kinds.c_str(), o.out_dir.c_str());
    for (const Figure& f : built.figures) std::printf("  %s\n", f.name.c_str());
    const auto size = viewer::print_size_pt(built.figures.front(), width_pt);
    std::printf("  formats     %s (PNG at %g dpi), and a CSV table of each figure's numbers\n", o.formats.c_str(), o.dpi);
    std::printf("  size        %.0f pt wide (%.2f in, %.1f cm; %s), %d pt high a single panel; text 8-9 pt\n",
                width_pt, width_pt / 72.0, width_pt * 2.54 / 72.0, o.width.c_str(), size[1]);
    for (const std::string& line : built.late_ratios) std::printf("  fig5(b)     %s\n", line.c_str());
    for (const std::string& line : built.late_height_ratios) std::printf("  fig7(b)     %s\n", line.c_str());
    for (const std::string& n : built.notes) std::printf("  note        %s\n", n.c_str());
    std::fflush(stdout);
    note_leftovers("figures", o.out_dir, leftover_files(o.out_dir, "fig", 0, {".png", ".pdf", ".svg", ".eps", ".csv"}, written));
  }
  return kExitOk;
}

void add_figures_command(CLI::App& app, int& exit_status) {
  auto o = std::make_shared<FiguresOptions>();
  auto* cmd = app.add_subcommand(
      "figures", "The paper's figures (energy decay, VACF, T_A/T_B, height profiles), the velocity "
                 "distribution and, under gravity or with rough spheres, the segregation and the rotation from run "
                 "files or an ensemble, as PNG, PDF and SVG");
  cmd->add_option("inputs", o->inputs, "RUN.h5 files and/or a campaign's ensemble.h5")->required();
  cmd->add_option("-o,--out", o->out_dir, "Output directory")->required();
  cmd->add_option("--format", o->formats, "Comma-separated png, pdf, svg, eps (default png,pdf,svg)");
  cmd->add_option("--dpi", o->dpi, "Resolution of the PNGs (default 200)");
  cmd->add_option("--width", o->width,
                  "Figure width: single (one journal column, 246 pt, the default), double (510 pt), or a length "
                  "such as 3.4in, 8.6cm, 246pt");
  cmd->add_flag("--no-titles", o->no_titles, "Panel letters only, no titles (for a journal's own captions)");
  cmd->add_flag("-q,--quiet", o->quiet, "No summary");
  cmd->callback([o, &exit_status] { exit_status = figures(*o); });
}

}  // namespace granmix::cli
