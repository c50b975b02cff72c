#include "sampler.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

#include "background_job.hpp"
#include "granmix/statistics.hpp"
#include "granmix/rough_theory.hpp"
#include "granmix/theory.hpp"
#include "initial_state.hpp"
#include "sampling_grid.hpp"

namespace granmix {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The integral of the measured collisional cooling rate zeta = (dE_diss/dt)/E
// over one sample interval (a, b]: the energy lost in pair collisions meanwhile
// times the mean of 1/E at its ends (the trapezoid rule in 1/E; exact to
// second order, where the mean of the rates at a and b, each the rate of the
// interval before it, lagged by half an interval).
double integrated_cooling(const Sample& a, const Sample& b) {
  const double ea = a.total_energy_of_motion(), eb = b.total_energy_of_motion();
  if (!(ea > 0.0) || !(eb > 0.0)) return 0.0;
  const double lost = b.counters.pair_energy_dissipated - a.counters.pair_energy_dissipated;
  return lost * 0.5 * (1.0 / ea + 1.0 / eb);
}
}  // namespace

Sampler::Sampler(const Model& model, const RunSpec& run) : model_(model), run_(run) {
  set_background(std::thread::hardware_concurrency() > 1);
  const std::size_t s = model.species;
  species_count_ = species_counts(model.particles, model.fraction);
  // lags 0, dt, 2 dt, ... up to the longest reachable one
  double shortest_wait = run.time;
  for (double w : run.vacf_waiting_times) shortest_wait = std::min(shortest_wait, w);
  if (!run.vacf_waiting_times.empty()) {
    const double span = (run.time - shortest_wait) / run.sample_interval;
    lags_ = static_cast<std::size_t>(std::floor(span + sampling_grid::kTolerance)) + 1;
  }
  origins_used_.assign(run.vacf_waiting_times.size(), 0);
  if (model.vibrated) {
    bins_ = static_cast<std::size_t>(std::max(1, run.profile_bins));
    bin_width_ = model.box[2] / static_cast<double>(bins_);
    profile_count_.assign(bins_ * s, 0.0);
    profile_mv2_.assign(bins_ * s, 0.0);
    block_count_.assign(kProfileBlocks * bins_ * s, 0.0);
    block_mv2_.assign(kProfileBlocks * bins_ * s, 0.0);
  }
}

// Per-species sums over the particles of one sample (sum_particles), each
// accumulated over i = 0, 1, ... N - 1 in order: the order, and so every bit of
// the result, is that of one loop per quantity.
struct Sampler::ParticleSums {
  explicit ParticleSums(std::size_t s)
      : kinetic(s, 0.0), moments(3 * s, 0.0), height(s, 0.0), height2(s, 0.0), displacement2(s, 0.0),
        rotational(s, 0.0) {}
  std::vector<double> kinetic;        // sum m v^2 / 2
  std::vector<double> moments;        // [a * 3 + 0, 1, 2]: sum v^2, sum v^4, sum_d v_d^4
  std::vector<double> height;         // sum h and sum h^2, h the height above the plate
  std::vector<double> height2;
  std::vector<double> displacement2;  // sum |dr|^2 since tau = 0
  std::vector<double> rotational;     // sum I w^2 / 2
  double momentum[3] = {0.0, 0.0, 0.0};
  double potential = 0.0;
};

Sampler::~Sampler() = default;

void Sampler::sample(const Engine& engine, double tau) {
  wait();  // the previous sample is measured: its buffers are free
  capture(engine, tau);
  if (job_) job_->start([this] { measure(); });
  else measure();
}

void Sampler::wait() const {
  if (job_) job_->wait();
}

void Sampler::set_background(bool on) {
  wait();
  if (on && !job_) job_ = std::make_unique<BackgroundJob>();
  if (!on) job_.reset();
}

