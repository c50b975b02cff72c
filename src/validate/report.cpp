#include "validate/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <ostream>
#include <sstream>

namespace granmix::validation {

Verdict Row::verdict() const {
  switch (check.kind) {
    case CheckKind::info:
      return Verdict::info;
    case CheckKind::goodness_of_fit:
      return p_value >= check.p_min ? Verdict::pass : Verdict::fail;
    case CheckKind::upper_bound:
      return measured <= check.bound ? Verdict::pass : Verdict::fail;
    case CheckKind::band: {
      if (!std::isfinite(measured) || !std::isfinite(theory)) return Verdict::fail;
      const double err = std::isfinite(error) ? error : 0.0;
      const double allowed = check.rel_tol * std::abs(theory) + check.abs_tol + check.sigmas * err;
      return std::abs(measured - theory) <= allowed ? Verdict::pass : Verdict::fail;
    }
  }
  return Verdict::fail;
}

double Row::deviation_sigma() const {
  if (!std::isfinite(theory) || !std::isfinite(measured) || !(error > 0.0)) return kNaN;
  return (measured - theory) / error;
}

double Row::deviation_percent() const {
  if (!std::isfinite(theory) || !std::isfinite(measured) || theory == 0.0) return kNaN;
  return 100.0 * (measured - theory) / std::abs(theory);
}

namespace {
std::string printf_string(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

std::string percent_text(double fraction) {
  const double p = 100.0 * fraction;
  if (p >= 1.0) return printf_string("%.3g%%", p);
  return printf_string("%.2g%%", p);
}
}  // namespace

std::string Row::tolerance_text() const {
  switch (check.kind) {
    case CheckKind::info:
      return "-";
    case CheckKind::goodness_of_fit:
      return "p >= " + printf_string("%g", check.p_min);
    case CheckKind::upper_bound:
      return "<= " + printf_string("%.3g", check.bound);
    case CheckKind::band: {
      std::string s;
      if (check.rel_tol > 0.0) s += percent_text(check.rel_tol);
      if (check.abs_tol > 0.0) s += (s.empty() ? "" : " + ") + printf_string("%.3g", check.abs_tol);
      if (check.sigmas > 0.0) s += (s.empty() ? "" : " + ") + printf_string("%g", check.sigmas) + "σ";
      return s.empty() ? "exact" : s;
    }
  }
  return "";
}

bool Table::all_pass() const { return failures() == 0; }

std::size_t Table::failures() const {
  return static_cast<std::size_t>(
      std::count_if(rows.begin(), rows.end(), [](const Row& r) { return r.verdict() == Verdict::fail; }));
}

std::string format_value(double v, int precision) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (v == 0.0) return "0";
  const double a = std::abs(v);
  char buf[64];
  if (a >= 1e-3 && a < 1e5) {
    // fixed notation with `precision` significant digits
    const int digits = std::max(0, precision - 1 - static_cast<int>(std::floor(std::log10(a))));
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  } else {
    std::snprintf(buf, sizeof buf, "%.*e", std::max(0, precision - 1), v);
  }
  return buf;
}

std::string format_measured(const Row& row) {
  std::string s = format_value(row.measured, row.precision);
  if (std::isfinite(row.error) && row.error > 0.0) s += " ± " + format_value(row.error, 2);
  return s;
}

namespace {

std::string verdict_text(Verdict v) {
  switch (v) {
    case Verdict::pass: return "PASS";
    case Verdict::fail: return "FAIL";
    case Verdict::info: return "info";
  }
  return "";
}

std::string deviation_text(const Row& r) {
  if (r.check.kind == CheckKind::goodness_of_fit) {
    std::string p("p = ");
    p += format_value(r.p_value, 2);
    return p;
  }
  std::string s;
  const double ds = r.deviation_sigma();
  const double dp = r.deviation_percent();
  if (std::isfinite(ds)) s += printf_string("%+.1fσ", ds);
  if (std::isfinite(dp)) {
    if (!s.empty()) s += ' ';
    s += printf_string(std::abs(dp) < 0.1 ? "%+.3f%%" : "%+.2f%%", dp);
  }
  if (s.empty() && std::isfinite(r.measured) && std::isfinite(r.theory))
    s = format_value(r.measured - r.theory, 2);
  return s.empty() ? "-" : s;
}

std::vector<std::string> cells(const Row& r) {
  return {r.case_name,  r.quantity,         format_measured(r),   r.error_source.empty() ? "-" : r.error_source,
          format_value(r.theory, r.precision), deviation_text(r), r.tolerance_text(), verdict_text(r.verdict())};
}

const std::vector<std::string> kHeader = {"case",   "quantity",  "measured ± error", "error from",
                                          "theory", "deviation", "tolerance",        "result"};

// Display width in characters (UTF-8 aware, for ± and σ).
std::size_t width(const std::string& s) {
  std::size_t w = 0;
  for (unsigned char c : s)
    if ((c & 0xC0) != 0x80) ++w;
  return w;
}

std::string pad(const std::string& s, std::size_t w) { return s + std::string(w > width(s) ? w - width(s) : 0, ' '); }

std::string summary_line(const Table& t) {
  const std::size_t fails = t.failures();
  std::size_t judged = 0;
  for (const Row& r : t.rows)
    if (r.verdict() != Verdict::info) ++judged;
  std::ostringstream s;
  s << (fails == 0 ? "ALL PASS" : "FAILED") << ": " << (judged - fails) << " of " << judged << " checks passed";
  if (fails) s << ", " << fails << " failed";
  s << " (" << (t.rows.size() - judged) << " informational rows)";
  return s.str();
}

}  // namespace

void print_text(std::ostream& out, const Table& table, const RunInfo& info) {
  std::vector<std::vector<std::string>> all{kHeader};
  for (const Row& r : table.rows) all.push_back(cells(r));
  std::vector<std::size_t> w(kHeader.size(), 0);
  for (const auto& row : all)
    for (std::size_t c = 0; c < row.size(); ++c) w[c] = std::max(w[c], width(row[c]));
  out << "granmix validate (" << info.mode << "), seed " << info.seed << ", " << info.jobs << " job(s), "
      << info.machine << "\n";
  for (std::size_t i = 0; i < all.size(); ++i) {
    std::string line;
    for (std::size_t c = 0; c < all[i].size(); ++c) line += (c ? "  " : "") + pad(all[i][c], w[c]);
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out << line << "\n";
    if (i == 0) {
      std::size_t total = 0;
      for (std::size_t c = 0; c < w.size(); ++c) total += w[c] + (c ? 2 : 0);
      out << std::string(total, '-') << "\n";
    }
  }
  for (const Row& r : table.rows)
    if (!r.note.empty()) out << "  note [" << r.case_name << " / " << r.quantity << "]: " << r.note << "\n";
  out << summary_line(table) << "; wall time " << printf_string("%.1f", info.wall_seconds) << " s\n";
}

void print_markdown(std::ostream& out, const Table& table, const RunInfo& info) {
  out << "- Command: `" << info.command << "`\n";
  out << "- Machine: " << info.machine << ", " << info.cores << " cores, " << info.jobs << " simulation job(s) in parallel\n";
  out << "- Date: " << info.date << "\n";
  out << "- Wall time: " << printf_string("%.0f", info.wall_seconds) << " s\n";
  out << "- Result: " << summary_line(table) << "\n\n";
  auto escape = [](const std::string& s) {
    std::string o;
    for (char c : s) {
      if (c == '|') o += "\\|";
      else o += c;
    }
    return o;
  };
  out << "|";
  for (const auto& h : kHeader) out << " " << h << " |";
  out << "\n|";
  for (std::size_t c = 0; c < kHeader.size(); ++c) out << "---|";
  out << "\n";
  for (const Row& r : table.rows) {
    out << "|";
    for (const auto& cell : cells(r)) out << " " << escape(cell) << " |";
    out << "\n";
  }
  bool any_note = false;
  for (const Row& r : table.rows)
    if (!r.note.empty()) {
      if (!any_note) out << "\nNotes:\n\n";
      any_note = true;
      out << "- " << escape(r.case_name) << ", " << escape(r.quantity) << ": " << escape(r.note) << "\n";
    }
}

std::string cpu_model_name() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) {
        std::string s = line.substr(colon + 1);
        const auto b = s.find_first_not_of(" \t");
        return b == std::string::npos ? "unknown" : s.substr(b);
      }
    }
  }
  return "unknown";
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", &tm);
  return buf;
}

}  // namespace granmix::validation
