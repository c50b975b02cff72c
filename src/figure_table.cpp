#include "figure_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "rich_text.hpp"

namespace granmix::cli {
namespace {

// An axis label with its unit, in the units granmix computes in: lengths in
// particle diameters sigma, masses in m_A, temperatures in the initial
// temperature T_0 (k_B = 1), so times in sigma sqrt(m_A/T_0).
std::string quantity(const std::string& label) {
  const std::string plain = viewer::rich::plain(label);
  if (plain == "tau") return "tau [sigma sqrt(m_A/T_0)]";
  if (plain == "z / sigma") return "z [sigma]";
  if (plain.ends_with(" / sigma")) return plain.substr(0, plain.size() - 8) + " [sigma]";
  if (plain == "T(z)") return "T(z) [T_0]";
  if (plain == "coefficient of restitution e") return "e [1]";
  return plain + " [1]";  // the other axes are ratios or products without a unit
}

// A CSV field, quoted when it holds a comma, a quote or a line break (RFC 4180).
std::string field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';  // a quote inside is doubled
    out += c;
  }
  out += '"';
  return out;
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::size_t column_of(std::vector<std::string>& columns, const std::string& name) {
  const auto it = std::find(columns.begin(), columns.end(), name);
  if (it != columns.end()) return static_cast<std::size_t>(it - columns.begin());
  columns.push_back(name);
  return columns.size() - 1;
}

bool has_errors(const viewer::Curve& c) { return !c.error.empty() && c.error.size() == c.y.size(); }

}  // namespace

std::string figure_table_csv(const viewer::Figure& figure) {
  // The columns: every axis quantity (and its error) in order of appearance.
  std::vector<std::string> columns;
  for (const viewer::Panel& p : figure.panels) {
    column_of(columns, quantity(p.x_label));
    column_of(columns, quantity(p.y_label));
    if (std::any_of(p.curves.begin(), p.curves.end(), has_errors)) column_of(columns, quantity(p.y_label) + " " + p.error_name);
  }
  std::string out = "panel,series";
  for (const std::string& c : columns) {
    out += ',';
    out += field(c);
  }
  out += '\n';
  for (std::size_t k = 0; k < figure.panels.size(); ++k) {
    const viewer::Panel& p = figure.panels[k];
    const char panel = static_cast<char>('a' + k % 26);
    const std::size_t xc = column_of(columns, quantity(p.x_label)), yc = column_of(columns, quantity(p.y_label));
    for (std::size_t c = 0; c < p.curves.size(); ++c) {
      const viewer::Curve& curve = p.curves[c];
      const std::string series = field(viewer::rich::plain(curve.data_name.empty() ? curve.label : curve.data_name));
      const bool errors = has_errors(curve);
      const std::size_t ec = errors ? column_of(columns, quantity(p.y_label) + " " + p.error_name) : 0;
      for (std::size_t i = 0; i < curve.x.size() && i < curve.y.size(); ++i) {
        if (!std::isfinite(curve.x[i]) || !std::isfinite(curve.y[i])) continue;
        std::vector<std::string> row(columns.size());
        row[xc] = number(curve.x[i]);
        row[yc] = number(curve.y[i]);
        if (errors && std::isfinite(curve.error[i])) row[ec] = number(curve.error[i]);
        out += panel;
        out += ',';
        out += series;
        for (const std::string& v : row) {
          out += ',';
          out += v;
        }
        out += '\n';
      }
    }
  }
  return out;
}

}  // namespace granmix::cli
