// The sampling grid tau = k * sample_interval. Times are matched to it with a
// tolerance relative to the interval, so that round-off in a config's values
// (0.1 + 0.2) still lands on a sample. The config's checks (spec.cpp) and the
// sampler (sampler.cpp) use these same functions, so that a time the checks
// accept is one the sampler finds.
#pragma once

#include <cmath>

namespace granmix::sampling_grid {

inline constexpr double kTolerance = 1e-9;  // relative to the interval

inline bool same_time(double a, double b, double interval) {
  return std::abs(a - b) <= kTolerance * interval;
}
// Is t = k * interval up to round-off?
inline bool contains(double t, double interval) {
  return same_time(t, std::round(t / interval) * interval, interval);
}
// k when tau = k * interval up to round-off, else -1.
inline long index(double tau, double interval) {
  return contains(tau, interval) ? static_cast<long>(std::round(tau / interval)) : -1;
}

}  // namespace granmix::sampling_grid
