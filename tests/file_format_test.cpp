// docs/file-format.md against real files: a run's file (a vibrated, a
// periodic and a rough-sphere run with snapshots, a steered parameter and
// the paper's VACF form) and a campaign's ensemble of such runs are walked link by link, and
// every group, dataset and attribute found must be listed in the doc, each
// dataset with the doc's type, rank and unit. A dataset added to a writer
// without its row in the doc fails here.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "campaign/aggregate.hpp"
#include "granmix/simulation.hpp"
#include "io/config.hpp"
#include "io/ensemble_writer.hpp"
#include "io/h5_writer.hpp"

namespace granmix {
namespace {

namespace fs = std::filesystem;

// ---- the doc's tables -------------------------------------------------------------

struct DatasetRow {
  std::string path;  // a pattern: `*` one path component, `**` any number of them
  std::string shape, type, unit;
};
struct AttributeRow {
  std::string name, on;  // `on`: a path pattern
};

// The tables of one file kind: the level-2 sections of the doc whose title
// names it ("Run file", "Ensemble file").
struct Doc {
  std::vector<std::string> groups;
  std::vector<DatasetRow> datasets;
  std::vector<AttributeRow> attributes;
};

std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (std::size_t k = 1; k < line.size(); ++k) {
    if (line[k] == '|' && line[k - 1] != '\\') {
      cells.push_back(cell);
      cell.clear();
    } else {
      cell += line[k];
    }
  }
  for (std::string& c : cells) {
    c.erase(0, c.find_first_not_of(' '));
    c.erase(c.find_last_not_of(' ') + 1);
  }
  return cells;
}

// The text between the first pair of backticks, or the cell itself.
std::string code_of(const std::string& cell) {
  const std::size_t a = cell.find('`');
  if (a == std::string::npos) return cell;
  const std::size_t b = cell.find('`', a + 1);
  return cell.substr(a + 1, b - a - 1);
}

Doc read_doc(const std::string& kind) {
  std::ifstream in(std::string(GRANMIX_DOCS_DIR) + "/file-format.md");
  EXPECT_TRUE(in.good()) << "docs/file-format.md";
  Doc doc;
  std::string line, table;  // table: the header's first cell
  bool in_section = false;
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) in_section = line.find(kind) != std::string::npos;
    if (!in_section || line.empty() || line[0] != '|') {
      table.clear();
      continue;
    }
    const std::vector<std::string> c = cells_of(line);
    if (c.empty() || c[0].rfind("---", 0) == 0) continue;
    if (table.empty()) {
      table = c[0];
      continue;
    }
    if (table == "Group") doc.groups.push_back(code_of(c[0]));
    if (table == "Dataset" && c.size() >= 5) doc.datasets.push_back({code_of(c[0]), c[1], code_of(c[2]), code_of(c[3])});
    if (table == "Attribute" && c.size() >= 2) doc.attributes.push_back({code_of(c[0]), code_of(c[1])});
  }
  return doc;
}

bool matches(const std::string& pattern, const std::string& path) {
  std::string re;
  for (std::size_t k = 0; k < pattern.size(); ++k) {
    if (pattern.compare(k, 2, "**") == 0) {
      re += ".*";
      ++k;
    } else if (pattern[k] == '*') {
      re += "[^/]+";
    } else if (std::string("\\^$.|?+()[]{}").find(pattern[k]) != std::string::npos) {
      re += std::string("\\") + pattern[k];
    } else {
      re += pattern[k];
    }
  }
  return std::regex_match(path, std::regex(re));
}

// ---- what a file holds --------------------------------------------------------------

struct Attribute {
  std::string on, name;
};
struct Dataset {
  std::string path, type, unit;
  int rank = 0;
  bool has_description = false;
};
struct Contents {
  std::vector<std::string> groups;
  std::vector<Dataset> datasets;
  std::vector<Attribute> attributes;
};