// What the measurement reads of the engine, copied at the sample's time: each
// particle's position and velocity (state_at), spins, and the run's counters.
void Sampler::capture(const Engine& engine, double tau) {
  const std::size_t n = engine.size();
  const double t = engine.now();
  position_.resize(3 * n);
  velocity_.resize(3 * n);
  for (std::uint32_t i = 0; i < n; ++i)
    engine.state_at(i, t, &position_[3 * static_cast<std::size_t>(i)], &velocity_[3 * static_cast<std::size_t>(i)]);
  species_.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) species_[i] = engine.species(i);
  Capture& c = capture_;
  c.tau = tau;
  c.rotating = engine.rotating();
  if (c.rotating && n > 0) spin_.assign(engine.angular_velocity(0), engine.angular_velocity(0) + 3 * n);
  c.counters = engine.counters();
  c.counters.energy_injected += engine.unbooked_ride_work();
  c.riding = engine.riders();
  c.plate_height = engine.plate().surface(t);
  c.plate_velocity = engine.plate().velocity(t);
  c.restitution = engine.parameters().restitution;
  c.tangential_restitution = engine.parameters().tangential_restitution;
}

// The sample from the captured state, in two passes.
void Sampler::measure() {
  const double tau = capture_.tau;
  ParticleSums sums(model_.species);
  sum_particles(tau, sums);
  Sample sample = summarize(sums);
  histogram(sums, sample);
  add_origins(tau);
  correlate(tau);
  if (!samples_.empty()) {
    // collisional cooling rate over the last interval: (dE_diss/dt) / E
    const Sample& prev = samples_.back();
    const double dt = tau - prev.tau;
    const double energy = sample.total_energy_of_motion();
    const double lost = sample.counters.pair_energy_dissipated - prev.counters.pair_energy_dissipated;
    sample.cooling_rate = (dt > 0.0 && energy > 0.0) ? lost / dt / energy : 0.0;
  }
  samples_.push_back(std::move(sample));
}

// The first pass: every sum that needs only one particle, each summed over
// i = 0, 1, ... N - 1 in order (so to the last bit what one loop per
// quantity would give).
void Sampler::sum_particles(double tau, ParticleSums& sums) {
  const std::size_t n = species_.size();
  const bool starting = !displacing_ && tau >= -sampling_grid::kTolerance * run_.sample_interval;
  if (starting) {
    displacement_.assign(3 * n, 0.0);
    previous_position_.resize(3 * n);
  }
  const bool tracking = displacing_ || starting;
  const double surface = capture_.plate_height;
  const bool rotating = capture_.rotating;
  const bool profiling = this->profiling(tau);
  ProfileSample profile;
  if (profiling) profile = start_profile_sample(tau);
  for (std::uint32_t i = 0; i < n; ++i) {
    const double* r = &position_[3 * static_cast<std::size_t>(i)];
    const double* v = &velocity_[3 * static_cast<std::size_t>(i)];
    const std::uint8_t a = species_[i];
    const double m = model_.mass[a];
    // energies, momentum and the moments of the velocity distribution
    const double x2 = v[0] * v[0], y2 = v[1] * v[1], z2 = v[2] * v[2];
    const double v2 = x2 + y2 + z2;
    sums.kinetic[a] += 0.5 * m * v2;
    for (int d = 0; d < 3; ++d) sums.momentum[d] += m * v[d];
    sums.potential += m * model_.gravity * r[2];
    sums.moments[3 * a] += v2;
    sums.moments[3 * a + 1] += v2 * v2;
    sums.moments[3 * a + 2] += x2 * x2 + y2 * y2 + z2 * z2;
    if (model_.vibrated) {
      const double h = r[2] - surface;
      sums.height[a] += h;
      sums.height2[a] += h * h;
    }
    if (tracking) sums.displacement2[a] += step_displacement(i, r, starting);
    if (rotating) {
      const double* w = &spin_[3 * static_cast<std::size_t>(i)];
      sums.rotational[a] += 0.5 * model_.moment_of_inertia(a) * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    }
    if (profiling) add_to_profile(profile, a, r[2], m * v2);
  }
  displacing_ = tracking;
  if (profiling) finish_profile_sample(profile);
}

