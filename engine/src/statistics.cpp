#include "granmix/statistics.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace granmix {

namespace {
void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("granmix::fit_line: ") + what);
}
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

Estimate mean_and_error(const std::vector<double>& values) {
  Estimate e;
  e.pieces = values.size();
  if (values.empty()) {
    e.mean = e.error = kNaN;
    return e;
  }
  double sum = 0.0;
  for (double v : values) sum += v;
  e.mean = sum / static_cast<double>(values.size());
  if (values.size() < 2) {
    e.error = kNaN;
    return e;
  }
  double ss = 0.0;
  for (double v : values) ss += (v - e.mean) * (v - e.mean);
  const double n = static_cast<double>(values.size());
  e.error = std::sqrt(ss / (n - 1.0) / n);
  return e;
}

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& w) {
  require(x.size() == y.size() && x.size() == w.size(), "needs equal sizes");
  require(x.size() >= 2, "needs at least two points");
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sw += w[i];
    sx += w[i] * x[i];
    sy += w[i] * y[i];
    sxx += w[i] * x[i] * x[i];
    sxy += w[i] * x[i] * y[i];
  }
  const double det = sw * sxx - sx * sx;
  require(det > 0.0, "degenerate abscissae");
  LineFit f;
  f.points = x.size();
  f.slope = (sw * sxy - sx * sy) / det;
  f.intercept = (sxx * sy - sx * sxy) / det;
  f.slope_error = std::sqrt(sw / det);
  f.intercept_error = std::sqrt(sxx / det);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double r = y[i] - f.intercept - f.slope * x[i];
    f.chi2 += w[i] * r * r;
  }
  return f;
}

}  // namespace granmix
