// The config table. See config_keys.hpp.
#include "io/config_keys.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>
#include <type_traits>
#include <utility>

#include "io/toml_text.hpp"

namespace granmix::io::config_table {

// ---- typed reads ----------------------------------------------------------------

std::optional<double> ValueReader::number(const toml::node& n, const std::string& path) const {
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  if (const auto* f = n.as_floating_point()) return f->get();
  error(path, path + " must be a number, got " + describe(n));
  return std::nullopt;
}

std::optional<std::int64_t> ValueReader::integer(const toml::node& n, const std::string& path) const {
  if (const auto* i = n.as_integer()) return i->get();
  if (const auto* f = n.as_floating_point()) {
    const double x = f->get();
    if (std::isfinite(x) && x == std::floor(x) && std::abs(x) < 9.2e18) return static_cast<std::int64_t>(x);
  }
  if (const auto* s = n.as_string()) {  // digits TOML could not hold (a --set value): an integer, but too large
    const std::string& text = s->get();
    std::int64_t unused = 0;
    const char* first = text.data() + (text.starts_with('+') ? 1 : 0);
    const auto [end, ec] = std::from_chars(first, text.data() + text.size(), unused);
    if (ec == std::errc::result_out_of_range && end == text.data() + text.size()) {
      error(path, path + " must be an integer from -9223372036854775808 to 9223372036854775807 (got " + text + ")");
      return std::nullopt;
    }
  }
  error(path, path + " must be an integer, got " + describe(n));
  return std::nullopt;
}

std::optional<std::string> ValueReader::string(const toml::node& n, const std::string& path) const {
  if (const auto* s = n.as_string()) return s->get();
  error(path, path + " must be a string, got " + describe(n));
  return std::nullopt;
}

std::optional<std::vector<double>> ValueReader::number_array(const toml::node& n, const std::string& path) const {
  const toml::array* a = n.as_array();
  if (!a) {
    error(path, path + " must be an array of numbers, got " + describe(n));
    return std::nullopt;
  }
  std::vector<double> out;
  bool ok = true;
  for (std::size_t i = 0; i < a->size(); ++i) {
    if (auto x = number(*a->get(i), path + "[" + std::to_string(i) + "]"))
      out.push_back(*x);
    else
      ok = false;
  }
  if (!ok) return std::nullopt;
  return out;
}

namespace {

// ---- where a value lives ----------------------------------------------------------

// A chain of members from the Spec (&Spec::system, &SystemSpec::gravity) ...
template <class... Members>
auto in_spec(Members... members) {
  return [=](auto& spec, std::size_t) -> auto& { return (spec .* ... .* members); };
}

// ... or a member of species i.
template <class Member>
auto in_species(Member member) {
  return [=](auto& spec, std::size_t i) -> auto& { return spec.system.species[i].*member; };
}

template <class At>
using ValueType = std::remove_cvref_t<decltype(std::declval<At>()(std::declval<Spec&>(), 0))>;

toml::array as_array(const std::vector<double>& v) {
  toml::array a;
  for (double x : v) a.push_back(x);
  return a;
}

std::string quoted_list(const std::vector<std::string_view>& words) {
  std::string s;
  for (std::size_t i = 0; i < words.size(); ++i)
    s += (i == 0 ? "" : i + 1 == words.size() ? " or " : ", ") + toml_text(words[i]);
  return s;
}

// ---- kinds of keys -------------------------------------------------------------

Key make_key(Names names) { return Key{names, {}, {}, {}}; }

// A value read by one of ValueReader's typed reads and stored as it is.
template <auto Read, class At>
Key plain(Names names, At at) {
  Key k = make_key(names);
  k.read = [at](const ValueReader& in, const toml::node& v, const std::string& path, Spec& s, std::size_t i) {
    if (auto x = (in.*Read)(v, path)) at(s, i) = *x;
  };
  k.write = [at, name = names.name](const Spec& s, std::size_t i, toml::table& out) {
    out.insert_or_assign(name, at(s, i));
  };
  return k;
}

template <class At>
Key number(Names names, At at) {
  return plain<&ValueReader::number>(names, at);
}

template <class At>
Key text(Names names, At at) {
  return plain<&ValueReader::string>(names, at);
}

// A whole number of at least zero (a count, a seed); a negative one is
// refused as "must be <floor>".
template <class At>
Key whole(Names names, std::string_view floor, At at) {
  Key k = make_key(names);
  k.read = [at, floor](const ValueReader& in, const toml::node& v, const std::string& path, Spec& s,
                       std::size_t i) {
    if (auto x = in.integer(v, path)) {
      if (*x < 0)
        in.error(path, path + " must be " + std::string(floor) + " (got " + std::to_string(*x) + ")");
      else
        at(s, i) = static_cast<ValueType<At>>(*x);
    }
  };
  k.write = [at, name = names.name](const Spec& s, std::size_t i, toml::table& out) {
    out.insert_or_assign(name, static_cast<std::int64_t>(at(s, i)));
  };
  return k;
}

// An int.
template <class At>
Key integer(Names names, At at) {
  Key k = make_key(names);
  k.read = [at](const ValueReader& in, const toml::node& v, const std::string& path, Spec& s, std::size_t i) {
    if (auto x = in.integer(v, path)) {
      if (*x < std::numeric_limits<int>::min() || *x > std::numeric_limits<int>::max())
        in.error(path, path + " is out of range (got " + std::to_string(*x) + ")");
      else
        at(s, i) = static_cast<int>(*x);
    }
  };
  k.write = [at, name = names.name](const Spec& s, std::size_t i, toml::table& out) {
    out.insert_or_assign(name, static_cast<std::int64_t>(at(s, i)));
  };
  return k;
}

template <class E>
std::string_view first_word(const std::vector<std::pair<std::string_view, E>>& words, E value) {
  for (const auto& [w, v] : words)
    if (v == value) return w;
  return "";
}

// One of a few words naming an enum value. A later word for a value already
// named is an alias: accepted, not written, not listed in the message.
template <class E, class At>
Key choice(Names names, std::vector<std::pair<std::string_view, E>> words, At at) {
  Key k = make_key(names);
  k.read = [at, words](const ValueReader& in, const toml::node& v, const std::string& path, Spec& s,
                       std::size_t i) {
    const std::optional<std::string> word = in.string(v, path);
    if (!word) return;
    for (const auto& [w, value] : words)
      if (w == *word) {
        at(s, i) = value;
        return;
      }
    std::vector<std::string_view> listed;
    for (const auto& [w, value] : words)
      if (first_word(words, value) == w) listed.push_back(w);
    in.error(path, path + " must be " + quoted_list(listed) + " (got " + toml_text(*word) + ")");
  };
  k.write = [at, words, name = names.name](const Spec& s, std::size_t i, toml::table& out) {
    out.insert_or_assign(name, first_word(words, at(s, i)));
  };
  return k;
}

// Three numbers (`what` says what they are: "Lx : Ly : Lz").
template <class At>
Key triple(Names names, std::string_view what, At at) {
  Key k = make_key(names);
  k.read = [at, what](const ValueReader& in, const toml::node& v, const std::string& path, Spec& s,
                      std::size_t i) {
    const auto x = in.number_array(v, path);
    if (!x) return;
    if (x->size() != 3)
      in.error(path, path + " must be an array of 3 numbers (" + std::string(what) + "), got " +
                         std::to_string(x->size()));
    else
      at(s, i) = {(*x)[0], (*x)[1], (*x)[2]};
  };
  k.write = [at, name = names.name](const Spec& s, std::size_t i, toml::table& out) {
    const auto& x = at(s, i);
    out.insert_or_assign(name, as_array({x[0], x[1], x[2]}));
  };
  return k;
}

// A list of numbers, or one number for a list of one.
template <class At>
Key numbers(Names names, At at) {
  Key k = make_key(names);
  k.read = [at](const ValueReader& in, const toml::node& v, const std::string& path, Spec& s, std::size_t i) {
    if (v.is_number()) {
      if (auto x = in.number(v, path)) at(s, i) = {*x};
    } else if (auto x = in.number_array(v, path)) {
      at(s, i) = *x;
    }
  };
  k.write = [at, name = names.name](const Spec& s, std::size_t i, toml::table& out) {
    out.insert_or_assign(name, as_array(at(s, i)));
  };
  return k;
}

// ---- the two restitution keys -----------------------------------------------------

// collisions.restitution and collisions.tangential_restitution: one number
// for every pair, like-pair values (unlike pairs the mean), or the full S x S
// matrix, read into `member` of the system.
void read_pair_matrix(const ValueReader& in, const toml::node& v, const std::string& p, Spec& spec,
                      std::vector<double> SystemSpec::*member) {
  SystemSpec& sys = spec.system;
  const std::size_t S = sys.species.size();
  std::vector<double>& target = sys.*member;
  if (v.is_number()) {
    if (auto e = in.number(v, p)) target.assign(S * S, *e);
    return;
  }
  const toml::array* a = v.as_array();
  if (!a) {
    in.error(p, p + " must be a number, an array of like-pair values, or a matrix, got " + describe(v));
    return;
  }
  const bool matrix = !a->empty() && std::all_of(a->begin(), a->end(), [](const toml::node& x) { return x.is_array(); });
  if (!matrix) {
    if (auto like = in.number_array(v, p)) {
      if (like->size() != S)
        in.error(p, p + " has " + std::to_string(like->size()) + " like-pair values but there are " +
                        std::to_string(S) + " species (give one per species, a single number, or a full matrix)");
      else
        target = restitution_from_like(*like);
    }
    return;
  }
  if (a->size() != S) {
    in.error(p, p + " must be a " + std::to_string(S) + " x " + std::to_string(S) + " matrix for " +
                    std::to_string(S) + " species, got " + std::to_string(a->size()) + " rows");
    return;
  }
  std::vector<double> m;
  bool ok = true;
  for (std::size_t i = 0; i < S; ++i) {
    const std::string rp = p + "[" + std::to_string(i) + "]";
    const auto row = in.number_array(*a->get(i), rp);
    if (row && row->size() != S)
      in.error(rp, rp + " must have " + std::to_string(S) + " entries, got " + std::to_string(row->size()));
    if (row && row->size() == S)
      m.insert(m.end(), row->begin(), row->end());
    else
      ok = false;
  }
  if (ok) target = m;
}

void read_pair_restitution(const ValueReader& in, const toml::node& v, const std::string& p, Spec& spec,
                           std::size_t) {
  read_pair_matrix(in, v, p, spec, &SystemSpec::restitution);
}

// The matrix as rows (a spec whose matrix does not fit its species, which
// validate() refuses, is written as the flat list it holds).
toml::array matrix_rows(const std::vector<double>& matrix, std::size_t S) {
  if (matrix.size() != S * S) return as_array(matrix);
  toml::array rows;
  for (std::size_t i = 0; i < S; ++i)
    rows.push_back(as_array({matrix.begin() + static_cast<std::ptrdiff_t>(i * S),
                             matrix.begin() + static_cast<std::ptrdiff_t>((i + 1) * S)}));
  return rows;
}

void write_pair_restitution(const Spec& spec, std::size_t, toml::table& out) {
  out.insert_or_assign("restitution", matrix_rows(spec.system.restitution, spec.system.species.size()));
}

// One value for every entry (or none given, for -1) is written as that number.
template <class Write>
void write_one_or_all(const std::vector<double>& values, double none, Write&& write_all, const char* name,
                      toml::table& out) {
  if (values.empty() || std::all_of(values.begin(), values.end(), [&](double x) { return x == values.front(); }))
    out.insert_or_assign(name, values.empty() ? none : values.front());
  else
    write_all();
}

void read_tangential_restitution(const ValueReader& in, const toml::node& v, const std::string& p, Spec& spec,
                                 std::size_t) {
  read_pair_matrix(in, v, p, spec, &SystemSpec::tangential_restitution);
}

void write_tangential_restitution(const Spec& spec, std::size_t, toml::table& out) {
  const SystemSpec& sys = spec.system;
  write_one_or_all(sys.tangential_restitution, -1.0, [&] {
    out.insert_or_assign("tangential_restitution", matrix_rows(sys.tangential_restitution, sys.species.size()));
  }, "tangential_restitution", out);
}

// base.restitution: one number for every species, or one per species; left
// out, each species meets the plate with its like-pair restitution.
// A per-species plate value: one number for every species, or one each.
void read_per_species(const ValueReader& in, const toml::node& v, const std::string& p, Spec& spec,
                      std::vector<double>& e) {
  if (v.is_number()) {
    if (auto x = in.number(v, p)) e.assign(spec.system.species.size(), *x);
  } else if (auto x = in.number_array(v, p)) {
    e = *x;
  }
}

void read_plate_restitution(const ValueReader& in, const toml::node& v, const std::string& p, Spec& spec,
                            std::size_t) {
  read_per_species(in, v, p, spec, spec.system.base.restitution);
}

// base.tangential_restitution: one number or one per species; left out, -1.
void read_plate_tangential(const ValueReader& in, const toml::node& v, const std::string& p, Spec& spec,
                           std::size_t) {
  read_per_species(in, v, p, spec, spec.system.base.tangential_restitution);
}

void write_plate_tangential(const Spec& spec, std::size_t, toml::table& out) {
  const std::vector<double>& beta = spec.system.base.tangential_restitution;
  write_one_or_all(beta, -1.0, [&] { out.insert_or_assign("tangential_restitution", as_array(beta)); },
                   "tangential_restitution", out);
}

// With the viscoelastic model the constant coefficients are not used.
std::string constant_restitution_note(const Spec& spec) {
  return spec.system.restitution_model == RestitutionModel::viscoelastic
             ? "unused: collisions.restitution_model = \"viscoelastic\""
             : "";
}

void write_plate_restitution(const Spec& spec, std::size_t, toml::table& out) {
  if (!spec.system.base.restitution.empty()) out.insert_or_assign("restitution", as_array(spec.system.base.restitution));
}

std::string plate_restitution_note(const Spec& spec) {
  const SystemSpec& sys = spec.system;
  if (const std::string unused = constant_restitution_note(spec); !unused.empty()) return unused;
  if (!sys.base.restitution.empty()) return "";
  std::string note = "restitution omitted: e_w = e_aa for each species";
  const std::size_t S = sys.species.size();
  if (S > 0 && sys.restitution.size() == S * S) {
    std::vector<double> diagonal;
    for (std::size_t a = 0; a < S; ++a) diagonal.push_back(sys.restitution[a * S + a]);
    note += " (now " + toml_text(as_array(diagonal)) + ")";
  }
  return note;
}

// base.rest_speed: written only when the config sets it; left out, the
// engine derives it (rest_speed_of).
void read_rest_speed(const ValueReader& in, const toml::node& v, const std::string& p, Spec& spec, std::size_t) {
  if (auto x = in.number(v, p)) spec.system.base.rest_speed = *x;
}

void write_rest_speed(const Spec& spec, std::size_t, toml::table& out) {
  if (spec.system.base.rest_speed) out.insert_or_assign("rest_speed", *spec.system.base.rest_speed);
}

std::string rest_speed_note(const Spec& spec) {
  if (spec.system.base.rest_speed) return "";
  const double v = rest_speed_of(spec.system);
  if (v == 0.0) return "rest_speed omitted: 0, no grain rides the plate (it needs gravity, the moving plate and smooth spheres)";
  return "rest_speed omitted: (g + A omega^2) tc = " + toml_text(v);
}

Key with_note(Key k, std::function<std::string(const Spec&)> note) {
  k.note = std::move(note);
  return k;
}

Key custom(Names names, decltype(Key::read) read, decltype(Key::write) write) {
  Key k = make_key(names);
  k.read = std::move(read);
  k.write = std::move(write);
  return k;
}

}  // namespace

// ---- the table ------------------------------------------------------------------
//
// Units: lengths in diameters sigma (the largest), masses in m_A, energies in
// the initial temperature T0, time in sigma sqrt(m_A / T0) (docs/model.md).

const std::vector<Key>& keys() {
  using S = Spec;
  using Sys = SystemSpec;
  using R = RunSpec;
  using Sp = SpeciesSpec;
  static const std::vector<Key> table = {
      whole({"system", "particles", "", "N, the number of spheres of all species"}, "at least 1",
            in_spec(&S::system, &Sys::particles)),
      number({"system", "number_density", "1/sigma^3", "n = N / V; fixes the box volume"},
             in_spec(&S::system, &Sys::number_density)),
      triple({"system", "box_aspect", "", "Lx : Ly : Lz; the volume is N / n, the shape this ratio"},
             "Lx : Ly : Lz", in_spec(&S::system, &Sys::box_aspect)),
      choice<Boundary>({"system", "boundary", "", "\"vibrated\" (plate below, lid above) or \"periodic\" in x, y, z"},
                       {{"vibrated", Boundary::vibrated}, {"periodic", Boundary::periodic}},
                       in_spec(&S::system, &Sys::boundary)),
      number({"system", "gravity", "sigma/time^2", "uniform gravity g along -z (vibrated box only)"},
             in_spec(&S::system, &Sys::gravity)),
      with_note(number({"system", "cell_size", "largest diameters", "neighbour-grid cell edge; 0 lets the engine choose"},
                       in_spec(&S::system, &Sys::cell_size)),
                [](const Spec&) { return "0: chosen by the engine"; }),

      text({"species", "name", "", "label used in the output (left out: A, B, C, ...)"}, in_species(&Sp::name)),
      number({"species", "mass", "m_A", "mass of one particle"}, in_species(&Sp::mass)),
      number({"species", "diameter", "sigma", "diameter"}, in_species(&Sp::diameter)),
      number({"species", "fraction", "", "number fraction N_a / N (for every species or for none: equal)"},
             in_species(&Sp::fraction)),
      number({"species", "inertia", "", "q of the moment of inertia I = q m (sigma/2)^2, in (0, 2/3]; 0.4 solid"},
             in_species(&Sp::inertia)),

      with_note(custom({"collisions", "restitution", "",
                        "e in (0, 1]: one number, like-pair values (unlike pairs the mean) or the full matrix"},
                       read_pair_restitution, write_pair_restitution),
                constant_restitution_note),
      custom({"collisions", "tangential_restitution", "",
              "beta in [-1, 1] of rough spheres (-1 smooth, +1 perfectly rough), in the forms of restitution"},
             read_tangential_restitution, write_tangential_restitution),
      choice<RestitutionModel>(
          {"collisions", "restitution_model", "",
           "\"constant\" e, or \"viscoelastic\": e(g_n) from the impact speed, for every contact"},
          {{"constant", RestitutionModel::constant}, {"viscoelastic", RestitutionModel::viscoelastic}},
          in_spec(&S::system, &Sys::restitution_model)),
      number({"collisions", "viscoelastic_delta", "velocity^(-1/5)",
              "delta of e = 1 - C1 delta g_n^(1/5) + C2 delta^2 g_n^(2/5) for two spheres of the first species"},
             in_spec(&S::system, &Sys::viscoelastic_delta)),
      number({"collisions", "tc", "time", "TC model: a collision is elastic when a partner collided less than tc ago; 0 = off"},
             in_spec(&S::system, &Sys::tc)),

      number({"base", "amplitude", "sigma", "A of the plate's motion z_b = A sin(2 pi f t)"},
             in_spec(&S::system, &Sys::base, &PlateSpec::amplitude)),
      number({"base", "frequency", "1/time", "f; angular frequency omega = 2 pi f"},
             in_spec(&S::system, &Sys::base, &PlateSpec::frequency)),
      with_note(custom({"base", "restitution", "", "plate restitution e_w: a number or one per species (left out: e_aa)"},
                       read_plate_restitution, write_plate_restitution),
                plate_restitution_note),
      choice<PlateModel>({"base", "model", "", "\"moving\" wall or the paper's \"velocity-kick\" plane"},
                         {{"moving", PlateModel::moving},
                          {"velocity-kick", PlateModel::velocity_kick},
                          {"velocity_kick", PlateModel::velocity_kick}},
                         in_spec(&S::system, &Sys::base, &PlateSpec::model)),
      custom({"base", "tangential_restitution", "", "plate beta of rough spheres: a number or one per species; -1 smooth"},
             read_plate_tangential, write_plate_tangential),
      with_note(custom({"base", "rest_speed", "sigma/time",
                        "a grain slower than this relative to the plate rides it; 0 = none (left out: (g + A omega^2) tc)"},
                       read_rest_speed, write_rest_speed),
                rest_speed_note),

      with_note(number({"lid", "restitution", "", "restitution of the top wall (1 = elastic)"},
                       in_spec(&S::system, &Sys::lid_restitution)),
                constant_restitution_note),
      number({"lid", "tangential_restitution", "", "lid beta of rough spheres in [-1, 1]; -1 smooth"},
             in_spec(&S::system, &Sys::lid_tangential_restitution)),

      whole({"run", "seed", "", "random seed; the same config and seed give the same run"}, "zero or positive",
            in_spec(&S::run, &R::seed)),
      number({"run", "initial_temperature", "T0", "T at the start (Gaussian velocities, zero momentum)"},
             in_spec(&S::run, &R::initial_temperature)),
      number({"run", "relax_time", "time", "elastic relaxation before the inelastic phase, plate at rest"},
             in_spec(&S::run, &R::relax_time)),
      number({"run", "time", "time", "length of the inelastic phase; tau runs from 0 to this"},
             in_spec(&S::run, &R::time)),
      number({"run", "sample_interval", "time", "time between samples of the observables"},
             in_spec(&S::run, &R::sample_interval)),
      number({"run", "snapshot_interval", "time", "time between stored particle snapshots; 0 = none"},
             in_spec(&S::run, &R::snapshot_interval)),

      numbers({"vacf", "waiting_times", "time", "tau_w values: within run.time, multiples of run.sample_interval"},
              in_spec(&S::run, &R::vacf_waiting_times)),
      integer({"vacf", "origins", "", "time origins averaged per waiting time: tau_w, tau_w + spacing, ..."},
              in_spec(&S::run, &R::vacf_origins)),
      number({"vacf", "origin_spacing", "time", "spacing of those origins"},
             in_spec(&S::run, &R::vacf_origin_spacing)),

      integer({"profiles", "bins", "", "height bins for the density and temperature profiles"},
              in_spec(&S::run, &R::profile_bins)),
  };
  return table;
}

const std::vector<std::string>& sections() {
  static const std::vector<std::string> list = [] {
    std::vector<std::string> s;
    for (const Key& k : keys())
      if (std::find(s.begin(), s.end(), k.section) == s.end()) s.emplace_back(k.section);
    return s;
  }();
  return list;
}

std::vector<const Key*> keys_of(std::string_view section) {
  std::vector<const Key*> out;
  for (const Key& k : keys())
    if (k.section == section) out.push_back(&k);
  return out;
}

std::string default_species_name(std::size_t i) {
  if (i < 26) return std::string(1, static_cast<char>('A' + i));
  std::string name = "S";
  name += std::to_string(i);
  return name;
}

}  // namespace granmix::io::config_table