std::string type_name(hid_t type) {
  const H5T_class_t c = H5Tget_class(type);
  const std::size_t size = H5Tget_size(type);
  if (c == H5T_STRING) return "string";
  if (c == H5T_FLOAT) return "float" + std::to_string(8 * size);
  if (c == H5T_INTEGER)
    return std::string(H5Tget_sign(type) == H5T_SGN_NONE ? "uint" : "int") + std::to_string(8 * size);
  return "other";
}

std::string text_attribute(hid_t obj, const char* name) {
  const hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  const hid_t t = H5Aget_type(a);
  std::string s;
  if (H5Tis_variable_str(t) > 0) {
    char* p = nullptr;
    H5Aread(a, t, &p);
    s = p ? p : "";
    H5free_memory(p);
  } else {
    s.assign(H5Tget_size(t), '\0');
    H5Aread(a, t, s.data());
    s.resize(std::min(s.size(), s.find('\0')));
  }
  H5Tclose(t);
  H5Aclose(a);
  return s;
}

herr_t collect_attribute(hid_t, const char* name, const H5A_info_t*, void* data) {
  auto* c = static_cast<std::pair<Contents*, std::string>*>(data);
  c->first->attributes.push_back({c->second, name});
  return 0;
}

herr_t collect_link(hid_t root, const char* name, const H5L_info_t*, void* data) {
  auto* contents = static_cast<Contents*>(data);
  const std::string path = std::string("/") + name;
  const hid_t obj = H5Oopen(root, name, H5P_DEFAULT);
  if (obj < 0) return -1;
  if (H5Iget_type(obj) == H5I_GROUP) {
    contents->groups.push_back(path);
  } else {
    Dataset d{path, "", "", 0, false};
    const hid_t type = H5Dget_type(obj);
    d.type = type_name(type);
    H5Tclose(type);
    const hid_t space = H5Dget_space(obj);
    d.rank = H5Sget_simple_extent_ndims(space);
    H5Sclose(space);
    if (H5Aexists(obj, "unit") > 0) d.unit = text_attribute(obj, "unit");
    d.has_description = H5Aexists(obj, "description") > 0;
    contents->datasets.push_back(d);
  }
  std::pair<Contents*, std::string> ctx{contents, path};
  hsize_t at = 0;
  H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_INC, &at, collect_attribute, &ctx);
  H5Oclose(obj);
  return 0;
}

Contents walk(const fs::path& file) {
  Contents c;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0) << file;
  c.groups.push_back("/");
  std::pair<Contents*, std::string> ctx{&c, "/"};
  hsize_t at = 0;
  H5Aiterate2(f, H5_INDEX_NAME, H5_ITER_INC, &at, collect_attribute, &ctx);
  H5Lvisit(f, H5_INDEX_NAME, H5_ITER_INC, collect_link, &c);
  H5Fclose(f);
  return c;
}

int rank_of(const std::string& shape) {
  int r = 0;
  for (char ch : shape) r += ch == '[' ? 1 : 0;
  return r;
}

// Every group, dataset and attribute of `file` against the doc's tables for `kind`.
void expect_documented(const fs::path& file, const std::string& kind) {
  const Doc doc = read_doc(kind);
  ASSERT_FALSE(doc.datasets.empty()) << "no Dataset table in the sections of docs/file-format.md titled " << kind;
  const Contents c = walk(file);
  EXPECT_GT(c.datasets.size(), 40u) << file << ": the walk found too little";
  for (const std::string& g : c.groups) {
    bool listed = false;
    for (const std::string& p : doc.groups) listed = listed || matches(p, g);
    EXPECT_TRUE(listed) << "group " << g << " of the " << kind << " is not in a Group table of docs/file-format.md";
  }
  for (const Dataset& d : c.datasets) {
    const DatasetRow* row = nullptr;
    for (const DatasetRow& r : doc.datasets)
      if (!row && matches(r.path, d.path)) row = &r;
    if (!row) {
      ADD_FAILURE() << "dataset " << d.path << " of the " << kind << " is not in docs/file-format.md";
      continue;
    }
    EXPECT_EQ(d.type, row->type) << d.path << ": the doc's type";
    // "[n]...": the shape of the run's dataset of that name
    if (row->shape.find("...") == std::string::npos) {
      EXPECT_EQ(d.rank, rank_of(row->shape)) << d.path << ": the doc's shape " << row->shape;
    }
    const std::string unit = row->unit == "-" ? "" : row->unit;
    if (unit != "*") {
      EXPECT_EQ(d.unit, unit) << d.path << ": the doc's unit";
    }
    if (d.type != "string") {
      EXPECT_TRUE(d.has_description) << d.path << " has no description";
      if (row->path.rfind("/ensemble/values", 0) != 0) {
        EXPECT_FALSE(d.unit.empty()) << d.path << " has no unit";
      }
    }
  }
  for (const Attribute& a : c.attributes) {
    bool listed = false;
    for (const AttributeRow& r : doc.attributes) listed = listed || (matches(r.name, a.name) && matches(r.on, a.on));
    EXPECT_TRUE(listed) << "attribute " << a.name << " of " << a.on << " (" << kind
                        << ") is not in an Attribute table of docs/file-format.md";
  }
}

