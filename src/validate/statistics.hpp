// Statistics for `granmix validate`: means with honest errors (independent
// blocks or replicas), goodness-of-fit tests against a fully specified normal
// distribution, and small least-squares fits. Written for this project from
// the textbook definitions cited at each function; no external library.
#pragma once

#include <cstddef>
#include <vector>

#include "granmix/statistics.hpp"

namespace granmix::validation::stats {

// The mean with its standard error and the straight-line fit are the
// engine's (granmix/statistics.hpp), shared with its observables.
using granmix::Estimate;
using granmix::mean_and_error;

// Splits a time series into `blocks` contiguous blocks of equal length (the
// last n % blocks points are dropped), averages each, and returns the mean of
// the block means with their standard error. The error is honest when each
// block is much longer than the correlation time of the series (Flyvbjerg &
// Petersen, J. Chem. Phys. 91, 461 (1989)). Requires blocks >= 2 and
// series.size() >= blocks.
Estimate block_average(const std::vector<double>& series, std::size_t blocks);

// Ratio of two block sums, sum_b x_b / sum_b y_b, with the error from the
// spread of the block ratios x_b / y_b (delta method; fine when the block
// ratios scatter by a few percent or less).
Estimate ratio_of_sums(const std::vector<double>& x, const std::vector<double>& y);

// ---------------------------------------------------------------------------
// Distributions
// ---------------------------------------------------------------------------

// Standard normal distribution function Phi(x) = erfc(-x/sqrt 2)/2.
double normal_cdf(double x);

// Inverse of normal_cdf for p in (0, 1) (Newton on erfc from a bracketing
// start, to full double precision).
double normal_quantile(double p);

// Regularised upper incomplete gamma function Q(a, x) = Gamma(a, x)/Gamma(a)
// (series for x < a + 1, Legendre continued fraction otherwise; Abramowitz &
// Stegun 6.5.29 and 6.5.31).
double gamma_q(double a, double x);

// Survival function of the chi-square distribution with k degrees of freedom,
// P(X >= x) = Q(k/2, x/2).
double chi_square_sf(double x, double k);

// Survival function of the Kolmogorov distribution,
// Q_KS(lambda) = 2 sum_{j>=1} (-1)^(j-1) exp(-2 j^2 lambda^2)
// (the theta-function form for small lambda). Kolmogorov (1933).
double kolmogorov_sf(double lambda);

// ---------------------------------------------------------------------------
// Goodness of fit against a fully specified normal N(mean, sd^2)
// ---------------------------------------------------------------------------

struct GofResult {
  double statistic = 0.0;  // chi-square value, or sqrt(n) D for KS
  double dof = 0.0;        // chi-square degrees of freedom (0 for KS)
  double p_value = 0.0;
  std::size_t n = 0;
};

// Pearson chi-square test with `bins` equal-probability bins (boundaries at
// the normal quantiles, so every bin expects n/bins values; no parameter is
// fitted, hence bins - 1 degrees of freedom). Requires n/bins >= 5.
GofResult chi_square_normal(const std::vector<double>& x, double mean, double sd, std::size_t bins);

// One-sample Kolmogorov-Smirnov test: D = sup |F_n - Phi((x - mean)/sd)|,
// p from kolmogorov_sf((sqrt(n) + 0.12 + 0.11/sqrt(n)) D) (Stephens' finite-n
// correction; M. A. Stephens, J. R. Stat. Soc. B 32, 115 (1970)).
GofResult ks_normal(std::vector<double> x, double mean, double sd);

// ---------------------------------------------------------------------------
// Fits and integrals
// ---------------------------------------------------------------------------

using granmix::LineFit;
using granmix::fit_line;

// Weighted least squares of a line through a fixed point (x0, y0):
// y - y0 = slope (x - x0); returns the slope (weights as in fit_line).
double fit_slope_through(double x0, double y0, const std::vector<double>& x, const std::vector<double>& y,
                         const std::vector<double>& w);

// Unweighted least-squares polynomial of degree `degree`; coefficients c_0..c_degree.
std::vector<double> fit_polynomial(const std::vector<double>& x, const std::vector<double>& y, int degree);

// Trapezoid rule over equally spaced values y_0..y_{n-1} with spacing dx.
double trapezoid(const std::vector<double>& y, double dx);

}  // namespace granmix::validation::stats
