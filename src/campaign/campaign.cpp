// `granmix campaign` on one machine, and the pieces the MPI driver shares.
#include "campaign/campaign.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <set>
#include <thread>

#include "campaign/aggregate.hpp"
#include "campaign/mpi.hpp"
#include "cli/errors.hpp"
#include "cli/interrupt.hpp"
#include "cli/memory_check.hpp"
#include "cli/progress.hpp"
#include "io/atomic_file.hpp"

namespace granmix::campaign {

namespace fs = std::filesystem;

namespace {

int env_int(const char* name) {
  const char* v = std::getenv(name);
  if (!v || !*v) return 0;
  char* end = nullptr;
  const long x = std::strtol(v, &end, 10);
  return end && *end == '\0' && x > 0 ? static_cast<int>(x) : 0;
}

std::string plural(std::size_t n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

}  // namespace

#ifndef GRANMIX_WITH_MPI
bool mpi_available() { return false; }
int run_campaign_mpi(const CampaignOptions&) {
  cli::print_error("this granmix was built without MPI");
  return cli::kExitBadInput;
}
#endif

namespace {
void stop_on_interrupt() {
  cli::stop_on_interrupt(
      "second interrupt: stopped at once; the runs in progress lose what they did since their last checkpoint, "
      "and the next start goes on from there");
}
}  // namespace

int launcher_world_size() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    if (const int n = env_int(name)) return n;
  }
  if (std::getenv("PMIX_RANK")) {
    if (const int n = env_int("SLURM_NTASKS")) return n;
  }
  return 1;
}

int load_plan(const CampaignOptions& o, std::optional<Plan>& plan, bool report) {
  try {
    if (o.output.empty()) throw CampaignError({"no output directory given (-o DIR)"});
    std::error_code ec;
    if (fs::exists(o.output, ec) && !fs::is_directory(o.output, ec))
      throw CampaignError({"the output " + o.output + " exists and is not a directory"});
    if (!(o.checkpoint_every >= 0)) throw CampaignError({"--checkpoint-every must be zero or positive"});
    if (o.jobs < 0)
      throw CampaignError({"--jobs must be 0 (one run per core) or more (got " + std::to_string(o.jobs) + ")"});
    plan.emplace(make_plan(o.config, o.overrides, o.output));
    // the largest run, as many at once as the pool runs (one per core by default)
    // (under mpirun each rank runs one at a time)
    std::size_t at_once = launcher_world_size() > 1 ? 1
                          : o.jobs > 0              ? static_cast<std::size_t>(o.jobs)
                                                    : std::thread::hardware_concurrency();
    at_once = std::max<std::size_t>(1, std::min(at_once, plan->runs.size()));
    const auto largest = std::max_element(plan->runs.begin(), plan->runs.end(), [](const RunPlan& a, const RunPlan& b) {
      return cli::estimated_run_bytes(a.config.spec) < cli::estimated_run_bytes(b.config.spec);
    });
    if (largest != plan->runs.end()) {
      if (const std::string problem = cli::memory_problem(largest->config.spec, at_once); !problem.empty())
        throw CampaignError({problem});
    }
  } catch (const io::ConfigError& e) {
    if (report) cli::print_error(e.what());
    return cli::kExitBadInput;
  } catch (const CampaignError& e) {
    if (report) cli::print_error(e.what());
    return cli::kExitBadInput;
  }
  return cli::kExitOk;
}

int prepare_campaign(const Plan& plan, std::optional<DirectoryLock>& lock, std::vector<RunState>& state) {
  try {
    lock.emplace(plan.dir);
    state = scan_runs(plan);
    prepare_directory(plan, state);
  } catch (const CampaignError& e) {
    cli::print_error(e.what());
    return cli::kExitBadInput;
  }
  return cli::kExitOk;
}

// Run files under DIR/runs that this plan does not use (fewer replicas, or
// a sweep value dropped since): kept, but not in the ensemble.
std::size_t count_unused_run_files(const Plan& plan) {
  std::set<fs::path> planned;
  for (const RunPlan& run : plan.runs) planned.insert(run.file.lexically_normal());
  std::size_t unused = 0;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(plan.dir / "runs", ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().extension() == ".h5" && it->is_regular_file(ec) && !planned.count(it->path().lexically_normal()))
      ++unused;
  }
  return unused;
}

void print_start(const Plan& plan, const std::vector<RunState>& state, const std::string& workers) {
  std::size_t done = 0, ckpt = 0;
  for (RunState s : state) {
    done += s == RunState::done;
    ckpt += s == RunState::checkpointed;
  }
  const std::size_t todo = state.size() - done;
  std::string line = "granmix campaign: " + plural(plan.points.size(), "grid point") + " x " +
                     plural(plan.ensemble.replicas, "replica") + " = " + plural(plan.runs.size(), "run") + " in " +
                     plan.dir.string() + "; ";
  if (done) line += std::to_string(done) + " already done, ";
  line += std::to_string(todo) + " to run";
  if (ckpt) line += " (" + std::to_string(ckpt) + " from " + (ckpt == 1 ? "its checkpoint" : "their checkpoints") + ")";
  if (todo) line += " on " + workers;
  std::printf("%s\n", line.c_str());
  if (const std::size_t unused = count_unused_run_files(plan))
    std::printf("granmix campaign: note: %s under %s %s not in this plan (more replicas, or other sweep values, "
                "than it has): kept, but not in the ensemble\n",
                plural(unused, "run file").c_str(), (plan.dir / "runs").string().c_str(), unused == 1 ? "is" : "are");
  std::fflush(stdout);
}