// ---- the files --------------------------------------------------------------------

fs::path scratch() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("granmix_file_format_" + std::to_string(getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

// A short run of `config` with snapshots and every optional part: the VACF
// (with the paper's form) and, steered halfway, a parameter log.
fs::path run_file(const std::string& name, const std::vector<std::string>& overrides) {
  std::vector<std::string> all = {"system.particles=300",   "run.relax_time=2",     "run.time=6",
                                  "run.sample_interval=0.5", "run.snapshot_interval=2", "vacf.waiting_times=[1, 2]",
                                  "profiles.bins=6"};
  all.insert(all.end(), overrides.begin(), overrides.end());
  const io::Config config = io::load_config(std::string(GRANMIX_ASSETS_DIR) + "/quick.toml", all);
  Simulation sim(config.spec);
  sim.advance_to(3.0);
  sim.set_restitution(std::vector<double>(config.spec.system.restitution.size(), 0.85));
  sim.advance_to(config.spec.run.time);
  const fs::path out = scratch() / (name + ".h5");
  io::write_run(out, io::make_run_output(sim, config.resolved_toml, 0.5));
  return out;
}

TEST(FileFormat, EveryPartOfAVibratedRunsFileIsDocumented) {
  expect_documented(run_file("vibrated", {"system.gravity=0.2"}), "Run file");
}

TEST(FileFormat, EveryPartOfAPeriodicRunsFileIsDocumented) {
  expect_documented(run_file("periodic", {"system.boundary=\"periodic\""}), "Run file");
}

// Rough spheres add their rotation to the observables and the frames.
TEST(FileFormat, EveryPartOfARoughSpheresRunsFileIsDocumented) {
  const fs::path file = run_file("rough", {"collisions.tangential_restitution=0.5"});
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GT(H5Lexists(f, "/particles/all/angular_velocity", H5P_DEFAULT), 0) << "the run is not rough";
  H5Fclose(f);
  expect_documented(file, "Run file");
}

TEST(FileFormat, EveryPartOfAnEnsembleFileIsDocumented) {
  const std::vector<fs::path> runs = {run_file("replica-0", {"run.seed=1"}), run_file("replica-1", {"run.seed=2"})};
  io::EnsembleOutput e;
  e.campaign_text = "# a campaign\n";
  e.keys = {"collisions.restitution"};
  e.replicas = 2;
  e.seeds = {1, 2};
  io::EnsemblePoint p = campaign::aggregate_runs(runs);
  p.label = "restitution=0.9";
  p.value_text = {"0.9"};
  p.values = {0.9};
  p.seeds = e.seeds;
  p.files = {"runs/restitution=0.9/replica-0.h5", "runs/restitution=0.9/replica-1.h5"};
  p.config_text = io::read_config_text(runs[0]);
  e.points.push_back(p);
  const fs::path out = scratch() / "ensemble.h5";
  io::write_ensemble(out, e);
  expect_documented(out, "Ensemble file");
}

}  // namespace
}  // namespace granmix
