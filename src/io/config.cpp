// TOML configuration -> Spec. See config.hpp; the keys are the table in
// config_keys.cpp.
#include "io/config.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <system_error>

#include "io/config_keys.hpp"
#include "io/spelling.hpp"
#include "io/toml_text.hpp"

namespace granmix::io {

namespace {

using config_table::Key;
using config_table::keys_of;
using config_table::sections;

// [ensemble] takes any key: the campaign command reads it (campaign/plan.cpp).
constexpr std::string_view kEnsemble = "ensemble";

bool is_section(std::string_view name) {
  return name == kEnsemble || std::find(sections().begin(), sections().end(), name) != sections().end();
}

bool section_has(std::string_view section, std::string_view key) {
  if (section == kEnsemble) return true;
  const auto list = keys_of(section);
  return std::any_of(list.begin(), list.end(), [&](const Key* k) { return k->name == key; });
}

// ---------------------------------------------------------------------------
// Suggestions for a mistyped name.

bool close_enough(std::string_view typed, std::string_view known, std::size_t dist) {
  const std::size_t limit = std::max<std::size_t>(1, std::min(typed.size(), known.size()) / 3);
  return dist <= limit;
}

// How a suggested key is spelled: bare inside a [[species]] block, with its
// section elsewhere.
std::string key_as_suggested(const Key& k, bool inside_species) {
  if (k.section == "species") return inside_species ? std::string(k.name) : "species[i]." + std::string(k.name);
  return k.path();
}

// " (did you mean 'run.seed'?)" or "".
std::string suggest_key(std::string_view section, std::string_view key) {
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const Key* k : keys_of(section)) {
    const std::size_t d = edit_distance(key, k->name);
    if (d < best_d && close_enough(key, k->name, d)) {
      best_d = d;
      best = key_as_suggested(*k, true);
    }
  }
  if (best.empty()) {
    // The right key in the wrong section ([run] waiting_times), or a near miss there.
    for (const Key& k : config_table::keys()) {
      const std::size_t d = edit_distance(key, k.name);
      if (d < best_d && (d == 0 || close_enough(key, k.name, d))) {
        best_d = d;
        best = key_as_suggested(k, false);
      }
    }
  }
  return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

std::string suggest_section(std::string_view name) {
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  std::vector<std::string> all = sections();
  all.emplace_back(kEnsemble);
  for (const std::string& s : all) {
    const std::size_t d = edit_distance(name, s);
    if (d < best_d && close_enough(name, s, d)) {
      best_d = d;
      best = s;
    }
  }
  if (!best.empty()) return " (did you mean [" + std::string(best == "species" ? "[species]" : best) + "]?)";
  // A key written at the top level, outside its section.
  return suggest_key("", name);
}

// ---------------------------------------------------------------------------
// Text helpers.

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return std::string(s.substr(b, e - b + 1));
}

std::string one_line(std::string_view s) {
  std::string out(s);
  std::replace(out.begin(), out.end(), '\n', ' ');
  std::replace(out.begin(), out.end(), '\r', ' ');
  return out;
}

// ---------------------------------------------------------------------------
// Paths such as "species[1].mass" or "collisions.restitution[0][1]".

struct PathPart {
  std::string key;  // empty for an index
  std::size_t index = 0;
};

std::vector<PathPart> split_path(std::string_view path) {
  std::vector<PathPart> parts;
  std::size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '.') {
      ++i;
    } else if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string_view::npos) return {};
      std::size_t idx = 0;
      auto r = std::from_chars(path.data() + i + 1, path.data() + close, idx);
      if (r.ec != std::errc{} || r.ptr != path.data() + close) return {};
      parts.push_back({"", idx});
      i = close + 1;
    } else {
      const std::size_t end = path.find_first_of(".[", i);
      const std::size_t stop = end == std::string_view::npos ? path.size() : end;
      parts.push_back({std::string(path.substr(i, stop - i)), 0});
      i = stop;
    }
  }
  return parts;
}

// The parts written out again: "section.key" or "section[i].key".
std::string spelled(const std::vector<PathPart>& parts) {
  std::string out;
  for (const PathPart& part : parts) {
    if (part.key.empty()) out += "[" + std::to_string(part.index) + "]";
    else out += (out.empty() ? "" : ".") + part.key;
  }
  return out;
}

