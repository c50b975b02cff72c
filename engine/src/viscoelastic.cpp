// The viscoelastic restitution e(x). See viscoelastic.hpp.
#include "viscoelastic.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace granmix::viscoelastic {

double c1() {
  static const double value = std::sqrt(std::numbers::pi) * std::tgamma(0.6) /
                              (std::pow(2.0, 0.2) * std::pow(5.0, 0.4) * std::tgamma(2.1));
  return value;
}

double c2() { return 0.6 * c1() * c1(); }

double series(double x) { return 1.0 - c1() * x + c2() * x * x; }

namespace {

// u'' = -sqrt(u) (u + x u'), as (u, u') -> (u', u'').
struct State {
  double u, v;
};
State slope(const State& y, double x) {
  const double root = y.u > 0.0 ? std::sqrt(y.u) : 0.0;
  return {y.v, -root * (y.u + x * y.v)};
}
State rk4_step(const State& y, double x, double h) {
  const State k1 = slope(y, x);
  const State k2 = slope({y.u + 0.5 * h * k1.u, y.v + 0.5 * h * k1.v}, x);
  const State k3 = slope({y.u + 0.5 * h * k2.u, y.v + 0.5 * h * k2.v}, x);
  const State k4 = slope({y.u + h * k3.u, y.v + h * k3.v}, x);
  return {y.u + h / 6.0 * (k1.u + 2.0 * k2.u + 2.0 * k3.u + k4.u),
          y.v + h / 6.0 * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v)};
}

}  // namespace

// Classical Runge-Kutta in steps of 1e-3 of the scaled time (up to 4e-3
// for strong damping, where the motion is slow), started a short time s0
// into the contact from the series u = s - (4/15) x s^(5/2), u' = 1 - (2/3)
// x s^(3/2) (which avoids the kink of sqrt(u) at u = 0). The step that
// crosses u = 0 is retried in ever smaller steps, and e read off by linear
// interpolation within the last one. Measured against an adaptive
// eighth-order integration (scipy's DOP853, rtol 1e-12): relative error
// below 1e-6 for x <= 1.5 and below 1e-8 for x >= 7.5.
double exact(double x) {
  const double s0 = 1e-6;
  State y{s0 - 4.0 / 15.0 * x * std::pow(s0, 2.5), 1.0 - 2.0 / 3.0 * x * std::pow(s0, 1.5)};
  const double h = 1e-3 * std::clamp(0.5 * x, 1.0, 4.0);
  for (;;) {
    State next = rk4_step(y, x, h);
    if (next.u > 0.0) {
      y = next;
      continue;
    }
    for (double sub = h / 8.0; sub > 1e-9; sub /= 8.0) {
      for (next = rk4_step(y, x, sub); next.u > 0.0; next = rk4_step(y, x, sub)) y = next;
    }
    const double fraction = y.u / (y.u - next.u);
    return -(y.v + fraction * (next.v - y.v));
  }
}

namespace {

// ln e against ln x at equal steps from kSeriesLimit to kTableLimit,
// read by four-point Lagrange interpolation (e is smooth and falls like
// x^-5 for large x, so its logarithm is nearly linear in ln x there).
class Table {
 public:
  Table() {
    lo_ = std::log(kSeriesLimit);
    step_ = (std::log(kTableLimit) - lo_) / (kNodes - 1);
    for (int k = 0; k < kNodes; ++k) log_e_[k] = std::log(exact(std::exp(lo_ + k * step_)));
  }
  double operator()(double x) const {
    const double at = (std::log(x) - lo_) / step_;
    const int k = std::clamp(static_cast<int>(at) - 1, 0, kNodes - 4);
    const double t = at - k;  // in [0, 3] within the four nodes k ... k + 3
    double sum = 0.0;
    for (int a = 0; a < 4; ++a) {
      double w = 1.0;
      for (int b = 0; b < 4; ++b)
        if (b != a) w *= (t - b) / (a - b);
      sum += w * log_e_[k + a];
    }
    return std::exp(sum);
  }
  double last() const { return std::exp(log_e_[kNodes - 1]); }

 private:
  static constexpr int kNodes = 256;
  double lo_ = 0.0, step_ = 0.0;
  std::array<double, kNodes> log_e_{};
};

const Table& table() {
  static const Table t;  // built once, on first use (thread-safe)
  return t;
}

}  // namespace

double restitution(double x) {
  if (x <= kSeriesLimit) return series(x);
  if (x >= kTableLimit) return table().last();
  return table()(x);
}

double scaled_speed(double delta, double g) { return delta * std::pow(g, 0.2); }

}  // namespace granmix::viscoelastic