// Particle i's displacement since tau = 0, moved on to its position r now,
// and its square (over the axes of the mean-square displacement).
//
// Displacements are unwrapped: along a periodic axis the step since the
// previous sample is taken as the nearest image, dx - L round(dx / L), which
// is the true step while no particle moves half a box side between two
// samples (|v| sample_interval < L / 2; docs/model.md). The origin is the
// first sample at tau >= 0 (`starting`). round(dx / L) is 0 whenever
// |dx| < L / 2 (then the rounded quotient is below 1/2 too), so the division
// is skipped there, bit for bit the same.
inline double Sampler::step_displacement(std::uint32_t i, const double* r, bool starting) {
  double* previous = &previous_position_[3 * static_cast<std::size_t>(i)];
  double* moved = &displacement_[3 * static_cast<std::size_t>(i)];
  for (std::size_t d = 0; d < 3 && !starting; ++d) {
    double step = r[d] - previous[d];
    const double edge = model_.box[d];
    if (model_.periodic[d] && std::fabs(step) >= 0.5 * edge) step -= edge * std::round(step / edge);
    moved[d] += step;
  }
  for (std::size_t d = 0; d < 3; ++d) previous[d] = r[d];
  const std::size_t axes = model_.periodic[2] ? 3 : 2;
  double moved2 = 0.0;
  for (std::size_t d = 0; d < axes; ++d) moved2 += moved[d] * moved[d];
  return moved2;
}

// The height profiles of the second half: one sample's particle counts per
// [bin][a] are counted whole and added at the end (exact: whole numbers);
// the sums of m v^2 go straight into the run's and the time block's tables.
Sampler::ProfileSample Sampler::start_profile_sample(double tau) {
  const std::size_t s = model_.species;
  const double half = 0.5 * run_.time;
  const auto block = static_cast<std::size_t>(
      std::clamp(std::floor((tau - half) / half * static_cast<double>(kProfileBlocks)), 0.0, kProfileBlocks - 1.0));
  ProfileSample p;
  p.hits.assign(bins_ * s, 0);
  p.block_count = &block_count_[block * bins_ * s];
  p.block_mv2 = &block_mv2_[block * bins_ * s];
  return p;
}

inline void Sampler::add_to_profile(ProfileSample& p, std::uint8_t a, double z, double mv2) {
  // truncation is floor here: a height below 0 goes to bin 0 either way
  const long bin = std::clamp(static_cast<long>(z / bin_width_), 0L, static_cast<long>(bins_) - 1);
  const std::size_t k = static_cast<std::size_t>(bin) * model_.species + a;
  ++p.hits[k];
  profile_mv2_[k] += mv2;
  p.block_mv2[k] += mv2;
}

void Sampler::finish_profile_sample(const ProfileSample& p) {
  for (std::size_t k = 0; k < p.hits.size(); ++k) {
    profile_count_[k] += p.hits[k];
    p.block_count[k] += p.hits[k];
  }
  ++profile_samples_;
}

// The sample's observables from the first pass's sums (the velocity
// histograms are the second pass's).
Sample Sampler::summarize(const ParticleSums& sums) const {
  const std::size_t s = model_.species;
  const Capture& c = capture_;
  const double tau = c.tau;
  Sample out;
  out.tau = tau;
  out.kinetic_energy = sums.kinetic;
  out.temperature.assign(s, 0.0);
  out.mean_square_velocity.assign(s, 0.0);
  for (int d = 0; d < 3; ++d) out.momentum[d] = sums.momentum[d];
  out.potential_energy = sums.potential;
  out.sonine_a2.assign(s, kNaN);
  out.velocity_kurtosis.assign(s, kNaN);
  out.mean_square_displacement.assign(s, kNaN);
  for (std::size_t a = 0; a < s; ++a) {
    const double count = static_cast<double>(species_count_[a]);
    if (count == 0) continue;
    out.temperature[a] = 2.0 * out.kinetic_energy[a] / (3.0 * count);
    out.mean_square_velocity[a] = sums.moments[3 * a] / (3.0 * count);
    // Sonine a2 and component kurtosis (docs/model.md) from sum v^2, v^4, v_d^4
    const double v2 = sums.moments[3 * a], v4 = sums.moments[3 * a + 1], component4 = sums.moments[3 * a + 2];
    if (v2 > 0.0) {
      out.sonine_a2[a] = 0.6 * count * v4 / (v2 * v2) - 1.0;
      out.velocity_kurtosis[a] = 3.0 * count * component4 / (v2 * v2);
    }
    if (displacing_) out.mean_square_displacement[a] = sums.displacement2[a] / count;
  }
  // T_A/T_B is undefined (NaN, not a made-up 1) with one species, when either
  // species is empty, or when the second is at rest
  const bool defined = s >= 2 && species_count_[0] > 0 && species_count_[1] > 0 && out.temperature[1] > 0.0;
  out.temperature_ratio = defined ? out.temperature[0] / out.temperature[1] : kNaN;
  if (c.rotating) {
    out.rotational_energy = sums.rotational;
    out.rotational_temperature.assign(s, 0.0);
    for (std::size_t a = 0; a < s; ++a) {
      const double count = static_cast<double>(species_count_[a]);
      if (count > 0) out.rotational_temperature[a] = 2.0 * out.rotational_energy[a] / (3.0 * count);
    }
  }
  if (model_.vibrated) summarize_heights(sums, out);
  out.counters = c.counters;
  out.riding = c.riding;
  out.plate_height = c.plate_height;
  out.plate_velocity = c.plate_velocity;
  // relaxation is elastic: no cooling
  const std::vector<double> elastic(model_.species * model_.species, 1.0);
  if (c.rotating || model_.viscoelastic) {
    const bool inelastic = tau >= 0.0;
    out.enskog_cooling_rate = enskog_cooling_rate(
        model_, species_count_, out, inelastic ? c.restitution : elastic,
        inelastic && c.rotating ? c.tangential_restitution : std::vector<double>{}, inelastic && model_.viscoelastic);
  } else {
    out.enskog_cooling_rate =
        enskog_cooling_rate(model_, species_count_, out.temperature, tau < 0.0 ? elastic : c.restitution);
  }
  return out;
}

