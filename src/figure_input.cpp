#include "figure_input.hpp"

#include <hdf5.h>

#include <algorithm>
#include <map>
#include <set>

#include "io/atomic_file.hpp"
#include "io/config.hpp"
#include "io/ensemble_writer.hpp"
#include "io/h5_writer.hpp"
#include "render_common.hpp"
#include "rich_text.hpp"

namespace granmix::cli {
namespace fs = std::filesystem;

namespace {

Spec spec_from_text(const std::string& text, const std::string& where) {
  try {
    return io::load_config_string(text, {}, where).spec;
  } catch (const io::ConfigError& e) {
    throw io::OutputError("cannot read '" + where + "': its config text does not load: " + e.what());
  }
}

void fill_species(FigurePoint& p) {
  for (const SpeciesSpec& s : p.spec.system.species) {
    p.species.push_back(s.name);
    p.masses.push_back(s.mass);
  }
  p.e = main_restitution(p.spec);
  p.label = restitution_label(p.spec);
}

FigurePoint load_run(const fs::path& file) {
  FigurePoint p;
  p.source = file.string();
  p.spec = spec_from_text(io::read_config_text(file), file.string() + ":/parameters/config");
  fill_species(p);
  const io::Series ke = io::read_series(file, "kinetic_energy");
  p.time = ke.time;
  p.kinetic_energy = ke.value;
  p.kinetic_energy_total = io::read_series(file, "kinetic_energy_total").value;
  p.temperature_ratio = io::read_series(file, "temperature_ratio").value;
  p.vacf = io::read_vacf(file);
  p.profiles = io::read_profiles(file);
  p.complete = io::is_complete(file);
  const std::vector<std::string> names = io::list_series(file);
  const auto optional = [&](const char* name, std::vector<double>& value) {
    if (std::find(names.begin(), names.end(), name) != names.end()) value = io::read_series(file, name).value;
  };
  optional("mean_height", p.mean_height);
  optional("height_spread", p.height_spread);
  optional("height_ratio", p.height_ratio);
  optional("rotational_temperature_ratio", p.rotation_ratio);
  optional("sonine_a2", p.sonine_a2);
  optional("velocity_distribution", p.velocity_distribution);
  return p;
}

std::vector<FigurePoint> load_ensemble(const fs::path& file) {
  const io::EnsembleOutput index = io::read_ensemble_index(file);
  std::vector<FigurePoint> out;
  for (const io::EnsemblePoint& ep : index.points) {
    FigurePoint p;
    p.source = file.string() + ":/points/" + ep.label;
    p.spec = spec_from_text(ep.config_text, p.source);
    fill_species(p);
    p.ensemble = true;
    p.replicas = ep.replicas;
    const io::EnsembleSeries ke = io::read_ensemble_series(file, ep.label, "kinetic_energy");
    p.time = ke.time;
    p.kinetic_energy = ke.value;
    p.kinetic_energy_err = ke.std_error;
    const io::EnsembleSeries tot = io::read_ensemble_series(file, ep.label, "kinetic_energy_total");
    p.kinetic_energy_total = tot.value;
    p.kinetic_energy_total_err = tot.std_error;
    const io::EnsembleSeries ratio = io::read_ensemble_series(file, ep.label, "temperature_ratio");
    p.temperature_ratio = ratio.value;
    p.temperature_ratio_err = ratio.std_error;
    const io::EnsembleVacf vacf = io::read_ensemble_vacf(file, ep.label);
    p.vacf = vacf.mean;
    p.vacf_normalized_err = vacf.normalized_stderr;
    const io::EnsembleProfiles prof = io::read_ensemble_profiles(file, ep.label);
    p.profiles = prof.mean;
    p.temperature_total_err = prof.temperature_total_stderr;
    p.density_err = prof.density_stderr;
    const std::vector<std::string> names = io::list_ensemble_series(file, ep.label);
    const auto optional = [&](const char* name, std::vector<double>& value, std::vector<double>* error) {
      if (std::find(names.begin(), names.end(), name) == names.end()) return;
      io::EnsembleSeries s = io::read_ensemble_series(file, ep.label, name);
      value = std::move(s.value);
      if (error) *error = std::move(s.std_error);
    };
    optional("mean_height", p.mean_height, &p.mean_height_err);
    optional("height_spread", p.height_spread, nullptr);  // the replicas' mean spread
    optional("height_ratio", p.height_ratio, &p.height_ratio_err);
    optional("rotational_temperature_ratio", p.rotation_ratio, &p.rotation_ratio_err);
    optional("sonine_a2", p.sonine_a2, nullptr);  // the replicas' means
    optional("velocity_distribution", p.velocity_distribution, nullptr);
    // An ensemble sweeping something other than e: label by its point.
    if (index.keys.size() != 1 || index.keys[0] != "collisions.restitution") p.label = viewer::rich::escape(ep.label);
    out.push_back(std::move(p));
  }
  return out;
}

// The system a point simulates, field by field (name markup, value): what
// kinetic theory needs first, then the rest of the setup.
std::vector<std::pair<std::string, std::string>> system_fields(const Spec& spec) {
  const SystemSpec& s = spec.system;
  std::vector<std::pair<std::string, std::string>> f;
  f.emplace_back("n", num(s.number_density));
  for (const SpeciesSpec& sp : s.species) {
    const std::string name = viewer::rich::escape(sp.name);
    f.emplace_back("m_{" + name + "}", num(sp.mass));
    f.emplace_back("sigma_{" + name + "}", num(sp.diameter));
    f.emplace_back("x_{" + name + "}", num(sp.fraction));
  }
  f.emplace_back("N", grouped(s.particles));
  f.emplace_back("g", num(s.gravity));
  if (s.boundary == Boundary::vibrated) {
    f.emplace_back("A", num(s.base.amplitude));
    f.emplace_back("f", num(s.base.frequency));
  } else {
    f.emplace_back("box", "periodic");
  }
  {  // beta of every pair (-1 for smooth spheres), or the matrix
    const std::vector<double> beta = tangential_matrix(s);
    const bool alike = std::all_of(beta.begin(), beta.end(), [&](double b) { return b == beta.front(); });
    std::string value = alike ? num(beta.front()) : "[";
    if (!alike)
      for (std::size_t k = 0; k < beta.size(); ++k) value += (k ? ", " : "") + num(beta[k]) + (k + 1 == beta.size() ? "]" : "");
    f.emplace_back("beta", value);
  }
  return f;
}
constexpr std::size_t kTheoryFields = 1;  // n, then 3 per species

std::string theory_key(const Spec& spec) {
  const auto f = system_fields(spec);
  std::string key;
  for (std::size_t k = 0; k < kTheoryFields + 3 * spec.system.species.size() && k < f.size(); ++k)
    key += f[k].first + "=" + f[k].second + ";";
  return key;
}

// Labels name what sets each point's system apart when the points differ.
void label_systems(std::vector<FigurePoint>& points) {
  std::vector<std::vector<std::pair<std::string, std::string>>> fields;
  for (const FigurePoint& p : points) fields.push_back(system_fields(p.spec));
  std::set<std::string> differing;
  for (const auto& f : fields)
    for (const auto& [name, value] : f) {
      bool same = true;
      for (const auto& g : fields) {
        const auto it = std::find_if(g.begin(), g.end(), [&](const auto& kv) { return kv.first == name; });
        same = same && it != g.end() && it->second == value;
      }
      if (!same) differing.insert(name);
    }
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::string own;
    for (const auto& [name, value] : fields[i])
      if (differing.count(name)) own += (own.empty() ? "" : ", ") + name + " = " + value;
    points[i].system = own;
    if (!own.empty()) points[i].label += ", " + own;
  }
}

void check_shapes(const FigurePoint& p) {
  const std::size_t n = p.time.size(), S = p.species.size();
  auto bad = [&](const std::string& what) {
    throw io::OutputError("cannot read '" + p.source + "': " + what + " has an unexpected shape");
  };
  if (p.kinetic_energy.size() != n * S) bad("kinetic_energy");
  if (p.kinetic_energy_total.size() != n) bad("kinetic_energy_total");
  if (p.temperature_ratio.size() != n) bad("temperature_ratio");
  if (!p.kinetic_energy_err.empty() && p.kinetic_energy_err.size() != n * S) bad("kinetic_energy stderr");
  if (!p.kinetic_energy_total_err.empty() && p.kinetic_energy_total_err.size() != n) bad("kinetic_energy_total stderr");
  if (!p.temperature_ratio_err.empty() && p.temperature_ratio_err.size() != n) bad("temperature_ratio stderr");
  if (!p.vacf_normalized_err.empty() && p.vacf_normalized_err.size() != p.vacf.normalized.size()) bad("VACF stderr");
  const auto optional = [&](const std::vector<double>& v, std::size_t width, const char* what) {
    if (!v.empty() && v.size() != n * width) bad(what);
  };
  optional(p.mean_height, S, "mean_height");
  optional(p.mean_height_err, S, "mean_height stderr");
  optional(p.height_spread, S, "height_spread");
  optional(p.height_ratio, 1, "height_ratio");
  optional(p.height_ratio_err, 1, "height_ratio stderr");
  optional(p.rotation_ratio, S, "rotational_temperature_ratio");
  optional(p.rotation_ratio_err, S, "rotational_temperature_ratio stderr");
  optional(p.sonine_a2, S, "sonine_a2");
  optional(p.velocity_distribution, S * velocity_bins::kComponentBins, "velocity_distribution");
}

}  // namespace

