// A campaign's run files averaged per grid point. See aggregate.hpp.
#include "campaign/aggregate.hpp"

#include <algorithm>
#include <cmath>

#include "granmix/statistics.hpp"
#include "io/h5_writer.hpp"

namespace granmix::campaign {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void disagree(const fs::path& a, const fs::path& b, const std::string& what) {
  throw io::OutputError("cannot aggregate '" + b.string() + "' with '" + a.string() + "': " + what);
}

// The same samples: the same number, at times equal to 1e-9 relative (a
// time stored as k * interval and the same time stored as now - relax_time
// differ in the last bits; run files holding either aggregate together).
// The steps are the runs' event counts, which differ from replica to replica.
bool same_times(const io::Series& a, const io::Series& b) {
  if (a.time.size() != b.time.size()) return false;
  for (std::size_t k = 0; k < a.time.size(); ++k)
    if (std::abs(a.time[k] - b.time[k]) > 1e-9 * std::max(1.0, std::abs(a.time[k]))) return false;
  return true;
}

// The replicas' mean step at each sample, rounded.
std::vector<std::int64_t> mean_step(const std::vector<io::Series>& runs) {
  std::vector<std::int64_t> out;
  for (std::size_t k = 0; k < runs.front().step.size(); ++k) {
    double sum = 0.0;
    for (const io::Series& r : runs) sum += static_cast<double>(r.step[k]);
    out.push_back(std::llround(sum / static_cast<double>(runs.size())));
  }
  return out;
}

// The mean and standard error over the runs, element by element, of one
// vector member of their results.
template <class Result>
SeriesEstimate mean_of(const std::vector<Result>& runs, std::vector<double> Result::*member) {
  std::vector<const std::vector<double>*> x;
  for (const Result& r : runs) x.push_back(&(r.*member));
  return mean_and_error_by_element(x);
}

void aggregate_species(const fs::path& first, io::EnsemblePoint& p) {
  for (const SpeciesSpec& s : io::read_run_spec(first).system.species) {
    p.species_names.push_back(s.name);
    p.masses.push_back(s.mass);
  }
}

// Every time series of the first run, averaged over the runs; one that some
// run lacks (a file of an older build) is left out and named in p.left_out.
void aggregate_observables(const std::vector<fs::path>& files, io::EnsemblePoint& p) {
  std::vector<std::vector<std::string>> names;
  for (const fs::path& f : files) names.push_back(io::list_series(f));
  for (const std::string& name : names.front()) {
    const auto lacking = std::find_if(names.begin(), names.end(), [&](const std::vector<std::string>& n) {
      return std::find(n.begin(), n.end(), name) == n.end();
    });
    if (lacking != names.end()) {
      p.left_out.push_back(name + " (" + files[static_cast<std::size_t>(lacking - names.begin())].string() +
                           " lacks it)");
      continue;
    }
    std::vector<io::Series> s;
    for (const fs::path& f : files) {
      s.push_back(io::read_series(f, name));
      const io::Series& a = s.front();
      const io::Series& b = s.back();
      if (!same_times(a, b)) disagree(files[0], f, "the sample times of " + name + " differ");
      if (b.shape != a.shape) disagree(files[0], f, "the shape of " + name + " differs");
    }
    SeriesEstimate m = mean_of(s, &io::Series::value);
    io::EnsembleSeries e;
    e.step = mean_step(s);
    e.time = s[0].time;
    e.shape = s[0].shape;
    e.unit = s[0].unit;
    e.description = s[0].description;
    e.per_species = s[0].per_species;
    e.value = std::move(m.mean);
    e.std_error = std::move(m.error);
    p.observables.emplace_back(name, std::move(e));
  }
}

io::EnsembleVacf aggregate_vacf(const std::vector<fs::path>& files) {
  std::vector<VacfResult> v;
  for (const fs::path& f : files) {
    v.push_back(io::read_vacf(f));
    const VacfResult& a = v.front();
    const VacfResult& b = v.back();
    if (b.waiting_times != a.waiting_times || b.lag != a.lag || b.species != a.species ||
        b.raw.size() != a.raw.size() || b.normalized.size() != a.normalized.size())
      disagree(files[0], f, "the VACF waiting times, lags or shapes differ");
  }
  bool paper = true;
  for (const VacfResult& x : v) paper = paper && !x.paper_form.empty() && x.paper_form.size() == v[0].raw.size();
  io::EnsembleVacf out;
  out.mean.waiting_times = v[0].waiting_times;
  out.mean.lag = v[0].lag;
  out.mean.species = v[0].species;
  out.mean.origins_used = v[0].origins_used;
  SeriesEstimate raw = mean_of(v, &VacfResult::raw);
  SeriesEstimate norm = mean_of(v, &VacfResult::normalized);
  out.mean.raw = std::move(raw.mean);
  out.raw_stderr = std::move(raw.error);
  out.mean.normalized = std::move(norm.mean);
  out.normalized_stderr = std::move(norm.error);
  if (paper) {
    SeriesEstimate pf = mean_of(v, &VacfResult::paper_form);
    out.mean.paper_form = std::move(pf.mean);
    out.paper_form_stderr = std::move(pf.error);
  }
  return out;
}

io::EnsembleProfiles aggregate_profiles(const std::vector<fs::path>& files) {
  std::vector<HeightProfiles> h;
  for (const fs::path& f : files) {
    h.push_back(io::read_profiles(f));
    const HeightProfiles& a = h.front();
    const HeightProfiles& b = h.back();
    if (b.z != a.z || b.density.size() != a.density.size() || b.temperature.size() != a.temperature.size() ||
        b.temperature_total.size() != a.temperature_total.size())
      disagree(files[0], f, "the height profiles' bins differ");
  }
  io::EnsembleProfiles out;
  HeightProfiles& m = out.mean;
  m.z = h[0].z;
  m.bin_width = h[0].bin_width;
  m.samples = h[0].samples;
  SeriesEstimate d = mean_of(h, &HeightProfiles::density);
  SeriesEstimate t = mean_of(h, &HeightProfiles::temperature);
  SeriesEstimate tt = mean_of(h, &HeightProfiles::temperature_total);
  m.density = std::move(d.mean);
  out.density_stderr = std::move(d.error);
  m.temperature = std::move(t.mean);
  out.temperature_stderr = std::move(t.error);
  m.temperature_total = std::move(tt.mean);
  out.temperature_total_stderr = std::move(tt.error);
  std::vector<double> t0, lambda;
  for (const HeightProfiles& r : h) {
    t0.push_back(r.fit_t0);
    lambda.push_back(r.fit_lambda);
  }
  const Estimate a = mean_and_error(t0);
  const Estimate b = mean_and_error(lambda);
  m.fit_t0 = a.mean;
  out.fit_t0_stderr = a.error;
  m.fit_lambda = b.mean;
  m.fit_lambda_stderr = b.error;
  return out;
}

}  // namespace