// Each species' mean height above the plate's surface and its spread, and
// the ratio of the first two species' mean heights.
void Sampler::summarize_heights(const ParticleSums& sums, Sample& out) const {
  const std::size_t s = model_.species;
  out.mean_height.assign(s, kNaN);
  out.height_spread.assign(s, kNaN);
  for (std::size_t a = 0; a < s; ++a) {
    const double count = static_cast<double>(species_count_[a]);
    if (count == 0) continue;
    const double mean = sums.height[a] / count;
    out.mean_height[a] = mean;
    out.height_spread[a] = std::sqrt(std::max(0.0, sums.height2[a] / count - mean * mean));
  }
  const bool defined = s >= 2 && species_count_[0] > 0 && species_count_[1] > 0 && out.mean_height[1] > 0.0;
  out.height_ratio = defined ? out.mean_height[0] / out.mean_height[1] : kNaN;
}

// The VACF's new origins at tau_w + o * spacing: the velocities of now.
void Sampler::add_origins(double tau) {
  for (std::size_t w = 0; w < run_.vacf_waiting_times.size(); ++w) {
    for (int o = 0; o < run_.vacf_origins; ++o) {
      const double origin = run_.vacf_waiting_times[w] + o * run_.vacf_origin_spacing;
      if (!sampling_grid::same_time(origin, tau, run_.sample_interval)) continue;
      Origin org;
      org.waiting_time = w;
      org.tau = tau;
      org.velocity.resize(velocity_.size());
      for (std::size_t k = 0; k < velocity_.size(); ++k) org.velocity[k] = static_cast<float>(velocity_[k]);
      origins_.push_back(std::move(org));
      ++origins_used_[w];
    }
  }
}

