#include "granmix/statistics.hpp"

#include "granmix/observables.hpp"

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

// Mean and standard error of the n values value(0), ..., value(n - 1).
template <class Value>
Estimate estimate(std::size_t n, Value value) {
  Estimate e;
  e.pieces = n;
  if (n == 0) {
    e.mean = e.error = kNaN;
    return e;
  }
  double sum = 0.0;
  for (std::size_t k = 0; k < n; ++k) sum += value(k);
  e.mean = sum / static_cast<double>(n);
  if (n < 2) {
    e.error = kNaN;
    return e;
  }
  double ss = 0.0;
  for (std::size_t k = 0; k < n; ++k) ss += (value(k) - e.mean) * (value(k) - e.mean);
  e.error = std::sqrt(ss / (static_cast<double>(n) - 1.0) / static_cast<double>(n));
  return e;
}
}  // namespace

Estimate mean_and_error(const std::vector<double>& values) {
  return estimate(values.size(), [&](std::size_t k) { return values[k]; });
}

SeriesEstimate mean_and_error_by_element(const std::vector<const std::vector<double>*>& series) {
  SeriesEstimate s;
  s.pieces = series.size();
  const std::size_t length = series.empty() ? 0 : series[0]->size();
  for (const std::vector<double>* x : series)
    if (x->size() != length) throw std::invalid_argument("granmix::mean_and_error_by_element: series of unequal length");
  s.mean.resize(length);
  s.error.resize(length);
  for (std::size_t j = 0; j < length; ++j) {
    const Estimate e = estimate(series.size(), [&](std::size_t k) { return (*series[k])[j]; });
    s.mean[j] = e.mean;
    s.error[j] = e.error;
  }
  return s;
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

double msd_diffusion(const std::vector<Sample>& samples, std::size_t a, double from, int axes) {
  std::vector<double> x, y;
  for (const Sample& s : samples)
    if (s.tau >= from && a < s.mean_square_displacement.size() && std::isfinite(s.mean_square_displacement[a])) {
      x.push_back(s.tau);
      y.push_back(s.mean_square_displacement[a]);
    }
  if (x.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  return fit_line(x, y, std::vector<double>(x.size(), 1.0)).slope / (2.0 * axes);
}

}  // namespace granmix
