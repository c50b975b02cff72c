// The units of every number in a run's or an ensemble's file, as H5MD unit
// strings (the H5MD units module: unit factors separated by spaces, each a
// symbol with an optional integer power, "1" for a pure number).
//
// granmix takes the config's numbers as they are, so the config fixes the
// units: lengths in the unit of its `diameter` values (sigma), masses in the
// unit of its `mass` values (m0), times in the unit of its times and
// frequencies (t0); energies and temperatures (k_B = 1) are then in
// T0 = m0 sigma^2 / t0^2, the unit of `run.initial_temperature`, so that
// t0 = sigma sqrt(m0 / T0). Every shipped config gives the first species
// diameter 1 and mass 1 and starts at initial_temperature = 1: there sigma is
// the first species' diameter, m0 its mass and T0 the initial temperature.
// docs/file-format.md says the same for users.
#pragma once

namespace granmix::io::unit {

inline constexpr const char* kNumber = "1";  // counts, ratios, indices
inline constexpr const char* kLength = "sigma";
inline constexpr const char* kMass = "m0";
inline constexpr const char* kTime = "t0";
inline constexpr const char* kEnergy = "T0";  // also temperature, k_B = 1
inline constexpr const char* kVelocity = "sigma t0-1";
inline constexpr const char* kVelocitySquared = "sigma2 t0-2";
inline constexpr const char* kMomentum = "m0 sigma t0-1";
inline constexpr const char* kRate = "t0-1";  // also frequency
inline constexpr const char* kNumberDensity = "sigma-3";
inline constexpr const char* kArea = "sigma2";  // mean-square displacement
inline constexpr const char* kDiffusion = "sigma2 t0-1";
inline constexpr const char* kInverseLength = "sigma-1";
inline constexpr const char* kAcceleration = "sigma t0-2";
// sum over collisions of sigma_ij |J| (J an impulse): pressure times volume times time
inline constexpr const char* kVirial = "m0 sigma2 t0-1";

}  // namespace granmix::io::unit