// The second pass: each species' velocity histograms in its thermal-speed
// units (which need the temperatures of the first pass).
void Sampler::histogram(const ParticleSums& sums, Sample& out) const {
  namespace vb = velocity_bins;
  const std::size_t s = model_.species;
  // c / bin width per unit velocity: 1 / (sqrt(2 T_a / m_a) w) = sqrt(3 N_a / (2 sum v^2)) / w
  std::vector<double> scale(s, 0.0);
  for (std::size_t a = 0; a < s; ++a) {
    const double count = static_cast<double>(species_count_[a]);
    const double v2 = sums.moments[3 * a];
    if (count > 0 && v2 > 0.0) scale[a] = std::sqrt(1.5 * count / v2) / vb::kWidth;
  }
  // counts: bin k of c_d holds (c_d + kComponentMax) / w in [k, k + 1)
  constexpr double offset = vb::kComponentMax / vb::kWidth;
  std::vector<std::uint32_t> components(s * vb::kComponentBins, 0), speeds(s * vb::kSpeedBins, 0);
  const std::size_t n = species_.size();
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint8_t a = species_[i];
    const double* v = &velocity_[3 * static_cast<std::size_t>(i)];
    if (scale[a] == 0.0) continue;
    double speed2 = 0.0;  // (|c| / w)^2
    for (int d = 0; d < 3; ++d) {
      const double x = v[d] * scale[a];
      speed2 += x * x;
      const double bin = x + offset;  // a NaN fails both tests
      if (bin >= 0.0 && bin < static_cast<double>(vb::kComponentBins))
        ++components[a * vb::kComponentBins + static_cast<std::size_t>(bin)];
    }
    const double bin = std::sqrt(speed2);
    if (bin < static_cast<double>(vb::kSpeedBins)) ++speeds[a * vb::kSpeedBins + static_cast<std::size_t>(bin)];
  }
  // counts to probability densities: the components' over 3 N_a values, the speeds' over N_a
  out.velocity_distribution.assign(s * vb::kComponentBins, 0.0);
  out.speed_distribution.assign(s * vb::kSpeedBins, 0.0);
  for (std::size_t a = 0; a < s; ++a) {
    const double count = static_cast<double>(species_count_[a]);
    if (count == 0) continue;
    for (std::size_t k = 0; k < vb::kComponentBins; ++k)
      out.velocity_distribution[a * vb::kComponentBins + k] = components[a * vb::kComponentBins + k] / (3.0 * count * vb::kWidth);
    for (std::size_t k = 0; k < vb::kSpeedBins; ++k)
      out.speed_distribution[a * vb::kSpeedBins + k] = speeds[a * vb::kSpeedBins + k] / (count * vb::kWidth);
  }
}

// Every live VACF origin against now: the per-species mean of
// v(tau_origin) . v(tau) into the [k][w][a] table, one origin at a time (a run
// may keep tens of origins live; each is streamed once).
void Sampler::correlate(double tau) {
  const std::size_t s = model_.species;
  const std::size_t n = species_.size();
  std::vector<double> dot(s);
  for (const Origin& org : origins_) {
    const long k = sampling_grid::index(tau - org.tau, run_.sample_interval);
    if (k < 0 || static_cast<std::size_t>(k) >= lags_) continue;
    std::fill(dot.begin(), dot.end(), 0.0);
    for (std::uint32_t i = 0; i < n; ++i) {
      const float* v0 = &org.velocity[3 * static_cast<std::size_t>(i)];
      const double* v = &velocity_[3 * static_cast<std::size_t>(i)];
      dot[species_[i]] += v0[0] * v[0] + v0[1] * v[1] + v0[2] * v[2];
    }
    const std::size_t reached = (static_cast<std::size_t>(k) + 1) * run_.vacf_waiting_times.size() * s;
    if (vacf_sum_.size() < reached) {
      vacf_sum_.resize(reached, 0.0);
      vacf_count_.resize(reached, 0);
    }
    for (std::size_t a = 0; a < s; ++a) {
      if (species_count_[a] == 0) continue;
      const std::size_t slot = vacf_slot(org.waiting_time, static_cast<std::size_t>(k), a);
      vacf_sum_[slot] += dot[a] / static_cast<double>(species_count_[a]);
      ++vacf_count_[slot];
    }
  }
}