// The path without its last component ("species[1].mass" -> "species[1]").
std::string parent_path(std::string_view path) {
  const std::size_t p = path.find_last_of(".[");
  return p == std::string_view::npos ? std::string() : std::string(path.substr(0, p));
}

const toml::node* lookup(const toml::table& root, std::string_view path) {
  const toml::node* n = &root;
  for (const PathPart& part : split_path(path)) {
    if (!part.key.empty()) {
      const toml::table* t = n->as_table();
      if (!t) return nullptr;
      n = t->get(part.key);
    } else {
      const toml::array* a = n->as_array();
      if (!a || part.index >= a->size()) return nullptr;
      n = a->get(part.index);
    }
    if (!n) return nullptr;
  }
  return n;
}

// ---------------------------------------------------------------------------

// The key of a --set: section.key, or species[i].key.
struct OverrideKey {
  std::string section, leaf;
  std::optional<std::size_t> index;  // species[i]
  std::string path() const {
    return index ? section + "[" + std::to_string(*index) + "]." + leaf : section + "." + leaf;
  }
};

class Loader {
 public:
  explicit Loader(std::string source) : source_(std::move(source)) {}

  Config load(std::string_view text, const std::vector<std::string>& overrides);

 private:
  // Location prefix for a path: "file:line", "--set k=v", or "file", and a
  // sort key (file lines first, in order; then the file; then overrides).
  struct Location {
    std::string text;
    std::uint64_t order;
  };
  Location where(const std::string& path) const;
  void error(const std::string& path, const std::string& message) {
    Location w = where(path);
    errors_.push_back({w.order, w.text + ": " + message});
  }
  void override_error(const std::string& message) {
    errors_.push_back({kOverrideOrder, message});
  }
  void throw_if_errors() {
    if (errors_.empty()) return;
    std::stable_sort(errors_.begin(), errors_.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<std::string> lines;
    for (auto& e : errors_) lines.push_back(std::move(e.second));
    throw ConfigError(std::move(lines));
  }
  static constexpr std::uint64_t kFileOrder = std::uint64_t{1} << 40;
  static constexpr std::uint64_t kOverrideOrder = std::uint64_t{1} << 41;

  // Each returns nullopt (or nullptr) after reporting the problem with `shown`.
  void apply_override(const std::string& text);
  std::optional<OverrideKey> override_key(const std::string& key, const std::string& shown);
  std::optional<toml::table> override_value(const std::string& value, const std::string& shown);
  toml::table* override_target(const OverrideKey& key, const std::string& shown);
  // A --set of the plate or the lid in a periodic box would be ignored: say so.
  void refuse_overrides_without_effect(const Spec& spec);
  void check_keys();
  void check_species_keys(const toml::node& species);
  void check_section_keys(const std::string& name, const toml::table& section);
  Spec convert();
  void read_species(Spec& spec, const config_table::ValueReader& in);

  std::string source_;
  toml::table root_;
  std::map<std::string, std::string> overridden_;  // path -> "--set" text
  std::vector<std::string> override_texts_;
  std::vector<std::pair<std::uint64_t, std::string>> errors_;
};

Loader::Location Loader::where(const std::string& path) const {
  // An override first, at any depth: the nodes of a --set value carry line
  // numbers of their own one-line document, not of the file.
  for (std::string p = path; !p.empty(); p = parent_path(p)) {
    if (auto it = overridden_.find(p); it != overridden_.end()) return {"--set " + it->second, kOverrideOrder};
  }
  // A problem of a whole table or array ("species fractions must sum to 1")
  // that an override inside it changed: the override, not the file's line.
  for (const auto& [p, text] : overridden_) {
    if (p.size() > path.size() && p.starts_with(path) && (p[path.size()] == '.' || p[path.size()] == '['))
      return {"--set " + text, kOverrideOrder};
  }
  for (std::string p = path; !p.empty(); p = parent_path(p)) {
    if (const toml::node* n = lookup(root_, p); n && n->source().begin.line > 0)
      return {source_ + ":" + std::to_string(n->source().begin.line), n->source().begin.line};
  }
  return {source_, kFileOrder};
}

// The default species as [[species]] tables, for a --set species[i].key on
// a config that gives none.
toml::array default_species_array() {
  const Spec defaults = default_binary_spec();
  toml::array arr;
  for (std::size_t i = 0; i < defaults.system.species.size(); ++i) {
    toml::table t;
    for (const Key* k : keys_of("species")) k->write(defaults, i, t);
    arr.push_back(std::move(t));
  }
  return arr;
}

void Loader::apply_override(const std::string& text) {
  const std::string shown = one_line(text);
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) {
    override_error("--set " + shown + ": expected the form section.key=value");
    return;
  }
  const std::optional<OverrideKey> key = override_key(trim(std::string_view(text).substr(0, eq)), shown);
  if (!key) return;
  std::optional<toml::table> parsed = override_value(trim(std::string_view(text).substr(eq + 1)), shown);
  if (!parsed) return;
  toml::table* target = override_target(*key, shown);
  if (!target) return;
  parsed->get("v")->visit([&](auto&& concrete) { target->insert_or_assign(key->leaf, std::move(concrete)); });
  overridden_[key->path()] = shown;
}

