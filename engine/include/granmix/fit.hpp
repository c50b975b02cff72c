// Weighted least squares of a straight line, y = intercept + slope x. One
// implementation for the engine's T(z) profile fit and for granmix validate.
#pragma once

#include <cstddef>
#include <vector>

namespace granmix {

struct LineFit {
  double intercept = 0.0, slope = 0.0;
  double intercept_error = 0.0, slope_error = 0.0;  // from the weights as 1/variance
  double chi2 = 0.0;  // weighted residual sum of squares
  std::size_t points = 0;
};

// Weights are 1/sigma_y^2 (pass all 1 for an unweighted fit; the errors then
// assume unit variance). Throws std::invalid_argument for unequal sizes, fewer
// than two points or all abscissae equal.
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& w);

}  // namespace granmix
