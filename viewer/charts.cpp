#include "charts.hpp"

#include <vtkChartXY.h>
#include <vtkSmartPointer.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>

#include "rich_text.hpp"

namespace granmix::viewer {
namespace {

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

// A curve drawn from a series, with y multiplied by `scale`.
Curve curve_of(const Series& series, std::size_t columns, bool log_x, double scale, std::string label,
               style::Rgb color, LineStyle line = LineStyle::solid) {
  Curve c{std::move(label), {}, {}, {}, color, line};
  series.decimate(columns, log_x, scale, c.x, c.y);
  return c;
}

}  // namespace

void ChartSeries::reset(std::vector<std::string> species_names, std::vector<double> waiting_times,
                        double sample_interval) {
  names_ = std::move(species_names);
  waits_ = std::move(waiting_times);
  interval_ = sample_interval;
  inelastic_ = false;
  total_energy_.clear();
  energy_.assign(names_.size(), Series{});
  e0_total_ = 0.0;
  e0_.assign(names_.size(), 0.0);
  ratio_.clear();
  vacf_.assign(waits_.size() * names_.size(), Series{});
  profiles_ = HeightProfiles{};
  rotating_ = has_heights_ = false;
  rotation_.assign(names_.size(), Series{});
  height_.assign(names_.size(), Series{});
  distribution_tau_ = 0.0;
  distribution_.clear();
  sonine_a2_.clear();
}

void ChartSeries::set_velocity_distribution(double tau, std::vector<double> density, std::vector<double> sonine_a2) {
  distribution_tau_ = tau;
  distribution_ = std::move(density);
  sonine_a2_ = std::move(sonine_a2);
}

std::string ChartSeries::species_name(std::size_t a) const {
  return a < names_.size() ? names_[a] : "species " + std::to_string(a);
}

void ChartSeries::add_sample(double tau, double temperature_ratio, const std::vector<double>& kinetic_energy) {
  ratio_.push_back(tau, temperature_ratio);
  const std::size_t S = std::min(kinetic_energy.size(), energy_.size());
  // E(0) is the first sample of the inelastic phase; before it, the first of the relaxation.
  const bool first_inelastic = tau >= 0.0 && !inelastic_;
  if (first_inelastic || total_energy_.size() == 0) {
    inelastic_ = tau >= 0.0;
    total_energy_.clear();
    for (Series& e : energy_) e.clear();
    e0_total_ = 0.0;
    for (std::size_t a = 0; a < S; ++a) {
      e0_[a] = kinetic_energy[a];
      e0_total_ += kinetic_energy[a];
    }
  }
  double total = 0.0;
  for (std::size_t a = 0; a < S; ++a) {
    energy_[a].push_back(tau, kinetic_energy[a]);
    total += kinetic_energy[a];
  }
  total_energy_.push_back(tau, total);
}

namespace {
// One point per species, each appended to its series.
void append_per_species(std::vector<Series>& series, double tau, const std::vector<double>& values) {
  for (std::size_t a = 0; a < std::min(series.size(), values.size()); ++a) series[a].push_back(tau, values[a]);
}
}  // namespace

void ChartSeries::add_rotation(double tau, const std::vector<double>& rotation_ratio) {
  rotating_ = true;
  append_per_species(rotation_, tau, rotation_ratio);
}

void ChartSeries::add_heights(double tau, const std::vector<double>& mean_height) {
  has_heights_ = true;
  append_per_species(height_, tau, mean_height);
}

void ChartSeries::set_vacf(std::size_t waiting_time, std::size_t lag, std::size_t species, double raw) {
  if (waiting_time >= waits_.size() || species >= names_.size()) return;
  Series& v = vacf_[waiting_time * names_.size() + species];
  // lags come in order for the first origin, later ones revisit them
  while (v.size() < lag) v.push_back(waits_[waiting_time] + static_cast<double>(v.size()) * interval_, NAN);
  if (lag < v.size()) v.set_y(lag, raw);
  else v.push_back(waits_[waiting_time] + static_cast<double>(lag) * interval_, raw);
}

Panel energy_panel(const ChartSeries& d, AxisScale scale, std::size_t columns) {
  Panel p;
  p.title = "Kinetic energy";
  p.x_label = "tau";
  p.y_label = "E(tau) / E(0)";
  p.log_y = scale != AxisScale::linear;
  p.log_x = scale == AxisScale::loglog;
  if (d.total_energy().size() == 0) return p;
  if (d.total_energy_at_start() > 0.0)
    p.curves.push_back(curve_of(d.total_energy(), columns, p.log_x, 1.0 / d.total_energy_at_start(), "total",
                                style::kBlack));
  if (d.species() > 1)
    for (std::size_t a = 0; a < d.species(); ++a)
      if (d.energy_at_start(a) > 0.0) {
        const std::string name = rich::escape(d.species_name(a));
        p.curves.push_back(curve_of(d.energy(a), columns, p.log_x, 1.0 / d.energy_at_start(a),
                                    "E_{" + name + "} / E_{" + name + "}(0)", style::species(a), LineStyle::dashed));
      }
  return p;
}

Panel temperature_ratio_panel(const ChartSeries& d, std::size_t columns) {
  Panel p;
  p.title = "Non-equipartition";
  p.x_label = "tau";
  p.y_label = "T_{" + rich::escape(d.species_name(0)) + "} / T_{" + rich::escape(d.species_name(1)) + "}";
  p.legend = LegendCorner::none;
  p.curves.push_back(curve_of(d.temperature_ratio(), columns, false, 1.0, "", style::kBlack));
  return p;
}

// A(tau_w, tau) = C(tau_w, tau) / C(tau_w, tau_w): the raw series scaled by
// its value at lag 0 (positive: a mean square velocity).
Panel vacf_panel(const ChartSeries& d, std::size_t a, std::size_t columns) {
  Panel p;
  p.title = "VACF, species " + rich::escape(d.species_name(a));
  p.x_label = "tau";
  p.y_label = "A(tau_w, tau)";
  if (a >= d.species()) return p;
  for (std::size_t w = 0; w < d.waiting_times().size(); ++w) {
    const Series& v = d.vacf(w, a);
    if (v.size() == 0 || !(v.y(0) > 0.0)) continue;
    p.curves.push_back(
        curve_of(v, columns, false, 1.0 / v.y(0), "tau_w = " + fmt("%g", d.waiting_times()[w]), style::series(w)));
  }
  return p;
}

Panel temperature_profile_panel(const ChartSeries& d) {
  Panel p;
  p.title = "Temperature profile";
  p.x_label = "z / sigma";
  p.y_label = "T(z)";
  const HeightProfiles& h = d.profiles();
  const std::size_t B = h.z.size();
  if (B == 0) return p;
  const std::size_t S = h.temperature.size() / B;
  for (std::size_t a = 0; a < S; ++a) {
    Curve c{"T_{" + rich::escape(d.species_name(a)) + "}", {}, {}, {}, style::species(a)};
    for (std::size_t k = 0; k < B; ++k) {
      c.x.push_back(h.z[k]);
      c.y.push_back(h.temperature[k * S + a]);
    }
    p.curves.push_back(std::move(c));
  }
  if (h.temperature_total.size() == B) {
    Curve c{"mixture", h.z, h.temperature_total, {}, style::kBlack};
    p.curves.push_back(std::move(c));
  }
  return p;
}

Panel density_profile_panel(const ChartSeries& d) {
  Panel p;
  p.title = "Density profile";
  p.x_label = "z / sigma";
  p.y_label = "n(z) sigma^3";
  const HeightProfiles& h = d.profiles();
  const std::size_t B = h.z.size();
  if (B == 0) return p;
  const std::size_t S = h.density.size() / B;
  for (std::size_t a = 0; a < S; ++a) {
    Curve c{"n_{" + rich::escape(d.species_name(a)) + "}", {}, {}, {}, style::species(a)};
    for (std::size_t k = 0; k < B; ++k) {
      c.x.push_back(h.z[k]);
      c.y.push_back(h.density[k * S + a]);
    }
    p.curves.push_back(std::move(c));
  }
  return p;
}

// One curve per species from its series (a ChartSeries getter), labelled
// label(the species' name, escaped).
using SpeciesSeries = const Series& (ChartSeries::*)(std::size_t) const;
void add_species_curves(Panel& p, const ChartSeries& d, SpeciesSeries of_species, std::size_t columns,
                        const std::function<std::string(const std::string&)>& label) {
  for (std::size_t a = 0; a < d.species(); ++a)
    p.curves.push_back(
        curve_of((d.*of_species)(a), columns, false, 1.0, label(rich::escape(d.species_name(a))), style::species(a)));
}

// T_rot / T_tr per species: 1 is equipartition between rotation and
// translation (the elastic perfectly rough gas).
Panel rotation_panel(const ChartSeries& d, std::size_t columns) {
  Panel p;
  p.title = "Rotation";
  p.x_label = "tau";
  p.y_label = "T_{rot} / T_{tr}";
  add_species_curves(p, d, &ChartSeries::rotation_ratio, columns,
                     [](const std::string& a) { return "T_{rot," + a + "} / T_{" + a + "}"; });
  return p;
}

// Mean height of each species above the plate: the larger or heavier rising
// above the other is (reverse) Brazil-nut segregation.
Panel segregation_panel(const ChartSeries& d, std::size_t columns) {
  Panel p;
  p.title = "Segregation";
  p.x_label = "tau";
  p.y_label = "mean height <z - z_b> / sigma";
  add_species_curves(p, d, &ChartSeries::mean_height, columns, [](const std::string& a) { return a; });
  return p;
}

// The density of a velocity component in thermal-speed units,
// c_x = v_x / sqrt(2 T_a / m_a), per species at the newest sample, on a log
// axis against the Maxwellian pi^(-1/2) exp(-c_x^2) (van Noije & Ernst,
// Granular Matter 1, 57 (1998)): a gas of inelastic spheres overpopulates
// the tails. Empty bins are left out (no place on the log axis).
Panel velocity_distribution_panel(const ChartSeries& d) {
  namespace vb = velocity_bins;
  Panel p;
  p.title = "Velocity distribution, tau = " + fmt("%.4g", d.distribution_tau());
  p.x_label = "c_x = v_x / (2 T / m)^{1/2}";
  p.y_label = "f(c_x)";
  p.log_y = true;
  const std::vector<double>& f = d.velocity_distribution();
  const std::size_t B = vb::kComponentBins;
  if (f.empty()) return p;
  for (std::size_t a = 0; a < d.species() && (a + 1) * B <= f.size(); ++a) {
    const double a2 = a < d.sonine_a2().size() ? d.sonine_a2()[a] : NAN;
    Curve c{rich::escape(d.species_name(a)) + ", a_{2} = " + fmt("%.3f", a2), {}, {}, {}, style::species(a)};
    for (std::size_t k = 0; k < B; ++k) {
      c.x.push_back(-vb::kComponentMax + (static_cast<double>(k) + 0.5) * vb::kWidth);
      c.y.push_back(f[a * B + k] > 0.0 ? f[a * B + k] : NAN);
    }
    p.curves.push_back(std::move(c));
  }
  // over the populated bins only, so that its tails do not stretch the axis
  double lo = vb::kComponentMax, hi = -vb::kComponentMax;
  for (const Curve& c : p.curves)
    for (std::size_t k = 0; k < c.x.size(); ++k)
      if (!std::isnan(c.y[k])) {
        lo = std::min(lo, c.x[k] - 0.5 * vb::kWidth);
        hi = std::max(hi, c.x[k] + 0.5 * vb::kWidth);
      }
  Curve maxwellian{"Maxwellian", {}, {}, {}, style::kBlack, LineStyle::dashed};
  for (int k = 0; k <= 100 && hi > lo; ++k) {
    const double c = lo + (hi - lo) * k / 100.0;
    maxwellian.x.push_back(c);
    maxwellian.y.push_back(std::exp(-c * c) / std::sqrt(std::numbers::pi));
  }
  p.curves.push_back(std::move(maxwellian));
  return p;
}

struct Charts::Impl {
  vtkSmartPointer<PanelChart> energy = vtkSmartPointer<PanelChart>::New();
  vtkSmartPointer<PanelChart> ratio = vtkSmartPointer<PanelChart>::New();
  std::vector<vtkSmartPointer<PanelChart>> vacf{vtkSmartPointer<PanelChart>::New(),
                                                vtkSmartPointer<PanelChart>::New()};
  vtkSmartPointer<PanelChart> profiles = vtkSmartPointer<PanelChart>::New();
  vtkSmartPointer<PanelChart> density = vtkSmartPointer<PanelChart>::New();
  vtkSmartPointer<PanelChart> rotation = vtkSmartPointer<PanelChart>::New();
  vtkSmartPointer<PanelChart> segregation = vtkSmartPointer<PanelChart>::New();
  vtkSmartPointer<PanelChart> distribution = vtkSmartPointer<PanelChart>::New();
  AxisScale energy_scale = AxisScale::semilog;
  double font_scale = 1.0;
  std::size_t species = 2;
  bool rotating = false, has_heights = false, has_distribution = false;
};

Charts::Charts() : impl_(new Impl) {}
Charts::~Charts() { delete impl_; }

void Charts::update(const ChartSeries& d, std::size_t columns, const std::vector<const vtkChartXY*>& hidden) {
  Impl& m = *impl_;
  const auto fill = [&](PanelChart* chart, auto&& panel) {
    if (std::find(hidden.begin(), hidden.end(), chart) == hidden.end()) fill_chart(chart, panel(), m.font_scale);
  };
  fill(m.energy, [&] { return energy_panel(d, m.energy_scale, columns); });
  fill(m.ratio, [&] { return temperature_ratio_panel(d, columns); });
  if (d.species() > 0) m.species = d.species();
  // One VACF chart per species (a chart dropped here lives on in the scene
  // that holds it until the caller lays the charts out again).
  while (m.vacf.size() < m.species) m.vacf.push_back(vtkSmartPointer<PanelChart>::New());
  m.vacf.resize(m.species);
  for (std::size_t a = 0; a < m.vacf.size(); ++a) fill(m.vacf[a], [&] { return vacf_panel(d, a, columns); });
  fill(m.profiles, [&] { return temperature_profile_panel(d); });
  fill(m.density, [&] { return density_profile_panel(d); });
  m.rotating = d.rotating();
  m.has_heights = d.has_heights();
  if (m.rotating) fill(m.rotation, [&] { return rotation_panel(d, columns); });
  if (m.has_heights) fill(m.segregation, [&] { return segregation_panel(d, columns); });
  m.has_distribution = !d.velocity_distribution().empty();
  if (m.has_distribution) fill(m.distribution, [&] { return velocity_distribution_panel(d); });
}

void Charts::set_energy_scale(AxisScale scale) { impl_->energy_scale = scale; }
void Charts::set_font_scale(double scale) { impl_->font_scale = scale > 0.0 ? scale : 1.0; }
PanelChart* Charts::energy() const { return impl_->energy; }
PanelChart* Charts::temperature_ratio() const { return impl_->species >= 2 ? impl_->ratio.Get() : nullptr; }
PanelChart* Charts::vacf(std::size_t a) const { return a < impl_->vacf.size() ? impl_->vacf[a].Get() : nullptr; }
std::size_t Charts::vacf_count() const { return impl_->vacf.size(); }
PanelChart* Charts::profiles() const { return impl_->profiles; }
PanelChart* Charts::density() const { return impl_->density; }
PanelChart* Charts::rotation() const { return impl_->rotating ? impl_->rotation.Get() : nullptr; }
PanelChart* Charts::segregation() const { return impl_->has_heights ? impl_->segregation.Get() : nullptr; }
PanelChart* Charts::velocity_distribution() const {
  return impl_->has_distribution ? impl_->distribution.Get() : nullptr;
}

}  // namespace granmix::viewer