std::optional<OverrideKey> Loader::override_key(const std::string& key, const std::string& shown) {
  auto fail = [&](const std::string& msg) {
    override_error("--set " + shown + ": " + msg);
    return std::nullopt;
  };
  const std::vector<PathPart> parts = split_path(key);
  const bool indexed =
      parts.size() == 3 && !parts[0].key.empty() && parts[1].key.empty() && !parts[2].key.empty();
  const bool plain = parts.size() == 2 && !parts[0].key.empty() && !parts[1].key.empty();
  // "system..particles" and ".system.particles" split into the same parts
  // as "system.particles": the parts must spell the key exactly
  if ((!plain && !indexed) || spelled(parts) != key)
    return fail("expected the form section.key=value (or species[i].key=value), got key '" + key + "'");
  OverrideKey k{parts[0].key, parts.back().key, std::nullopt};
  if (indexed) k.index = parts[1].index;
  if (!is_section(k.section)) return fail("unknown section '" + k.section + "'" + suggest_section(k.section));
  if ((k.section == "species") != k.index.has_value())
    return fail(k.section == "species"
                    ? "species keys are set per species: species[i]." + k.leaf + "=value"
                    : "'" + k.section + "' is not an array; use " + k.section + "." + k.leaf + "=value");
  if (!section_has(k.section, k.leaf)) return fail("unknown key '" + key + "'" + suggest_key(k.section, k.leaf));
  return k;
}

// The value as the one-key table {v = value}: TOML, or a bare word taken as
// a string (`--set system.boundary=periodic`).
std::optional<toml::table> Loader::override_value(const std::string& value, const std::string& shown) {
  auto fail = [&](const std::string& msg) {
    override_error("--set " + shown + ": " + msg);
    return std::nullopt;
  };
  if (value.empty()) return fail("missing value after '='");
  toml::table parsed;
  try {
    const std::string doc = "v = " + value + "\n";
    parsed = toml::parse(std::string_view(doc), std::string_view("--set"));
  } catch (const toml::parse_error&) {
    const bool bare = std::all_of(value.begin(), value.end(), [](unsigned char c) {
      return std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '+';
    });
    if (!bare) return fail("the value '" + one_line(value) + "' is not valid TOML (quote strings, e.g. \"text\")");
    parsed = toml::table{};
    parsed.insert("v", value);
  }
  if (parsed.size() != 1 || !parsed.get("v")) return fail("the value '" + one_line(value) + "' must be a single TOML value");
  return parsed;
}

// The table the key goes into: the section (made if absent), or species[i]
// (the default species made if the config gives none).
toml::table* Loader::override_target(const OverrideKey& key, const std::string& shown) {
  auto fail = [&](const std::string& msg) {
    override_error("--set " + shown + ": " + msg);
    return nullptr;
  };
  if (!key.index) {
    if (!root_.get(key.section)) root_.insert(key.section, toml::table{});
    toml::table* t = root_.get(key.section)->as_table();
    return t ? t : fail("'" + key.section + "' in the config is not a table");
  }
  if (!root_.get("species")) root_.insert("species", default_species_array());
  toml::array* arr = root_.get("species")->as_array();
  if (!arr) return fail("the config's species is not an array of tables ([[species]])");
  if (*key.index >= arr->size())
    return fail("there " + std::string(arr->size() == 1 ? "is" : "are") + " only " + std::to_string(arr->size()) +
                " species (species[0] .. species[" + std::to_string(arr->size() == 0 ? 0 : arr->size() - 1) + "])");
  toml::table* t = arr->get(*key.index)->as_table();
  return t ? t : fail("species[" + std::to_string(*key.index) + "] in the config is not a table");
}