VacfResult Sampler::vacf() const {
  wait();
  const std::size_t s = model_.species;
  const std::size_t waits = run_.vacf_waiting_times.size();
  VacfResult out;
  out.waiting_times = run_.vacf_waiting_times;
  for (std::size_t k = 0; k < lags_; ++k) out.lag.push_back(static_cast<double>(k) * run_.sample_interval);
  out.species = s;
  out.origins_used = origins_used_;
  out.raw.assign(waits * lags_ * s, kNaN);
  out.normalized.assign(out.raw.size(), kNaN);
  out.paper_form.assign(out.raw.size(), kNaN);
  const std::size_t reached = vacf_sum_.size() / std::max<std::size_t>(1, waits * s);  // lags with sums
  for (std::size_t w = 0; w < waits; ++w)
    for (std::size_t k = 0; k < reached; ++k)
      for (std::size_t a = 0; a < s; ++a) {
        const std::size_t slot = vacf_slot(w, k, a);
        if (vacf_count_[slot] > 0)
          out.raw[(w * lags_ + k) * s + a] = vacf_sum_[slot] / static_cast<double>(vacf_count_[slot]);
      }
  for (std::size_t w = 0; w < out.waiting_times.size(); ++w) {
    // chi_a = T_a / T at tau_w and the integral of the measured cooling rate
    const long first = sampling_grid::index(out.waiting_times[w] - (samples_.empty() ? 0.0 : samples_.front().tau),
                                            run_.sample_interval);
    const bool have_origin_sample = first >= 0 && static_cast<std::size_t>(first) < samples_.size();
    double integral = 0.0;
    for (std::size_t k = 0; k < lags_; ++k) {
      const std::size_t sample_index = have_origin_sample ? static_cast<std::size_t>(first) + k : samples_.size();
      if (k > 0 && sample_index < samples_.size())
        integral += integrated_cooling(samples_[sample_index - 1], samples_[sample_index]);
      for (std::size_t a = 0; a < s; ++a) {
        const double c0 = out.raw[(w * lags_) * s + a];
        const std::size_t slot = (w * lags_ + k) * s + a;
        if (std::isnan(out.raw[slot]) || !(c0 != 0.0)) continue;
        out.normalized[slot] = out.raw[slot] / c0;
        if (have_origin_sample) {
          const Sample& at_wait = samples_[static_cast<std::size_t>(first)];
          double mean_t = 0.0;  // T = sum_b x_b T_b, x_b the actual number fractions
          for (std::size_t b = 0; b < s; ++b)
            mean_t += static_cast<double>(species_count_[b]) / static_cast<double>(model_.particles) * at_wait.temperature[b];
          const double chi = mean_t > 0.0 ? at_wait.temperature[a] / mean_t : kNaN;
          out.paper_form[slot] = chi * out.normalized[slot] * std::exp(integral);
        }
      }
    }
  }
  return out;
}

// Sample j changed, for each origin at or before it, the lag of tau_j from
// that origin: over samples first ... last, a run of lags per origin. The
// runs of one waiting time's origins are merged so that each value is given
// once.
std::vector<VacfPoint> Sampler::vacf_changes(std::size_t first_sample) const {
  wait();
  std::vector<VacfPoint> out;
  if (first_sample >= samples_.size() || lags_ == 0) return out;
  const std::size_t s = model_.species;
  const double from = samples_[first_sample].tau, to = samples_.back().tau;
  const std::size_t reached = vacf_sum_.size() / std::max<std::size_t>(1, run_.vacf_waiting_times.size() * s);
  if (reached == 0) return out;
  for (std::size_t w = 0; w < run_.vacf_waiting_times.size(); ++w) {
    std::vector<std::pair<std::size_t, std::size_t>> runs;  // [first lag, last lag]
    for (const Origin& org : origins_) {
      if (org.waiting_time != w || org.tau > to) continue;
      const long lo = org.tau >= from ? 0 : sampling_grid::index(from - org.tau, run_.sample_interval);
      const long hi = sampling_grid::index(to - org.tau, run_.sample_interval);
      const std::size_t last = std::min<std::size_t>(static_cast<std::size_t>(std::max(0L, hi)), reached - 1);
      if (lo < 0 || hi < 0 || static_cast<std::size_t>(lo) > last) continue;
      runs.emplace_back(static_cast<std::size_t>(lo), last);
    }
    std::sort(runs.begin(), runs.end());
    std::size_t next = 0;  // the first lag not given yet
    for (const auto& [lo, hi] : runs) {
      for (std::size_t k = std::max(lo, next); k <= hi; ++k) {
        VacfPoint p{w, k, std::vector<double>(s, kNaN)};
        for (std::size_t a = 0; a < s; ++a) {
          const std::size_t slot = vacf_slot(w, k, a);
          if (vacf_count_[slot] > 0) p.raw[a] = vacf_sum_[slot] / static_cast<double>(vacf_count_[slot]);
        }
        out.push_back(std::move(p));
      }
      next = std::max(next, hi + 1);
    }
  }
  return out;
}

