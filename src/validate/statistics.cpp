#include "validate/statistics.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace granmix::validation::stats {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("granmix::validation::stats: ") + what);
}
}  // namespace

Estimate block_average(const std::vector<double>& series, std::size_t blocks) {
  require(blocks >= 2, "block_average needs at least 2 blocks");
  require(series.size() >= blocks, "block_average needs at least one value per block");
  const std::size_t len = series.size() / blocks;
  std::vector<double> means(blocks, 0.0);
  for (std::size_t b = 0; b < blocks; ++b) {
    for (std::size_t k = 0; k < len; ++k) means[b] += series[b * len + k];
    means[b] /= static_cast<double>(len);
  }
  return mean_and_error(means);
}

Estimate ratio_of_sums(const std::vector<double>& x, const std::vector<double>& y) {
  require(x.size() == y.size() && !x.empty(), "ratio_of_sums needs equal, non-empty inputs");
  double sx = 0.0, sy = 0.0;
  for (std::size_t b = 0; b < x.size(); ++b) {
    sx += x[b];
    sy += y[b];
  }
  Estimate e;
  e.pieces = x.size();
  e.mean = sx / sy;
  if (x.size() < 2) {
    e.error = kNaN;
    return e;
  }
  // Delta method: R = X/Y, var(R) ~ sum_b (x_b - R y_b)^2 / Y^2 * n/(n-1).
  double ss = 0.0;
  for (std::size_t b = 0; b < x.size(); ++b) ss += (x[b] - e.mean * y[b]) * (x[b] - e.mean * y[b]);
  const double n = static_cast<double>(x.size());
  e.error = std::sqrt(ss * n / (n - 1.0)) / std::abs(sy);
  return e;
}

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

double normal_quantile(double p) {
  require(p > 0.0 && p < 1.0, "normal_quantile needs 0 < p < 1");
  if (p == 0.5) return 0.0;
  // Work on the lower tail for accuracy; symmetric.
  const bool upper = p > 0.5;
  const double q = upper ? 1.0 - p : p;  // q < 0.5, solve Phi(x) = q for x < 0
  // Bracket [lo, 0] with Phi(lo) < q, then Newton steps safeguarded by bisection.
  double lo = -1.0;
  while (normal_cdf(lo) > q) lo *= 2.0;
  double hi = 0.0;
  double x = 0.5 * (lo + hi);
  for (int it = 0; it < 200; ++it) {
    const double f = normal_cdf(x) - q;
    if (f == 0.0) break;
    if (f < 0.0)
      lo = x;
    else
      hi = x;
    const double pdf = std::exp(-0.5 * x * x) / std::sqrt(2.0 * kPi);
    double next = x - f / pdf;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - x) <= 1e-15 * std::max(1.0, std::abs(x))) {
      x = next;
      break;
    }
    x = next;
  }
  return upper ? -x : x;
}

double gamma_q(double a, double x) {
  require(a > 0.0 && x >= 0.0, "gamma_q needs a > 0, x >= 0");
  if (x == 0.0) return 1.0;
  const double log_prefactor = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1.0) {
    // P(a, x) = x^a e^-x / Gamma(a + 1) * sum_k x^k / ((a+1)...(a+k))
    double term = 1.0 / a, sum = term;
    for (int k = 1; k < 100000; ++k) {
      term *= x / (a + k);
      sum += term;
      if (std::abs(term) < std::abs(sum) * 1e-17) break;
    }
    return std::max(0.0, 1.0 - sum * std::exp(log_prefactor));
  }
  // Q(a, x) = x^a e^-x / Gamma(a) * 1/(x + 1 - a - 1(1-a)/(x + 3 - a - ...)),
  // modified Lentz evaluation of the continued fraction.
  constexpr double tiny = 1e-300;
  double b = x + 1.0 - a;
  double c = 1.0 / tiny;
  double d = 1.0 / b;
  double h = d;
  for (int i = 1; i < 100000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return std::exp(log_prefactor) * h;
}

double chi_square_sf(double x, double k) {
  require(k > 0.0, "chi_square_sf needs k > 0");
  if (x <= 0.0) return 1.0;
  return gamma_q(0.5 * k, 0.5 * x);
}