void Loader::check_keys() {
  for (auto&& [k, v] : root_) {
    const std::string name(k.str());
    if (!is_section(name)) {
      if (v.is_table())
        error(name, "unknown section [" + name + "]" + suggest_section(name));
      else
        error(name, "unknown key '" + name + "'" + suggest_section(name));
    } else if (name == "species") {
      check_species_keys(v);
    } else if (const toml::table* t = v.as_table()) {
      check_section_keys(name, *t);
    } else {
      error(name, "'" + name + "' must be a section ([" + name + "]), got " + describe(v));
    }
  }
}

void Loader::check_species_keys(const toml::node& species) {
  const toml::array* arr = species.as_array();
  if (!arr) {
    error("species", "species must be an array of tables ([[species]] sections), got " + describe(species));
    return;
  }
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const std::string ipath = "species[" + std::to_string(i) + "]";
    const toml::table* t = arr->get(i)->as_table();
    if (!t) {
      error(ipath, ipath + " must be a table, got " + describe(*arr->get(i)));
      continue;
    }
    for (auto&& [sk, sv] : *t) {
      const std::string key(sk.str());
      if (!section_has("species", key))
        error(ipath + "." + key, "unknown key '" + key + "' in " + ipath + suggest_key("species", key));
    }
  }
}

void Loader::check_section_keys(const std::string& name, const toml::table& section) {
  for (auto&& [sk, sv] : section) {
    const std::string key(sk.str());
    if (!section_has(name, key))
      error(name + "." + key, "unknown key '" + name + "." + key + "'" + suggest_key(name, key));
  }
}

// The species first (the restitution keys take their count), then every
// other key of the table that the config gives. A key left out keeps
// default_binary_spec()'s value.
Spec Loader::convert() {
  Spec spec = default_binary_spec();
  const config_table::ValueReader in([this](const std::string& path, const std::string& message) { error(path, message); });
  const double default_e = spec.system.restitution.empty() ? 0.9 : spec.system.restitution.front();
  read_species(spec, in);
  const std::size_t S = spec.system.species.size();
  spec.system.restitution.assign(S * S, default_e);
  for (const Key& k : config_table::keys()) {
    if (k.section == "species") continue;
    const toml::node* section = root_.get(k.section);
    const toml::table* t = section ? section->as_table() : nullptr;
    if (const toml::node* v = t ? t->get(k.name) : nullptr) k.read(in, *v, k.path(), spec, 0);
  }
  return spec;
}

// [[species]] blocks, when given, replace the paper's pair. Fractions are
// given for every species or for none (then equal).
void Loader::read_species(Spec& spec, const config_table::ValueReader& in) {
  const toml::node* n = root_.get("species");
  const toml::array* arr = n ? n->as_array() : nullptr;
  if (!arr) return;
  // check_keys() has made sure that every element is a table.
  std::vector<SpeciesSpec>& species = spec.system.species;
  species.assign(arr->size(), SpeciesSpec{});
  std::size_t with_fraction = 0;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    species[i].name = config_table::default_species_name(i);
    const toml::table* t = arr->get(i)->as_table();
    const std::string prefix = "species[" + std::to_string(i) + "].";
    for (const Key* k : keys_of("species"))
      if (const toml::node* v = t->get(k->name)) k->read(in, *v, prefix + std::string(k->name), spec, i);
    if (t->get("fraction")) ++with_fraction;
  }
  if (with_fraction == 0) {
    for (SpeciesSpec& sp : species) sp.fraction = 1.0 / static_cast<double>(species.size());
    return;
  }
  if (with_fraction == species.size()) return;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    if (!arr->get(i)->as_table()->get("fraction"))
      error("species[" + std::to_string(i) + "]",
            "species[" + std::to_string(i) +
                "].fraction is missing: give a fraction for every species, or for none (equal fractions)");
  }
}

void Loader::refuse_overrides_without_effect(const Spec& spec) {
  if (spec.system.boundary != Boundary::periodic) return;
  for (const auto& [path, text] : overridden_) {
    for (const std::string section : {"base", "lid"}) {
      if (path == section || path.starts_with(section + "."))
        error(path, path + " has no effect with system.boundary = \"periodic\" (no plate and no lid)");
    }
  }
}

