// Replica seeds. Replica i of a campaign whose base config has run.seed = s
// runs with
//   seed_i = SplitMix64 output number i + 1 of a generator seeded with s,
//            shifted right by one bit (so that it fits a TOML integer),
// i.e. mix(s + (i + 1) * 0x9E3779B97F4A7C15) >> 1 with Steele, Lea & Flood's
// SplitMix64 finaliser `mix`. The seed depends on the base seed and the
// replica index only, never on the grid point: replica i of every grid point
// starts from the same seed, so a sweep is paired (the difference between two
// points is not blurred by different initial configurations).
#pragma once

#include <cstddef>
#include <cstdint>

namespace granmix::campaign {

inline constexpr std::uint64_t splitmix64_mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

inline constexpr std::uint64_t replica_seed(std::uint64_t base_seed, std::size_t replica) {
  return splitmix64_mix(base_seed + (static_cast<std::uint64_t>(replica) + 1) * 0x9E3779B97F4A7C15ULL) >> 1;
}

}  // namespace granmix::campaign
