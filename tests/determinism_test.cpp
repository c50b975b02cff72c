// Trajectories pinned: a fixed config and seed give the same events and the
// same final state, bit for bit. A change that moves a trajectory (a new
// rounding, another event order, another random draw) fails here and must say
// so in its commit, with the new values.
//
// The state is hashed with FNV-1a 64 over the bytes of the final positions
// and velocities (in the initial state's particle order) and the species.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "granmix/simulation.hpp"
#include "io/config.hpp"

namespace granmix {
namespace {

std::uint64_t fnv1a(std::uint64_t h, const void* data, std::size_t bytes) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t k = 0; k < bytes; ++k) {
    h ^= p[k];
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::uint64_t state_hash(const Snapshot& s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  h = fnv1a(h, s.position.data(), s.position.size() * sizeof(double));
  h = fnv1a(h, s.velocity.data(), s.velocity.size() * sizeof(double));
  h = fnv1a(h, s.species.data(), s.species.size());
  return h;
}

struct Pinned {
  std::uint64_t events;
  std::uint64_t collisions;
  std::uint64_t hash;
};

// Runs the config to its end; prints what it got, so a deliberate change can
// copy the new values from the log.
Pinned run_to_end(const std::string& config, const std::vector<std::string>& overrides) {
  Simulation sim(io::load_config(std::string(GRANMIX_ASSETS_DIR) + "/" + config, overrides).spec);
  while (!sim.finished()) sim.advance_events(1u << 22);
  const Pinned got{sim.counters().events, sim.counters().pair_collisions, state_hash(sim.snapshot())};
  std::printf("pinned: events %llu, collisions %llu, hash 0x%016llx\n", static_cast<unsigned long long>(got.events),
              static_cast<unsigned long long>(got.collisions), static_cast<unsigned long long>(got.hash));
  return got;
}

void expect_pinned(const Pinned& got, const Pinned& want) {
  EXPECT_EQ(got.events, want.events);
  EXPECT_EQ(got.collisions, want.collisions);
  EXPECT_EQ(got.hash, want.hash) << std::hex << "got 0x" << got.hash << ", pinned 0x" << want.hash;
}

// The README's default job (assets/quick.toml): 22,066,027 events.
TEST(Determinism, TheQuickRunIsPinnedBitForBit) {
  expect_pinned(run_to_end("quick.toml", {}), {22066027, 1784261, 0x5a232c81d7c68a69ULL});
}

TEST(Determinism, AVibratedRunUnderGravityIsPinned) {
  expect_pinned(run_to_end("quick.toml", {"system.particles=2000", "system.gravity=0.5", "run.time=100", "vacf.waiting_times=[10, 50]"}),
                {488709, 95154, 0xbe8d2ecaf5eb8fd6ULL});
}

TEST(Determinism, AVelocityKickRunIsPinned) {
  expect_pinned(run_to_end("quick.toml", {"system.particles=2000", "base.model=\"velocity-kick\"", "run.time=100", "vacf.waiting_times=[10, 50]"}),
                {348696, 27888, 0xc1d807b8882fa5cbULL});
}

TEST(Determinism, ACoolingPeriodicMixtureOfTwoSizesIsPinned) {
  expect_pinned(run_to_end("hcs.toml", {"system.particles=2000", "species[1].diameter=2", "run.time=50", "vacf.waiting_times=[0, 10]"}),
                {192893, 38194, 0x5b95cf5282d6b15eULL});
}

// The observables of a run, hashed the same way: every sample's per-species
// series and scalars, the VACF and the height profiles. A change to the
// sampler that is meant to keep every number (another summation order, a
// thread) keeps this hash.
std::uint64_t observables_hash(const Simulation& sim) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  const auto add = [&h](const std::vector<double>& v) { h = fnv1a(h, v.data(), v.size() * sizeof(double)); };
  for (const Sample& s : sim.samples()) {
    for (const std::vector<double>* v :
         {&s.kinetic_energy, &s.temperature, &s.mean_square_velocity, &s.mean_height, &s.height_spread, &s.sonine_a2,
          &s.velocity_kurtosis, &s.velocity_distribution, &s.speed_distribution, &s.mean_square_displacement})
      add(*v);
    add({s.tau, s.momentum[0], s.momentum[1], s.momentum[2], s.potential_energy, s.temperature_ratio, s.cooling_rate,
         s.enskog_cooling_rate, s.height_ratio});
  }
  const VacfResult vacf = sim.vacf();
  add(vacf.raw);
  add(vacf.paper_form);
  const HeightProfiles p = sim.height_profiles();
  add(p.density);
  add(p.temperature);
  add({p.fit_lambda, p.fit_lambda_stderr});
  return h;
}

TEST(Determinism, TheObservablesOfAVibratedRunAreAlsoPinned) {
  Simulation sim(io::load_config(std::string(GRANMIX_ASSETS_DIR) + "/quick.toml",
                                 {"system.particles=2000", "system.gravity=0.5", "run.time=100",
                                  "vacf.waiting_times=[10, 50]", "vacf.origins=3"})
                     .spec);
  while (!sim.finished()) sim.advance_events(1u << 22);
  const std::uint64_t h = observables_hash(sim);
  std::printf("pinned: observables hash 0x%016llx\n", static_cast<unsigned long long>(h));
  EXPECT_EQ(h, 0xe51f856da65ca330ULL) << std::hex << "got 0x" << h;
}

}  // namespace
}  // namespace granmix
