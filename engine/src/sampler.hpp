// Measurements at the sampling times: per-species energies and temperatures,
// momentum, cooling rates, velocity distributions, the two-time VACF and the
// height profiles. Reads the engine, never changes it.
#pragma once

#include <memory>
#include <vector>

#include "engine.hpp"
#include "serialize.hpp"
#include "granmix/observables.hpp"
#include "granmix/spec.hpp"

namespace granmix {

class BackgroundJob;

class Sampler {
 public:
  Sampler(const Model& model, const RunSpec& run);
  ~Sampler();

  // Measure the engine's state at its current time, tau on the run's clock.
  // The state is copied at once; with background measuring on (the default
  // where the machine has a second hardware thread) the sums are then made on
  // a thread of their own while the caller runs the engine on. Every reader
  // below waits for them, so what it sees is the same bit for bit either way.
  void sample(const Engine& engine, double tau);
  void set_background(bool on);

  const std::vector<Sample>& samples() const {
    wait();
    return samples_;
  }
  VacfResult vacf() const;
  // The VACF values changed by samples first_sample, first_sample + 1, ...
  // (Simulation::vacf_changes).
  std::vector<VacfPoint> vacf_changes(std::size_t first_sample) const;
  HeightProfiles profiles() const;
  std::size_t memory_bytes() const;
  void save(ArchiveWriter& out) const;
  void load(ArchiveReader& in);

  // The sampling grid: tau_k = k * sample_interval.
  double interval() const { return run_.sample_interval; }

 private:
  template <class Archive>
  void transfer_state(Archive& a);
  struct ParticleSums;
  // The engine at a sample's time, as the measurement reads it (capture).
  struct Capture {
    double tau = 0.0;
    bool rotating = false;
    Counters counters;  // energy_injected with the riders' unbooked work
    std::uint64_t riding = 0;
    double plate_height = 0.0, plate_velocity = 0.0;
    std::vector<double> restitution, tangential_restitution;
  };
  void wait() const;
  void capture(const Engine& engine, double tau);
  void measure();
  // A sample is measured from its copy (capture): the first pass sums
  // everything that needs no other particle (energies, moments, heights,
  // displacements, spins, profiles); the histograms need the species'
  // temperatures from it (their units); then each live VACF origin is
  // correlated with now, one at a time.
  void sum_particles(double tau, ParticleSums& sums);
  double step_displacement(std::uint32_t i, const double* r, bool starting);
  // One sample's contribution to the height profiles (sum_particles).
  struct ProfileSample {
    std::vector<std::uint32_t> hits;  // particles per [bin][a]
    double* block_count = nullptr;    // the sample's time block in block_count_ and block_mv2_
    double* block_mv2 = nullptr;
  };
  ProfileSample start_profile_sample(double tau);
  void add_to_profile(ProfileSample& p, std::uint8_t a, double z, double mv2);
  void finish_profile_sample(const ProfileSample& p);
  Sample summarize(const ParticleSums& sums) const;
  void add_origins(double tau);
  void summarize_heights(const ParticleSums& sums, Sample& out) const;
  void histogram(const ParticleSums& sums, Sample& out) const;
  void correlate(double tau);
  bool profiling(double tau) const { return model_.vibrated && tau >= 0.5 * run_.time; }

  // One time origin of the VACF: velocities at tau_origin, kept as float
  // (12 bytes a particle; the correlation is an average over many particles).
  struct Origin {
    std::size_t waiting_time = 0;
    double tau = 0.0;
    std::vector<float> velocity;
  };

  // The slot of C_a(tau_w, tau_w + k dt) in vacf_sum_ and vacf_count_.
  std::size_t vacf_slot(std::size_t w, std::size_t k, std::size_t a) const {
    return (k * run_.vacf_waiting_times.size() + w) * model_.species + a;
  }

  const Model& model_;
  RunSpec run_;
  // The current sample's positions and velocities [3 i + d], spins (rough
  // spheres) and species (capture): the measurement reads them, not the engine.
  Capture capture_;
  std::vector<double> position_, velocity_, spin_;
  std::vector<std::uint8_t> species_;
  // The mean-square displacement: each particle's wrapped position at the
  // previous sample and its displacement since tau = 0 [3 i + d], summed
  // sample to sample (sum_particles); saved with the checkpoint.
  std::vector<double> previous_position_, displacement_;
  bool displacing_ = false;
  std::vector<Sample> samples_;
  std::vector<Origin> origins_;
  std::size_t lags_ = 0;  // lags k dt, k = 0 ... lags_ - 1, the longest one the run reaches
  // Sums over the origins and their counts, [k][w][a], for the lags reached
  // so far: they grow with the run, not with its configured length.
  std::vector<double> vacf_sum_;
  std::vector<std::uint64_t> vacf_count_;
  std::vector<std::uint64_t> origins_used_;     // [w]
  std::vector<std::size_t> species_count_;
  // height profiles
  std::size_t bins_ = 0;
  double bin_width_ = 0.0;
  std::vector<double> profile_count_;  // [bin][a]
  std::vector<double> profile_mv2_;    // [bin][a]
  std::uint64_t profile_samples_ = 0;
  // The error of the T(z) fit: the second half is cut into time blocks, each
  // accumulated and fitted on its own; the error is their spread / sqrt(blocks)
  // (bins of one profile are correlated, so a regression error would not do).
  static constexpr std::size_t kProfileBlocks = 10;
  std::vector<double> block_count_;    // [block][bin][a]
  std::vector<double> block_mv2_;      // [block][bin][a]
  // The thread that measures samples in the background (null: measured in
  // sample() itself). Last, so that it stops before the members it uses go.
  mutable std::unique_ptr<BackgroundJob> job_;
};

// Enskog cooling rate of the mixture at per-species temperatures T_a, of the
// species that have particles (`counts`, per species) at their densities.
double enskog_cooling_rate(const Model& model, const std::vector<std::size_t>& counts,
                           const std::vector<double>& temperature, const std::vector<double>& restitution);
// The same for rough spheres (tangential: the pair matrix of beta; empty for
// smooth ones) and viscoelastic restitution: the cooling rate of the
// translational plus rotational energy (granmix/rough_theory.hpp).
double enskog_cooling_rate(const Model& model, const std::vector<std::size_t>& counts, const Sample& sample,
                           const std::vector<double>& restitution, const std::vector<double>& tangential,
                           bool viscoelastic);

}  // namespace granmix
