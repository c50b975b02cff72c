// A campaign's aggregate, DIR/ensemble.h5: for every grid point the mean and
// standard error over the replicas of every observable, of the VACF and of
// the height profiles, each in the layout of a single run's file
// (h5_writer.hpp) with a `stderr` beside each `value`.
//
// Layout (P grid points, A swept keys, R replicas; per point n samples, S
// species, W waiting times, K lags, B bins as in h5_writer.hpp):
//   /h5md                      attr version = [1, 1]; creator {name, version},
//                              author {name}, as in a run's file
//   /granmix                   attrs kind = "ensemble", version, replicas = R,
//                              points = P, completed = 1 (written last)
//   /parameters                attr config = DIR/campaign.toml's text
//   /ensemble                  the table of points
//     keys [A] string          the swept keys ("collisions.restitution")
//     labels [P] string        the points' labels (group names below)
//     value_text [P][A] string each point's swept values as TOML text
//     values [P][A] double     the same as numbers (NaN when not a number)
//     replicas [P] uint64      replicas averaged per point (R)
//     seeds [R] uint64         replica i's run.seed, the same at every point
//   /points/<label>            one group per point; attrs index, label,
//                              replicas, config (the point's resolved TOML
//                              with the base seed), and one attribute per
//                              swept key named by the key
//                              ("collisions.restitution" = 0.8: double when a
//                              number, else the TOML text); datasets seeds [R],
//                              files [R] (the run files, relative to DIR),
//                              species_names [S], masses [S]
//     observables/<name>/{step [n] int64, time [n] double,
//                         value [n](...) double, stderr [n](...) double}
//                              every observable of a run's file, same names
//                              and shapes; value = mean over the replicas,
//                              stderr = sample standard deviation / sqrt(R)
//                              (NaN for R = 1); counts become doubles
//     analysis/vacf/{waiting_times [W], lag [K], origins [W],
//                    raw [W][K][S], raw_stderr, normalized [W][K][S],
//                    normalized_stderr, paper_form, paper_form_stderr}
//                              normalized is the mean of each replica's
//                              normalised VACF; paper_form only when the runs
//                              have it
//     analysis/profiles/{z [B], density [B][S], density_stderr,
//                        temperature [B][S], temperature_stderr,
//                        temperature_total [B], temperature_total_stderr}
//                              attrs bin_width, samples (per replica), fit_T0,
//                              fit_T0_stderr, fit_lambda, fit_lambda_stderr:
//                              means of the replicas' fits and their standard
//                              errors over the replicas
// Mean and standard error are computed element by element, summing over the
// replicas in index order: x_mean = sum x_r / R,
// stderr = sqrt(sum (x_r - x_mean)^2 / (R - 1)) / sqrt(R). A NaN in any
// replica (a lag a run does not reach) gives NaN.
//
// Written under a temporary name and renamed when complete, like a run's file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "granmix/observables.hpp"
#include "io/atomic_file.hpp"

namespace granmix::io {

// One observable of a point: like Series (h5_writer.hpp) plus the standard
// error of each value.
struct EnsembleSeries {
  std::vector<std::int64_t> step;
  std::vector<double> time;
  std::vector<double> value;      // mean over the replicas
  std::vector<double> std_error;  // same shape as value
  std::vector<std::size_t> shape;  // of value; shape[0] == time.size()
  // As in Series: the runs' unit and description, whether the axis after
  // time runs over the species.
  std::string unit;
  std::string description;
  bool per_species = false;
  std::size_t width() const;
  double at(std::size_t t, std::size_t j = 0) const { return value[t * width() + j]; }
  double error_at(std::size_t t, std::size_t j = 0) const { return std_error[t * width() + j]; }
};

struct EnsembleVacf {
  VacfResult mean;  // raw, normalized, paper_form: means; origins_used as in the runs
  std::vector<double> raw_stderr, normalized_stderr, paper_form_stderr;
};

struct EnsembleProfiles {
  // Means; mean.fit_lambda_stderr is the standard error of fit_lambda over
  // the replicas (not a fit's own error).
  HeightProfiles mean;
  std::vector<double> density_stderr, temperature_stderr, temperature_total_stderr;
  double fit_t0_stderr = 0.0;
};

struct EnsemblePoint {
  std::string label;
  std::vector<std::string> value_text;  // per swept key, TOML text
  std::vector<double> values;           // per swept key, NaN when not a number
  std::size_t replicas = 0;
  std::vector<std::uint64_t> seeds;     // per replica
  std::vector<std::string> files;       // per replica, relative to the campaign directory
  std::string config_text;              // the point's resolved config (base seed)
  std::vector<std::string> species_names;
  std::vector<double> masses;
  // Observables some replica's file lacks (an older build's), not averaged
  // (not written; for the campaign's note).
  std::vector<std::string> left_out;
  // The data (empty in what read_ensemble_index returns).
  std::vector<std::pair<std::string, EnsembleSeries>> observables;  // in file order
  EnsembleVacf vacf;
  EnsembleProfiles profiles;
};

struct EnsembleOutput {
  std::string campaign_text;      // DIR/campaign.toml
  std::vector<std::string> keys;  // swept keys
  std::size_t replicas = 0;
  std::vector<std::uint64_t> seeds;
  std::vector<EnsemblePoint> points;
};

// Writes `e` to `out` atomically. Throws OutputError (then nothing is left at
// `out` but what was there before).
void write_ensemble(const std::filesystem::path& out, const EnsembleOutput& e);

// ---- Readers (granmix figures, tests). All throw OutputError. ---------------

// Everything but the data: keys, seeds, and each point's label, values,
// seeds, files, config and species.
EnsembleOutput read_ensemble_index(const std::filesystem::path& file);
std::vector<std::string> list_ensemble_series(const std::filesystem::path& file, std::string_view label);
EnsembleSeries read_ensemble_series(const std::filesystem::path& file, std::string_view label,
                                    std::string_view name);
EnsembleVacf read_ensemble_vacf(const std::filesystem::path& file, std::string_view label);
EnsembleProfiles read_ensemble_profiles(const std::filesystem::path& file, std::string_view label);
// Everything write_ensemble wrote.
EnsembleOutput read_ensemble(const std::filesystem::path& file);

}  // namespace granmix::io
