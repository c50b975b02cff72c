// `granmix run`: load and check the config, simulate with a progress display,
// write the HDF5 file atomically, print a one-screen summary.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "campaign/job.hpp"
#include "cli/memory_check.hpp"
#include "cli/progress.hpp"
#include "cli/run_one.hpp"
#include "cli_checks.hpp"
#include "commands.hpp"
#include "granmix/simulation.hpp"
#include "io/atomic_file.hpp"
#include "io/config.hpp"
#include "io/h5_writer.hpp"
#include "render_common.hpp"

namespace granmix::cli {
namespace {

// Advance in batches of events, not of simulated time, so the progress line
// and Ctrl-C stay responsive even when the simulated time crawls.
bool simulate(Simulation& sim, bool quiet, campaign::CheckpointWriter& checkpoints) {
  const RunSpec& run = sim.spec().run;
  Progress progress(quiet, -run.relax_time, run.time);
  progress.resumed_at(sim.tau(), sim.counters().pair_collisions);
  bool reported = false;
  WallStallWatch stall(sim.counters());
  const bool done = run_to_end(
      sim, [] { return !interrupted(); },
      [&] {
        if (const std::string note = stall.check(sim); !note.empty()) {
          progress.finish();
          std::fprintf(stderr, "granmix run: note: %s\n", note.c_str());
        }
        progress.update(phase_name(sim.phase()), sim.tau(), sim.counters().pair_collisions);
        checkpoints.tick(sim);
        if (!reported && !checkpoints.error().empty()) {
          progress.finish();
          std::fprintf(stderr, "granmix run: %s (the run goes on)\n", checkpoints.error().c_str());
          reported = true;
        }
      });
  progress.finish();
  return done;
}

template <class Get>
double mean_over_last_half(const std::vector<Sample>& samples, double time, Get get) {
  double sum = 0.0;
  int n = 0;
  for (const Sample& s : samples) {
    if (s.tau >= 0.5 * time) {
      sum += get(s);
      ++n;
    }
  }
  return n ? sum / n : NAN;
}

// The energy line: E(tau_end)/E(0), what the plate put in and the
// collisions took out, and the balance's residual (E translational plus,
// for rough spheres, rotational, in the balance).
void print_energy(const std::vector<Sample>& samples) {
  const Sample& first = samples.front();
  const Sample& last = samples.back();
  const Sample* at_zero = &first;
  for (const Sample& s : samples)
    if (s.tau <= 0.0) at_zero = &s;
  const double e0 = at_zero->total_kinetic_energy();
  const double balance = (last.total_energy_of_motion() + last.potential_energy) -
                         (first.total_energy_of_motion() + first.potential_energy) -
                         (last.counters.energy_injected - first.counters.energy_injected) +
                         (last.counters.energy_dissipated - first.counters.energy_dissipated);
  if (e0 > 0.0) {
    std::printf("  energy      E(tau_end)/E(0) = %.4f; injected %.4g, dissipated %.4g, balance residual %.2e\n",
                last.total_kinetic_energy() / e0, last.counters.energy_injected, last.counters.energy_dissipated,
                balance / e0);
  } else {  // e.g. initial_temperature = 0
    std::printf("  energy      E(0) = 0 (no motion at tau = 0); E(tau_end) = %.4g, injected %.4g, dissipated %.4g\n",
                last.total_kinetic_energy(), last.counters.energy_injected, last.counters.energy_dissipated);
  }
}

// Each species at the end, and T_A/T_B at the end and over the second half.
void print_species(const Spec& spec, const std::vector<Sample>& samples) {
  const Sample& last = samples.back();
  const std::vector<std::size_t> counts = species_counts(spec.system);
  for (std::size_t a = 0; a < spec.system.species.size(); ++a) {
    std::printf("  species %-3s m = %-5g N = %-8zu T(tau_end) = %.4g  <v^2>/3 = %.4g\n",
                spec.system.species[a].name.c_str(), spec.system.species[a].mass, counts[a], last.temperature[a],
                last.mean_square_velocity[a]);
  }
  if (spec.system.species.size() < 2) return;
  const double mean = mean_over_last_half(samples, spec.run.time, [](const Sample& s) { return s.temperature_ratio; });
  if (std::isfinite(last.temperature_ratio) && std::isfinite(mean))
    std::printf("  T_A/T_B     %.4f at the end, %.4f averaged over the second half\n", last.temperature_ratio, mean);
  else
    std::printf("  T_A/T_B     undefined (a species without particles, or at rest)\n");
}

// Rough spheres: E_rot/E_tr, and each species' T_rot / T at the end and over
// the second half.
void print_rotation(const Spec& spec, const std::vector<Sample>& samples) {
  const Sample& last = samples.back();
  if (last.rotational_temperature.empty()) return;
  std::printf("  rotation    E_rot/E_tr = %.4g;", last.total_rotational_energy() / last.total_kinetic_energy());
  for (std::size_t a = 0; a < spec.system.species.size(); ++a) {
    const double mean = mean_over_last_half(samples, spec.run.time, [a](const Sample& s) { return s.rotation_ratio(a); });
    std::printf(" T_rot/T %s %.4f (end), %.4f (second half)", spec.system.species[a].name.c_str(), last.rotation_ratio(a),
                mean);
    if (a + 1 < spec.system.species.size()) std::printf(",");
  }
  std::printf("\n");
}

// A vibrated box: each species' mean height above the plate and its spread
// at the end, and the ratio of the first two over the second half.
void print_heights(const Spec& spec, const std::vector<Sample>& samples) {
  const Sample& last = samples.back();
  if (last.mean_height.size() != spec.system.species.size()) return;
  std::printf("  heights     <z - z_b> (spread) at the end:");
  for (std::size_t a = 0; a < spec.system.species.size(); ++a)
    std::printf(" %s %.4g (%.3g)%s", spec.system.species[a].name.c_str(), last.mean_height[a], last.height_spread[a],
                a + 1 < spec.system.species.size() ? "," : "");
  if (spec.system.species.size() >= 2) {
    const double mean = mean_over_last_half(samples, spec.run.time, [](const Sample& s) { return s.height_ratio; });
    std::printf("; %s/%s %.4f at the end, %.4f averaged over the second half", spec.system.species[0].name.c_str(),
                spec.system.species[1].name.c_str(), last.height_ratio, mean);
  }
  std::printf("\n");
}

void print_profile(const HeightProfiles& p, int bins) {
  if (p.samples > 0 && !std::isfinite(p.fit_lambda)) {
    std::printf("  profile     no fit of T(z) (it needs 3 or more height bins with particles; profiles.bins = %d)\n",
                bins);
  } else if (p.samples > 0) {
    const double lambda = p.fit_lambda;  // negative when T grows with height
    std::printf("  profile     T(z) = %.4g exp(%c%.4g z), lambda = %.4g +- %.2g (%llu samples; error from %zu time blocks)\n",
                p.fit_t0, lambda < 0.0 ? '+' : '-', std::abs(lambda), lambda, p.fit_lambda_stderr,
                (unsigned long long)p.samples, p.fit_lambda_blocks);
  }
}

// A(tau_w, tau_w + lag) per species at the sampled lags nearest to 1, 5 and
// 20 (never 0, where A = 1), each labelled with its own value: with
// sample_interval = 3 they are 3 and 6.
void print_vacf(const VacfResult& v, double sample_interval) {
  for (std::size_t w = 0; w < v.waiting_times.size(); ++w) {
    std::printf("  VACF tw=%-5g", v.waiting_times[w]);
    int shown = 0;
    std::size_t previous = 0;
    for (double lag : {1.0, 5.0, 20.0}) {
      const auto k = static_cast<std::size_t>(std::max(1L, std::lround(lag / sample_interval)));
      if (k >= v.lag.size() || k == previous) continue;
      previous = k;
      bool inside = false;  // NaN for every species: tau_w + lag lies beyond the run
      for (std::size_t a = 0; a < v.species; ++a) inside = inside || std::isfinite(v.at(v.normalized, w, k, a));
      if (!inside) continue;
      std::printf("  A(+%g) =", v.lag[k]);
      for (std::size_t a = 0; a < v.species; ++a) std::printf(" %.3f", v.at(v.normalized, w, k, a));
      ++shown;
    }
    if (shown == 0) std::printf("  (no lag near 1, 5 or 20 left before the end of the run)");
    std::printf("\n");
  }
}

void print_summary(const Simulation& sim, const io::RunOutput& out, const std::string& path) {
  const Spec& spec = sim.spec();
  const Counters& c = out.counters;
  const auto& samples = out.samples;
  std::printf("granmix run: %zu particles, %zu species, %s box %.2f x %.2f x %.2f, n = %g\n", spec.system.particles,
              spec.system.species.size(), spec.system.boundary == Boundary::vibrated ? "vibrated" : "periodic",
              out.box[0], out.box[1], out.box[2], spec.system.number_density);
  std::printf("  time        relaxation %g + inelastic %g, wall %.1f s, %.3g collisions/s\n", spec.run.relax_time,
              spec.run.time, out.wall_seconds, out.collisions_per_second);
  std::printf("  events      %llu (collisions %llu, cell crossings %llu, plate %llu, lid %llu, stale %llu)\n",
              (unsigned long long)c.events, (unsigned long long)c.pair_collisions,
              (unsigned long long)c.cell_crossings, (unsigned long long)c.plate_contacts,
              (unsigned long long)c.lid_contacts, (unsigned long long)c.stale_events);
  std::printf("  TC model    %llu collisions made elastic, %llu of them at the walls (tc = %g)\n",
              (unsigned long long)c.tc_activations, (unsigned long long)c.tc_wall_activations, spec.system.tc);
  if (samples.empty()) return;
  // run.time need not be a multiple of sample_interval: then the last sample,
  // which the lines below quote as tau_end, comes before the run's end (the
  // counts on the events line are the end's).
  const Sample& last = samples.back();
  if (std::abs(last.tau - spec.run.time) > 1e-9 * std::max(1.0, spec.run.time))
    std::printf("  samples     the last at tau = %g, before the end (run.time = %g, sample_interval = %g): it is the "
                "tau_end below\n",
                last.tau, spec.run.time, spec.run.sample_interval);
  print_energy(samples);
  print_species(spec, samples);
  print_rotation(spec, samples);
  std::printf("  cooling     measured zeta = %.4g, Enskog zeta = %.4g (last sample)\n", last.cooling_rate,
              last.enskog_cooling_rate);
  print_heights(spec, samples);
  print_profile(out.profiles, spec.run.profile_bins);
  print_vacf(out.vacf, spec.run.sample_interval);
  std::printf("  output      %s\n", path.c_str());
}

}  // namespace

namespace {
// A fraction too small for N rounds to no particle: allowed (a single
// particle of a binary config is the bouncing-ball problem), but said.
void note_empty_species(const SystemSpec& sys) {
  const std::vector<std::size_t> counts = species_counts(sys);
  for (std::size_t a = 0; a < counts.size(); ++a) {
    if (counts[a] == 0)
      std::fprintf(stderr, "granmix run: note: species %s gets no particles (fraction %s of %zu)\n",
                   sys.species[a].name.c_str(), shortest_text(sys.species[a].fraction).c_str(), sys.particles);
  }
}

// Where `granmix run -o OUT` keeps its checkpoint: OUT.ckpt beside OUT.
std::filesystem::path run_checkpoint_path(const std::string& output) { return output + ".ckpt"; }

// An earlier run of the same output killed with SIGKILL (out of memory, a
// batch system's hard limit) left OUT.partial-<pid> and OUT.ckpt.partial-<pid>,
// which nothing reads (a restart continues from OUT.ckpt): remove them.
void remove_files_of_killed_runs(const std::string& output) {
  for (const std::filesystem::path& file : {std::filesystem::path(output), run_checkpoint_path(output)})
    for (const std::filesystem::path& stale : io::remove_stale_temporaries(file))
      std::fprintf(stderr, "granmix run: note: removed %s, left by a run that was killed\n", stale.string().c_str());
}
}  // namespace

int run(const RunOptions& options) {
  io::Config config;
  const auto load = [&] {
    config = io::load_config(options.config, options.overrides);
    if (const std::string problem = memory_problem(config.spec, 1); !problem.empty()) throw SpecError(problem);
    io::check_output_writable(options.output);
    std::error_code ec;  // false when the output does not exist yet
    if (std::filesystem::equivalent(options.config, options.output, ec))
      throw io::OutputError("cannot write output '" + options.output + "': it is the config file itself");
    io::check_output_writable(run_checkpoint_path(options.output));  // e.g. not a directory
  };
  if (const int status = check_input(load); status != kExitOk) return status;
  note_empty_species(config.spec.system);
  remove_files_of_killed_runs(options.output);
  stop_on_interrupt();
  try {
    const auto started = std::chrono::steady_clock::now();
    const std::filesystem::path checkpoint = run_checkpoint_path(options.output);
    campaign::RunStart start;
    Simulation sim = campaign::start_run(config.spec, checkpoint, start);
    if (!start.note.empty()) std::fprintf(stderr, "granmix run: %s\n", start.note.c_str());
    if (start.resumed)
      std::fprintf(stderr, "granmix run: resumed from %s at tau = %s\n", checkpoint.string().c_str(),
                   num(start.tau, "%.6g").c_str());
    campaign::CheckpointWriter checkpoints(checkpoint, config.spec, options.checkpoint_every, start.wall_before,
                                           started);
    if (!simulate(sim, options.quiet, checkpoints)) {
      std::string message = "interrupted at tau = " + num(sim.tau(), "%.6g") + "; no output written";
      message += checkpoints.save(sim)
                     ? "; " + checkpoint.string() + " keeps the progress: the same command continues from there"
                     : "; " + checkpoints.error();
      print_error(message);
      return kExitInterrupted;
    }
    const io::RunOutput out = io::make_run_output(sim, config.resolved_toml, checkpoints.wall_seconds());
    io::write_run(options.output, out);
    std::error_code ec;
    if (std::filesystem::is_regular_file(checkpoint, ec)) std::filesystem::remove(checkpoint, ec);
    print_summary(sim, out, options.output);
  } catch (const SpecError& e) {
    print_error(e.what());
    return kExitBadInput;
  } catch (const io::OutputError& e) {
    print_error(e.what());
    return kExitFailure;
  }
  return kExitOk;
}

void add_run_command(CLI::App& app, int& exit_status) {
  auto options = std::make_shared<RunOptions>();
  auto* cmd = app.add_subcommand("run", "Simulate one run from a TOML config and write an HDF5 file");
  cmd->add_option("config", options->config, "TOML config file (see assets/quick.toml)")->required();
  cmd->add_option("-o,--output", options->output, "HDF5 output file")->required();
  cmd->add_option("--set", options->overrides, "Override a config value: section.key=value (repeatable)");
  cmd->add_flag("-q,--quiet", options->quiet, "No progress display");
  cmd->add_option("--checkpoint-every", options->checkpoint_every,
                  "Seconds of wall time between checkpoints in OUTPUT.ckpt (0: only when interrupted); "
                  "the same command continues from a checkpoint of the same config")
      ->check(non_negative_number())
      ->default_val(600);
  cmd->callback([options, &exit_status] { exit_status = run(*options); });
}

}  // namespace granmix::cli