namespace {

// The fit of ln T(z) = ln T0 - lambda z to one accumulated profile (count and
// sum of m v^2 per [bin][species]), weighted by the particles per bin, over
// the bins with particles; false with fewer than three such bins.
bool fit_temperature_profile(const double* count, const double* mv2, std::size_t bins, std::size_t species,
                             double bin_width, LineFit& fit) {
  std::vector<double> z, log_t, weight;
  for (std::size_t b = 0; b < bins; ++b) {
    double n = 0.0, sum = 0.0;
    for (std::size_t a = 0; a < species; ++a) {
      n += count[b * species + a];
      sum += mv2[b * species + a];
    }
    if (n > 0.0 && sum > 0.0) {
      z.push_back((static_cast<double>(b) + 0.5) * bin_width);
      log_t.push_back(std::log(sum / (3.0 * n)));
      weight.push_back(n);
    }
  }
  if (z.size() < 3) return false;
  fit = fit_line(z, log_t, weight);  // distinct bin centres: never degenerate
  return true;
}

}  // namespace

HeightProfiles Sampler::profiles() const {
  wait();
  const std::size_t s = model_.species;
  HeightProfiles p;
  p.samples = profile_samples_;
  p.bin_width = bin_width_;
  if (bins_ == 0 || profile_samples_ == 0) return p;
  const double bin_volume = model_.box[0] * model_.box[1] * bin_width_;
  p.z.resize(bins_);
  p.density.assign(bins_ * s, 0.0);
  p.temperature.assign(bins_ * s, kNaN);
  p.temperature_total.assign(bins_, kNaN);
  for (std::size_t b = 0; b < bins_; ++b) {
    p.z[b] = (static_cast<double>(b) + 0.5) * bin_width_;
    double count = 0.0, mv2 = 0.0;
    for (std::size_t a = 0; a < s; ++a) {
      const double c = profile_count_[b * s + a];
      p.density[b * s + a] = c / (bin_volume * static_cast<double>(profile_samples_));
      if (c > 0) p.temperature[b * s + a] = profile_mv2_[b * s + a] / (3.0 * c);
      count += c;
      mv2 += profile_mv2_[b * s + a];
    }
    if (count > 0) p.temperature_total[b] = mv2 / (3.0 * count);
  }
  LineFit fit;
  if (fit_temperature_profile(profile_count_.data(), profile_mv2_.data(), bins_, s, bin_width_, fit)) {
    p.fit_lambda = -fit.slope;
    p.fit_t0 = std::exp(fit.intercept);
  }
  // the error from the spread of the blocks' own fits
  std::vector<double> lambdas;
  for (std::size_t k = 0; k < kProfileBlocks; ++k) {
    const std::size_t at = k * bins_ * s;
    if (fit_temperature_profile(&block_count_[at], &block_mv2_[at], bins_, s, bin_width_, fit))
      lambdas.push_back(-fit.slope);
  }
  p.fit_lambda_stderr = mean_and_error(lambdas).error;  // NaN with fewer than two blocks
  p.fit_lambda_blocks = lambdas.size();
  return p;
}

template <class Archive>
void transfer(Archive& a, Sample& s) {
  a.field(s.tau);
  a.field(s.kinetic_energy);
  a.field(s.temperature);
  a.field(s.mean_square_velocity);
  a.field(s.rotational_energy);
  a.field(s.rotational_temperature);
  a.field(s.momentum);
  a.field(s.potential_energy);
  a.field(s.temperature_ratio);
  a.field(s.cooling_rate);
  a.field(s.enskog_cooling_rate);
  a.field(s.mean_height);
  a.field(s.height_spread);
  a.field(s.height_ratio);
  a.field(s.sonine_a2);
  a.field(s.velocity_kurtosis);
  a.field(s.velocity_distribution);
  a.field(s.speed_distribution);
  a.field(s.mean_square_displacement);
  transfer(a, s.counters);
  a.field(s.riding);
  a.field(s.plate_height);
  a.field(s.plate_velocity);
}

template <class Archive>
void Sampler::transfer_state(Archive& a) {
  a.sequence(samples_, [&](Sample& s) { transfer(a, s); });
  a.sequence(origins_, [&](Origin& o) {
    a.field(o.waiting_time);
    a.field(o.tau);
    a.field(o.velocity);
  });
  a.field(vacf_sum_);
  a.field(vacf_count_);
  a.field(origins_used_);
  a.field(profile_count_);
  a.field(profile_mv2_);
  a.field(profile_samples_);
  a.field(block_count_);
  a.field(block_mv2_);
  a.field(previous_position_);
  a.field(displacement_);
  a.field(displacing_);
}

