// The validation table: one row per compared quantity, its pass criterion,
// and the plain-text and Markdown renderings.
#pragma once

#include <iosfwd>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace granmix::validation {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// How a row is judged.
enum class CheckKind {
  // |measured - theory| <= rel_tol |theory| + abs_tol + sigmas * error:
  // a stated systematic allowance (what the theory leaves out) plus a
  // statistical allowance.
  band,
  // A goodness-of-fit test: pass when its p-value >= p_min.
  goodness_of_fit,
  // measured <= bound (round-off residuals, homogeneity indicators).
  upper_bound,
  // Reported beside the theory, not judged.
  info,
};

struct Check {
  CheckKind kind = CheckKind::info;
  double rel_tol = 0.0;
  double abs_tol = 0.0;
  double sigmas = 3.0;
  double p_min = 1e-3;
  double bound = 0.0;
};

inline Check band(double rel_tol, double sigmas = 3.0, double abs_tol = 0.0) {
  return Check{CheckKind::band, rel_tol, abs_tol, sigmas, 0.0, 0.0};
}
inline Check gof(double p_min = 1e-3) { return Check{CheckKind::goodness_of_fit, 0, 0, 0, p_min, 0}; }
inline Check upper_bound(double bound) { return Check{CheckKind::upper_bound, 0, 0, 0, 0, bound}; }
inline Check info() { return Check{}; }

enum class Verdict { pass, fail, info };

struct Row {
  Row() = default;
  Row(std::string case_name_, std::string quantity_)
      : case_name(std::move(case_name_)), quantity(std::move(quantity_)) {}

  std::string case_name;      // "1 elastic gas phi=0.2"
  std::string quantity;       // "collision frequency nu"
  double measured = kNaN;
  double error = kNaN;        // one standard error
  std::string error_source;   // "16 blocks", "4 seeds", "exact", ...
  double theory = kNaN;
  Check check;
  double p_value = kNaN;      // goodness-of-fit rows
  std::string note;           // a short remark for the table
  int precision = 4;          // significant digits for measured/theory

  Verdict verdict() const;
  // (measured - theory) / error and in percent of |theory|; NaN when undefined.
  double deviation_sigma() const;
  double deviation_percent() const;
  std::string tolerance_text() const;
};

struct Table {
  std::vector<Row> rows;
  bool all_pass() const;
  std::size_t failures() const;
};

// Header facts printed above the table.
struct RunInfo {
  std::string command;   // the command line as given
  std::string mode;      // "quick" or "full"
  std::string machine;   // CPU model name
  unsigned cores = 0;
  int jobs = 1;
  std::string date;      // UTC, ISO 8601
  double wall_seconds = 0.0;
  unsigned long long seed = 1;
};

void print_text(std::ostream& out, const Table& table, const RunInfo& info);
void print_markdown(std::ostream& out, const Table& table, const RunInfo& info);

// Formatting helpers (exposed for the tests).
std::string format_value(double v, int precision);
std::string format_measured(const Row& row);

// The CPU model ("model name" of /proc/cpuinfo), "unknown" if unreadable.
std::string cpu_model_name();
// Current date and time, UTC, "YYYY-MM-DD HH:MM UTC".
std::string utc_now();

}  // namespace granmix::validation