double kolmogorov_sf(double lambda) {
  if (!(lambda > 0.0)) return 1.0;
  if (lambda < 1.18) {
    // P(lambda) = sqrt(2 pi)/lambda sum_{j>=1} exp(-(2j-1)^2 pi^2 / (8 lambda^2))
    double sum = 0.0;
    for (int j = 1; j < 50; ++j) {
      const double t = std::exp(-(2.0 * j - 1.0) * (2.0 * j - 1.0) * kPi * kPi / (8.0 * lambda * lambda));
      sum += t;
      if (t < 1e-18 * sum) break;
    }
    return std::clamp(1.0 - std::sqrt(2.0 * kPi) / lambda * sum, 0.0, 1.0);
  }
  double sum = 0.0, sign = 1.0;
  for (int j = 1; j < 100; ++j) {
    const double t = std::exp(-2.0 * j * j * lambda * lambda);
    sum += sign * t;
    sign = -sign;
    if (t < 1e-18) break;
  }
  return std::clamp(2.0 * sum, 0.0, 1.0);
}

GofResult chi_square_normal(const std::vector<double>& x, double mean, double sd, std::size_t bins) {
  require(bins >= 2, "chi_square_normal needs at least 2 bins");
  require(sd > 0.0, "chi_square_normal needs sd > 0");
  require(x.size() >= 5 * bins, "chi_square_normal needs at least 5 expected values per bin");
  std::vector<double> edges(bins - 1);
  for (std::size_t b = 1; b < bins; ++b)
    edges[b - 1] = mean + sd * normal_quantile(static_cast<double>(b) / static_cast<double>(bins));
  std::vector<double> count(bins, 0.0);
  for (double v : x) {
    const std::size_t b = static_cast<std::size_t>(std::upper_bound(edges.begin(), edges.end(), v) - edges.begin());
    count[b] += 1.0;
  }
  const double expected = static_cast<double>(x.size()) / static_cast<double>(bins);
  GofResult r;
  r.n = x.size();
  for (double c : count) r.statistic += (c - expected) * (c - expected) / expected;
  r.dof = static_cast<double>(bins - 1);
  r.p_value = chi_square_sf(r.statistic, r.dof);
  return r;
}

GofResult ks_normal(std::vector<double> x, double mean, double sd) {
  require(!x.empty(), "ks_normal needs data");
  require(sd > 0.0, "ks_normal needs sd > 0");
  std::sort(x.begin(), x.end());
  const double n = static_cast<double>(x.size());
  double d = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double f = normal_cdf((x[i] - mean) / sd);
    d = std::max({d, static_cast<double>(i + 1) / n - f, f - static_cast<double>(i) / n});
  }
  GofResult r;
  r.n = x.size();
  const double rn = std::sqrt(n);
  r.statistic = rn * d;
  r.p_value = kolmogorov_sf((rn + 0.12 + 0.11 / rn) * d);
  return r;
}

double fit_slope_through(double x0, double y0, const std::vector<double>& x, const std::vector<double>& y,
                         const std::vector<double>& w) {
  require(x.size() == y.size() && x.size() == w.size() && !x.empty(), "fit_slope_through needs equal sizes");
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += w[i] * (x[i] - x0) * (y[i] - y0);
    sxx += w[i] * (x[i] - x0) * (x[i] - x0);
  }
  require(sxx > 0.0, "fit_slope_through: all points at x0");
  return sxy / sxx;
}

std::vector<double> fit_polynomial(const std::vector<double>& x, const std::vector<double>& y, int degree) {
  require(degree >= 0 && x.size() == y.size() && x.size() > static_cast<std::size_t>(degree),
          "fit_polynomial needs more points than the degree");
  Eigen::MatrixXd a(static_cast<Eigen::Index>(x.size()), degree + 1);
  Eigen::VectorXd b(static_cast<Eigen::Index>(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i) {
    double p = 1.0;
    for (int k = 0; k <= degree; ++k) {
      a(static_cast<Eigen::Index>(i), k) = p;
      p *= x[i];
    }
    b(static_cast<Eigen::Index>(i)) = y[i];
  }
  const Eigen::VectorXd c = a.colPivHouseholderQr().solve(b);
  return std::vector<double>(c.data(), c.data() + c.size());
}

double trapezoid(const std::vector<double>& y, double dx) {
  if (y.size() < 2) return 0.0;
  double s = 0.5 * (y.front() + y.back());
  for (std::size_t i = 1; i + 1 < y.size(); ++i) s += y[i];
  return s * dx;
}

}  // namespace granmix::validation::stats