bool is_ensemble_file(const fs::path& file) {
  H5E_auto2_t func = nullptr;
  void* data = nullptr;
  H5Eget_auto2(H5E_DEFAULT, &func, &data);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  bool yes = false;
  const hid_t f = H5Fopen(file.string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f >= 0) {
    yes = H5Lexists(f, "/ensemble", H5P_DEFAULT) > 0 && H5Lexists(f, "/points", H5P_DEFAULT) > 0;
    H5Fclose(f);
  }
  H5Eset_auto2(H5E_DEFAULT, func, data);
  return yes;
}

std::vector<FigurePoint> load_figure_points(const std::vector<fs::path>& files) {
  std::vector<FigurePoint> points;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const fs::path& file = files[i];
    if (!fs::exists(file)) throw io::OutputError("cannot read '" + file.string() + "': no such file");
    std::error_code ec;
    for (std::size_t j = 0; j < i; ++j)  // the same curves twice, under two legend entries
      if (fs::equivalent(files[j], file, ec))
        throw io::OutputError("'" + file.string() + "' is given twice" +
                              (files[j] == file ? std::string() : " (also as '" + files[j].string() + "')"));
    if (is_ensemble_file(file)) {
      for (FigurePoint& p : load_ensemble(file)) points.push_back(std::move(p));
    } else {
      points.push_back(load_run(file));
    }
  }
  for (FigurePoint& p : points) {
    check_shapes(p);
    p.theory_key = theory_key(p.spec);
  }
  label_systems(points);
  std::stable_sort(points.begin(), points.end(), [](const FigurePoint& a, const FigurePoint& b) {
    return a.e != b.e ? a.e < b.e : a.label < b.label;
  });
  // Unique legend entries: the same e from two files gets the file's name.
  std::map<std::string, int> seen;
  for (const FigurePoint& p : points) ++seen[p.label];
  for (FigurePoint& p : points)
    if (seen[p.label] > 1) {
      const std::string src = p.ensemble ? p.source.substr(p.source.rfind('/') + 1) : fs::path(p.source).stem().string();
      p.label += " (" + viewer::rich::escape(src) + ")";
    }
  return points;
}

std::string system_differences(const std::vector<FigurePoint>& points) {
  // field name -> the values it takes, in order of appearance
  std::vector<std::pair<std::string, std::vector<std::string>>> seen;
  for (const FigurePoint& p : points) {
    if (p.system.empty()) continue;
    for (const auto& [name, value] : system_fields(p.spec)) {
      if (p.system.find(name + " = ") == std::string::npos) continue;
      auto it = std::find_if(seen.begin(), seen.end(), [&](const auto& kv) { return kv.first == name; });
      if (it == seen.end()) it = seen.insert(seen.end(), {name, {}});
      if (std::find(it->second.begin(), it->second.end(), value) == it->second.end()) it->second.push_back(value);
    }
  }
  std::string out;
  for (const auto& [name, values] : seen) {
    out += (out.empty() ? "" : "; ") + name + " = ";
    for (std::size_t k = 0; k < values.size(); ++k) out += (k ? ", " : "") + values[k];
  }
  return out;
}

}  // namespace granmix::cli
