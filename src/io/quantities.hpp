// What the datasets of the analysis groups hold (unit and description),
// shared by a run's file (h5_writer.cpp) and a campaign's ensemble
// (ensemble_writer.cpp), which write them under the same names.
// docs/file-format.md lists them for users.
#pragma once

#include "io/h5_support.hpp"
#include "io/units.hpp"

namespace granmix::io::quantity {

using h5::Quantity;

inline constexpr Quantity kStep{unit::kNumber, "events run since the start of the run (the H5MD step)"};
inline constexpr Quantity kTime{unit::kTime,
                                "tau, the time since the start of the inelastic phase (negative while relaxing)"};

inline constexpr Quantity kWaitingTimes{unit::kTime, "the waiting times tau_w"};
inline constexpr Quantity kLag{unit::kTime, "the lags tau - tau_w, k * run.sample_interval"};
inline constexpr Quantity kVacfRaw{unit::kVelocitySquared,
                                   "C_a(tau_w, tau_w + lag) = <v_i(tau_w) . v_i(tau_w + lag)>_a, "
                                   "[waiting time][lag][species]; NaN where the run ends first"};
inline constexpr Quantity kVacfNormalized{unit::kNumber, "A_a = C_a(tau_w, tau_w + lag) / C_a(tau_w, tau_w)"};
inline constexpr Quantity kVacfPaperForm{
    unit::kNumber, "the paper's Eq. (20): chi_a(tau_w) A_a exp(integral of the measured cooling rate)"};
inline constexpr Quantity kVacfOrigins{unit::kNumber, "time origins averaged per waiting time"};

inline constexpr Quantity kProfileZ{unit::kLength, "height of each bin's centre above z = 0"};
inline constexpr Quantity kProfileDensity{unit::kNumberDensity,
                                          "number density n_a(z), [bin][species], mean over the samples"};
inline constexpr Quantity kProfileTemperature{unit::kEnergy,
                                              "T_a(z) = m_a <v^2>_a(z) / 3, [bin][species]; NaN in an empty bin"};
inline constexpr Quantity kProfileTemperatureTotal{
    unit::kEnergy, "the mean of T_a(z) weighted by the particles; NaN in an empty bin"};

inline constexpr Quantity kMasses{unit::kMass, "each species' mass m_a"};

}  // namespace granmix::io::quantity
