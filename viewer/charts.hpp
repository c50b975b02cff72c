// The live viewer's plots: E(tau)/E(0) per species and total (linear,
// semi-log or log-log), T_A/T_B against tau, the normalised VACF per species
// for each waiting time, the height profiles n(z) and T(z), and, when the
// samples carry them, T_rot/T_tr per species (rough spheres) and each
// species' mean height against tau (segregation in a vibrated box), and the
// newest sample's velocity distribution per species against the Maxwellian. VTK
// charts (vtkChartXY) in a vtkContextScene, drawn by either render context.
//
// The data grow with the run: ChartSeries takes each sample and each VACF
// value once as it comes (O(log n) each) and keeps them as Series, which are
// drawn from a few points per pixel column (series.hpp), so that a chart of
// a million samples costs what one of a thousand does.
//
// Each chart is a PanelChart (a vtkChartXY) owned by Charts; add it to a
// vtkContextScene (or a vtkContextActor's scene) of your own. update()
// refills all of them.
#pragma once

#include <string>
#include <vector>

#include "granmix/observables.hpp"
#include "plot.hpp"
#include "series.hpp"


namespace granmix::viewer {

enum class AxisScale { linear, semilog, loglog };

// One run's observables as the charts draw them.
class ChartSeries {
 public:
  // Starts over for a run of these species (names) and VACF waiting times.
  void reset(std::vector<std::string> species_names, std::vector<double> waiting_times, double sample_interval);
  // The next sample: its time, T_A/T_B and the kinetic energy of each species.
  void add_sample(double tau, double temperature_ratio, const std::vector<double>& kinetic_energy);
  // C_a(tau_w, tau_w + lag * sample_interval) as it now stands.
  void set_vacf(std::size_t waiting_time, std::size_t lag, std::size_t species, double raw);
  void set_profiles(const HeightProfiles& profiles) { profiles_ = profiles; }
  // T_rot,a / T_a of each species at a sample of a run with rotation (rough
  // spheres; samples without it are not given).
  void add_rotation(double tau, const std::vector<double>& rotation_ratio);
  // <z - z_b>_a of each species at a sample of a vibrated box.
  void add_heights(double tau, const std::vector<double>& mean_height);
  // The velocity distributions of the sample at tau (Frame::velocity_distribution,
  // [a * velocity_bins::kComponentBins + k]) and each species' Sonine a2.
  void set_velocity_distribution(double tau, std::vector<double> density, std::vector<double> sonine_a2);

  const std::vector<std::string>& species_names() const { return names_; }
  std::size_t species() const { return names_.size(); }
  std::string species_name(std::size_t a) const;
  std::size_t samples() const { return ratio_.size(); }
  // Kinetic energy, total and per species, from the first sample at
  // tau >= 0 on (from the first sample while the run relaxes), with the
  // values at that sample: E(0).
  const Series& energy(std::size_t species) const { return energy_[species]; }
  const Series& total_energy() const { return total_energy_; }
  double energy_at_start(std::size_t species) const { return e0_[species]; }
  double total_energy_at_start() const { return e0_total_; }
  const Series& temperature_ratio() const { return ratio_; }
  const std::vector<double>& waiting_times() const { return waits_; }
  // C_a(tau_w, tau_w + lag) against tau_w + lag (raw, NaN where not reached).
  const Series& vacf(std::size_t waiting_time, std::size_t species) const { return vacf_[waiting_time * names_.size() + species]; }
  const HeightProfiles& profiles() const { return profiles_; }
  // Whether any sample so far had rotation, or heights.
  bool rotating() const { return rotating_; }
  bool has_heights() const { return has_heights_; }
  const Series& rotation_ratio(std::size_t species) const { return rotation_[species]; }
  const Series& mean_height(std::size_t species) const { return height_[species]; }
  // Empty until set_velocity_distribution().
  const std::vector<double>& velocity_distribution() const { return distribution_; }
  const std::vector<double>& sonine_a2() const { return sonine_a2_; }
  double distribution_tau() const { return distribution_tau_; }

 private:
  std::vector<std::string> names_;
  std::vector<double> waits_;
  double interval_ = 1.0;
  bool inelastic_ = false;  // the energies start at tau >= 0
  Series total_energy_;
  std::vector<Series> energy_;
  double e0_total_ = 0.0;
  std::vector<double> e0_;
  Series ratio_;
  std::vector<Series> vacf_;  // [w * S + a]
  HeightProfiles profiles_;
  bool rotating_ = false, has_heights_ = false;
  std::vector<Series> rotation_, height_;  // [a]
  double distribution_tau_ = 0.0;
  std::vector<double> distribution_, sonine_a2_;
};

// One chart per quantity; each can be added to a context scene.
class Charts {
 public:
  Charts();
  ~Charts();
  Charts(const Charts&) = delete;
  Charts& operator=(const Charts&) = delete;
  // Refills every chart but the `hidden` ones (they cost nothing until
  // shown); curves are drawn from about `columns` pixel columns.
  void update(const ChartSeries& data, std::size_t columns, const std::vector<const vtkChartXY*>& hidden = {});
  void set_energy_scale(AxisScale scale);
  // Fonts and line widths (1: charts about 450 pixels high). Applied at the
  // next update().
  void set_font_scale(double scale);
  PanelChart* energy() const;
  // T_A / T_B: nullptr with fewer than two species.
  PanelChart* temperature_ratio() const;
  // One chart per species; two exist before the first update(), which makes
  // as many as the data has species. nullptr past the end.
  PanelChart* vacf(std::size_t species) const;
  std::size_t vacf_count() const;
  // T_a(z) per species and the number-weighted mean.
  PanelChart* profiles() const;
  // n_a(z) per species.
  PanelChart* density() const;
  // T_rot,a / T_a per species: nullptr until the data has rotation.
  PanelChart* rotation() const;
  // <z - z_b>_a per species: nullptr until the data has heights.
  PanelChart* segregation() const;
  // The velocity distribution: nullptr until the data has one.
  PanelChart* velocity_distribution() const;

 private:
  struct Impl;
  Impl* impl_;
};

// The panels behind the charts (also used by the tests), with curves of at
// most about 4 * columns points.
Panel energy_panel(const ChartSeries& data, AxisScale scale, std::size_t columns);
Panel temperature_ratio_panel(const ChartSeries& data, std::size_t columns);
Panel vacf_panel(const ChartSeries& data, std::size_t species, std::size_t columns);
Panel temperature_profile_panel(const ChartSeries& data);
Panel density_profile_panel(const ChartSeries& data);
Panel rotation_panel(const ChartSeries& data, std::size_t columns);
Panel segregation_panel(const ChartSeries& data, std::size_t columns);
Panel velocity_distribution_panel(const ChartSeries& data);

}  // namespace granmix::viewer