void Sampler::save(ArchiveWriter& out) const {
  wait();
  const_cast<Sampler*>(this)->transfer_state(out);
}

void Sampler::load(ArchiveReader& in) {
  wait();
  transfer_state(in);
}

std::size_t Sampler::memory_bytes() const {
  wait();
  std::size_t bytes = (vacf_sum_.capacity() + profile_count_.capacity() + profile_mv2_.capacity()) * sizeof(double) +
                      vacf_count_.capacity() * sizeof(std::uint64_t);
  for (const Origin& o : origins_) bytes += o.velocity.capacity() * sizeof(float);
  for (const Sample& x : samples_)
    bytes += (x.velocity_distribution.capacity() + x.speed_distribution.capacity()) * sizeof(double);
  bytes += (position_.capacity() + velocity_.capacity() + spin_.capacity() + previous_position_.capacity() +
            displacement_.capacity()) *
               sizeof(double) +
           species_.capacity();
  return bytes;
}

namespace {

// The species that have particles: a species whose fraction rounds to no
// particle has no temperature and takes no part (rather than making the
// whole rate 0).
std::vector<std::size_t> present_species(const Model& model, const std::vector<std::size_t>& counts) {
  std::vector<std::size_t> present;
  for (std::size_t a = 0; a < model.species; ++a)
    if (counts[a] > 0) present.push_back(a);
  return present;
}

// The mixture of those species at their actual number densities, with the
// entries of the pair matrices that concern them; false when one is at rest.
bool present_mixture(const Model& model, const std::vector<std::size_t>& counts, const std::vector<double>& temperature,
                     const std::vector<double>& restitution, theory::Mixture& mix, std::vector<double>& t) {
  const std::vector<std::size_t> present = present_species(model, counts);
  for (const std::size_t a : present) {
    if (!(temperature[a] > 0.0)) return false;  // a species at rest: no rate to speak of
    mix.number_density.push_back(static_cast<double>(counts[a]) / model.volume());
    mix.diameter.push_back(model.diameter[a]);
    mix.mass.push_back(model.mass[a]);
    t.push_back(temperature[a]);
  }
  for (const std::size_t a : present)
    for (const std::size_t b : present) mix.restitution.push_back(restitution[a * model.species + b]);
  return true;
}

std::vector<double> present_entries(const Model& model, const std::vector<std::size_t>& counts,
                                    const std::vector<double>& values, bool matrix) {
  std::vector<double> out;
  const std::vector<std::size_t> present = present_species(model, counts);
  for (const std::size_t a : present) {
    if (!matrix) out.push_back(values[a]);
    else
      for (const std::size_t b : present) out.push_back(values[a * model.species + b]);
  }
  return out;
}

}  // namespace

// The mixture at the mean density of the box: in the vibrated box this is the
// cooling rate a homogeneous gas at the measured T_a would have.
double enskog_cooling_rate(const Model& model, const std::vector<std::size_t>& counts,
                           const std::vector<double>& temperature, const std::vector<double>& restitution) {
  theory::Mixture mix;
  std::vector<double> t;
  if (!present_mixture(model, counts, temperature, restitution, mix, t)) return 0.0;
  return theory::total_cooling_rate(mix, t);
}

double enskog_cooling_rate(const Model& model, const std::vector<std::size_t>& counts, const Sample& sample,
                           const std::vector<double>& restitution, const std::vector<double>& tangential,
                           bool viscoelastic) {
  theory::Mixture mix;
  std::vector<double> t;
  if (!present_mixture(model, counts, sample.temperature, restitution, mix, t)) return 0.0;
  theory::Contacts contacts;
  std::vector<double> t_rot;
  if (!tangential.empty()) {
    contacts.inertia = present_entries(model, counts, model.inertia, false);
    contacts.tangential_restitution = present_entries(model, counts, tangential, true);
    t_rot = present_entries(model, counts, sample.rotational_temperature, false);
  }
  if (viscoelastic) contacts.viscoelastic_delta = present_entries(model, counts, model.pair_delta, true);
  return theory::energy_cooling_rate(mix, contacts, t, t_rot);
}

}  // namespace granmix
