// What `granmix figures` plots, read from run files and/or a campaign's
// ensemble file (io/ensemble_writer.hpp): one FigurePoint per run, or per
// grid point of an ensemble (then with standard errors over the replicas).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "granmix/observables.hpp"
#include "granmix/spec.hpp"

namespace granmix::cli {

struct FigurePoint {
  std::string label;   // legend entry (markup), "e = 0.80"; with the system when the inputs differ in it
  // What sets the system apart from the other inputs' ("m_{B} = 0.2, N = 2000"),
  // markup; empty when every input simulates the same system.
  std::string system;
  // The quantities of Garzo-Dufty's theory (density, masses, sizes, fractions):
  // inputs with equal keys share a theory curve.
  std::string theory_key;
  std::string source;  // "run.h5" or "ensemble.h5:/points/e0.8"
  Spec spec;
  double e = 1.0;      // e_AA, for ordering and grouping
  bool ensemble = false;
  bool complete = true;  // false for a run file written mid-run (completed = 0, the viewer's Write HDF5)
  std::size_t replicas = 1;
  std::vector<std::string> species;  // names
  std::vector<double> masses;
  // Samples (relaxation included, tau < 0): per species [n][S], total [n].
  std::vector<double> time;
  std::vector<double> kinetic_energy, kinetic_energy_err;              // err empty for a run
  std::vector<double> kinetic_energy_total, kinetic_energy_total_err;
  std::vector<double> temperature_ratio, temperature_ratio_err;
  VacfResult vacf;
  std::vector<double> vacf_normalized_err;  // like vacf.normalized; empty for a run
  HeightProfiles profiles;
  std::vector<double> temperature_total_err, density_err;  // empty for a run
  // A vibrated box's segregation series, on `time` (empty when the input
  // lacks them, as a periodic box's does): per species [n][S] the mean height
  // above the plate and its spread over the particles, and [n] the first two
  // species' ratio. The errors: over the replicas of an ensemble, else empty.
  std::vector<double> mean_height, mean_height_err, height_spread;
  std::vector<double> height_ratio, height_ratio_err;
  // Rough spheres: T_rot,a / T_a per species [n][S] (empty for smooth spheres).
  std::vector<double> rotation_ratio, rotation_ratio_err;
  bool has_heights() const { return !mean_height.empty(); }
  // The velocity distributions' shape (empty when the file lacks them,
  // written before they were sampled): per species [n][S] the Sonine a2 and
  // [n][S][bins] the density of a component c_d (granmix::velocity_bins).
  std::vector<double> sonine_a2, velocity_distribution;
  bool has_distributions() const { return !sonine_a2.empty() && !velocity_distribution.empty(); }
  bool rotating() const { return !rotation_ratio.empty(); }
  std::size_t species_count() const { return species.size(); }
};

// Reads every file (a run's or an ensemble's), sorted by e then label, with
// unique labels (naming what differs when the inputs simulate different
// systems). Throws io::OutputError naming the file, or a file given twice.
std::vector<FigurePoint> load_figure_points(const std::vector<std::filesystem::path>& files);

// True when `file` is a campaign's ensemble file.
bool is_ensemble_file(const std::filesystem::path& file);

// "m_{B} = 0.1, 0.2; N = 2000, 20 000": what differs between the points'
// systems, with the values each takes (markup); empty when nothing does.
std::string system_differences(const std::vector<FigurePoint>& points);

}  // namespace granmix::cli