Config Loader::load(std::string_view text, const std::vector<std::string>& overrides) {
  try {
    root_ = toml::parse(text, std::string_view(source_));
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw ConfigError({source_ + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) +
                       ": TOML syntax error: " + std::string(e.description())});
  }
  for (const std::string& o : overrides) {
    apply_override(o);
    override_texts_.push_back(one_line(o));
  }
  throw_if_errors();
  check_keys();
  throw_if_errors();
  Config cfg;
  cfg.spec = convert();
  refuse_overrides_without_effect(cfg.spec);
  throw_if_errors();

  for (const std::string& problem : validate(cfg.spec)) {
    // Each message starts with the field it is about ("species[1].mass must
    // ...", "vacf.waiting_times: ..."): place it at that key's line.
    const std::size_t end = problem.find_first_of(" :=");
    error(problem.substr(0, end), problem);
  }
  throw_if_errors();

  std::string header = "# granmix resolved configuration: every value this run used.\n";
  header += "# source: " + one_line(source_) + "\n";
  for (const std::string& o : override_texts_) header += "# --set " + o + "\n";
  cfg.resolved_toml = to_toml(cfg.spec, header);
  if (const toml::node* e = root_.get("ensemble")) {
    std::ostringstream os;
    os << *e->as_table() << "\n";
    cfg.ensemble_toml = os.str();
  }
  cfg.source = source_;
  return cfg;
}

std::string join_lines(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) s += "\n";
    s += v[i];
  }
  return s;
}

}  // namespace

ProblemList::ProblemList(std::vector<std::string> problems)
    : std::runtime_error(join_lines(problems)), problems_(std::move(problems)) {}

Config load_config_string(std::string_view text, const std::vector<std::string>& overrides,
                          std::string_view source_name) {
  Loader loader{std::string(source_name)};
  return loader.load(text, overrides);
}

Config load_config(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::exists(file, ec))
    throw ConfigError({"cannot read config '" + name + "': no such file"});
  if (std::filesystem::is_directory(file, ec))
    throw ConfigError({"cannot read config '" + name + "': it is a directory"});
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError({"cannot read config '" + name + "': permission denied or unreadable"});
  // Read at most a little more than the largest sensible config, so that
  // /dev/zero or a data file given by mistake is refused, not read forever.
  constexpr std::size_t kMaxConfigBytes = 1 << 20;
  std::string text(kMaxConfigBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw ConfigError({"cannot read config '" + name + "': read error"});
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxConfigBytes)
    throw ConfigError({"cannot read config '" + name + "': larger than 1 MB, so not a config file"});
  // An empty file is more often a failed write or a wrong name than a wish
  // for the built-in defaults, which a line `[system]` alone still asks for.
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw ConfigError({"config '" + name + "' is empty (" + (text.empty() ? "0 bytes" : "blank space only") +
                       "): give the keys to change (assets/quick.toml is an example), or a line [system] alone "
                       "to run the built-in defaults"});
  return load_config_string(text, overrides, name);
}

// The sections in the table's order, each key in its row's order, each value
// formatted by toml++ (toml_text); a [[species]] block per species.
std::string to_toml(const Spec& spec, std::string_view header) {
  std::ostringstream o;
  o << header;
  if (!header.empty() && header.back() != '\n') o << "\n";
  auto write_section = [&](const std::string& section, std::size_t species) {
    o << (section == "species" ? "\n[[species]]\n" : "\n[" + section + "]\n");
    for (const Key* k : keys_of(section)) {
      toml::table value;
      k->write(spec, species, value);
      const std::string note = k->note ? k->note(spec) : "";
      if (const toml::node* v = value.get(k->name))
        o << k->name << " = " << toml_text(*v) << (note.empty() ? "" : "  # " + note) << "\n";
      else if (!note.empty())
        o << "# " << note << "\n";
    }
  };
  for (const std::string& section : sections()) {
    if (section != "species")
      write_section(section, 0);
    else
      for (std::size_t i = 0; i < spec.system.species.size(); ++i) write_section(section, i);
  }
  return o.str();
}

const std::vector<std::string>& known_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const Key& key : config_table::keys()) k.push_back(key.path());
    k.push_back("ensemble.*");
    return k;
  }();
  return keys;
}

}  // namespace granmix::io