bool run_on_threads(const Plan& plan, Dispatcher& dispatcher, std::size_t threads, double checkpoint_every) {
  stop_on_interrupt();
  JobOptions job;
  job.checkpoint_every = checkpoint_every;
  job.stop = &cli::interrupt_flag();
  bool stopped = false;
  {
    std::optional<WorkerPool> pool;
    {
      const cli::StopSignalsBlocked only_this_thread_takes_stop_signals;
      pool.emplace(plan, dispatcher, threads, job);
    }
    while (pool->running()) {
      if (cli::interrupted() && !stopped) {
        dispatcher.stop();
        stopped = true;
      }
      dispatcher.tick();
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  dispatcher.close_display();
  return stopped || cli::interrupted();
}

int finish_campaign(const Plan& plan, const Dispatcher::Summary& s, bool interrupted) {
  const std::string counts = std::to_string(s.done) + "/" + std::to_string(s.total) + " runs done";
  const std::string again = "run the same command again to ";
  if (interrupted) {
    cli::print_error("interrupted; " + counts + " (" + again + "resume: finished runs are kept)");
    return cli::kExitInterrupted;
  }
  if (s.failed) {
    cli::print_error(plural(s.failed, "run") + " failed (see above); " + counts + "; " + again +
                     "retry them (" + (plan.dir / "ensemble.h5").string() + " is written when every run is done)");
    return cli::kExitFailure;
  }
  if (s.done != s.total) {
    cli::print_error(counts + "; " + again + "finish the campaign");
    return cli::kExitFailure;
  }
  fs::path out;
  std::vector<std::string> left_out;
  try {
    out = write_plan_ensemble(plan, &left_out);
  } catch (const io::OutputError& e) {
    cli::print_error(std::string("cannot aggregate the campaign: ") + e.what());
    return cli::kExitFailure;
  }
  for (const std::string& what : left_out)
    std::fprintf(stderr, "granmix campaign: note: not in the ensemble: %s, written by an older granmix\n", what.c_str());
  std::printf("granmix campaign: %s (%zu now, %zu before) in %s wall, %s of run time\n", counts.c_str(),
              s.done - s.done_before, s.done_before, cli::format_duration(s.wall_seconds).c_str(),
              cli::format_duration(s.run_seconds).c_str());
  std::printf("  ensemble    %s\n", out.string().c_str());
  std::fflush(stdout);
  return cli::kExitOk;
}

int print_dry_run(const Plan& plan) {
  std::vector<RunState> state(plan.runs.size(), RunState::todo);
  std::error_code ec;
  if (fs::is_directory(plan.dir, ec)) {
    try {
      state = scan_runs(plan);
    } catch (const CampaignError& e) {
      cli::print_error(e.what());
      return cli::kExitBadInput;
    }
  }
  std::printf("granmix campaign (dry run): %s x %s = %s in %s\n", plural(plan.points.size(), "grid point").c_str(),
              plural(plan.ensemble.replicas, "replica").c_str(), plural(plan.runs.size(), "run").c_str(),
              plan.dir.string().c_str());
  // A campaign at work there: the runs not done may be running now.
  const std::string holder = fs::is_directory(plan.dir, ec) ? lock_holder(plan.dir) : std::string();
  if (!holder.empty())
    std::printf("  a campaign is running in %s (%s): runs not done may be in progress\n", plan.dir.string().c_str(),
                holder.c_str());
  const char* not_done = holder.empty() ? "to do" : "to do or running";
  std::size_t width = 5;
  for (const GridPoint& p : plan.points) width = std::max(width, p.label.size());
  std::printf("  %-5s %-*s %-8s %-20s %s\n", "run", static_cast<int>(width), "point", "replica", "seed", "state");
  for (const RunPlan& r : plan.runs) {
    const char* s = state[r.index] == RunState::done ? "done"
                    : state[r.index] == RunState::checkpointed ? "checkpointed"
                                                                : not_done;
    std::printf("  %-5zu %-*s %-8zu %-20llu %s\n", r.index, static_cast<int>(width), r.label.c_str(), r.replica,
                static_cast<unsigned long long>(r.seed), s);
  }
  return cli::kExitOk;
}

int run_campaign_threads(const CampaignOptions& o) {
  std::optional<Plan> plan;
  if (const int rc = load_plan(o, plan, true)) return rc;
  if (o.dry_run) return print_dry_run(*plan);
  std::optional<DirectoryLock> lock;
  std::vector<RunState> state;
  if (const int rc = prepare_campaign(*plan, lock, state)) return rc;

  Dispatcher dispatcher(*plan, state, !o.quiet);
  const std::size_t todo = dispatcher.queued();
  std::size_t threads = o.jobs > 0 ? static_cast<std::size_t>(o.jobs) : std::thread::hardware_concurrency();
  threads = std::max<std::size_t>(1, std::min(threads, todo));
  print_start(*plan, state, plural(threads, "thread"));
  const bool stopped = run_on_threads(*plan, dispatcher, todo ? threads : 0, o.checkpoint_every);
  return finish_campaign(*plan, dispatcher.summary(), stopped);
}

int run_campaign(const CampaignOptions& o) {
  const int world = launcher_world_size();
  if (world > 1) {
    if (!mpi_available()) {
      cli::print_error("started by an MPI launcher with " + std::to_string(world) +
                       " processes, but this granmix was built without MPI (configure with "
                       "-DGRANMIX_WITH_MPI=ON and libopenmpi-dev installed); run it without mpirun to use threads");
      return cli::kExitBadInput;
    }
    return run_campaign_mpi(o);
  }
  return run_campaign_threads(o);
}

}  // namespace granmix::campaign