io::EnsemblePoint aggregate_runs(const std::vector<fs::path>& files) {
  io::EnsemblePoint p;
  if (files.empty()) return p;
  p.replicas = files.size();
  for (const fs::path& f : files)
    if (!io::is_complete(f)) throw io::OutputError("cannot aggregate '" + f.string() + "': the run is not complete");
  aggregate_species(files[0], p);
  aggregate_observables(files, p);
  p.vacf = aggregate_vacf(files);
  p.profiles = aggregate_profiles(files);
  return p;
}

io::EnsembleOutput aggregate_plan(const Plan& plan) {
  io::EnsembleOutput out;
  out.campaign_text = plan.campaign_toml();
  for (const SweepAxis& a : plan.ensemble.sweep) out.keys.push_back(a.key);
  out.replicas = plan.ensemble.replicas;
  out.seeds = plan.seeds;
  for (const GridPoint& gp : plan.points) {
    std::vector<fs::path> files;
    for (std::size_t r = 0; r < plan.ensemble.replicas; ++r) files.push_back(plan.run(gp.index, r).file);
    io::EnsemblePoint p = aggregate_runs(files);
    p.label = gp.label;
    p.value_text = gp.values;
    for (const std::string& v : gp.values) p.values.push_back(numeric_value(v).value_or(std::nan("")));
    p.seeds = plan.seeds;
    for (const fs::path& f : files) p.files.push_back(fs::relative(f, plan.dir).generic_string());
    p.config_text = gp.config.resolved_toml;
    out.points.push_back(std::move(p));
  }
  return out;
}

fs::path write_plan_ensemble(const Plan& plan, std::vector<std::string>* left_out) {
  const fs::path out = plan.dir / "ensemble.h5";
  const io::EnsembleOutput e = aggregate_plan(plan);
  io::write_ensemble(out, e);
  if (left_out)
    for (const io::EnsemblePoint& p : e.points)
      for (const std::string& what : p.left_out) left_out->push_back(p.label + ": " + what);
  return out;
}

}  // namespace granmix::campaign
