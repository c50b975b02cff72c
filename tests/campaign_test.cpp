// `granmix campaign`: replica seeds, the [ensemble] section and its errors,
// the aggregate against means computed by hand from the run files, resuming
// after kill -9 (the real binary, forked), checkpoints, the directory lock.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "campaign/aggregate.hpp"
#include "campaign/campaign.hpp"
#include "cli/interrupt.hpp"
#include "cli/memory_check.hpp"
#include "campaign/checkpoint.hpp"
#include "campaign/job.hpp"
#include "campaign/plan.hpp"
#include "campaign/resume.hpp"
#include "campaign/seeds.hpp"
#include "io/config.hpp"
#include "io/ensemble_writer.hpp"
#include "io/h5_writer.hpp"

namespace granmix::campaign {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

// A vibrated binary mixture small enough that a run takes a few hundredths of
// a second.
const char* kTiny = R"(
[system]
particles = 400
number_density = 0.02
[collisions]
restitution = 0.9
[run]
seed = 7
relax_time = 2
time = 20
sample_interval = 1.0
[vacf]
waiting_times = [2, 5]
[profiles]
bins = 8
)";

fs::path work_dir(const std::string& name) {
  const fs::path d = fs::path(GRANMIX_TEST_WORK_DIR) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

fs::path write_file(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p;
}

// The message make_plan refuses `ensemble` with. Each test has its own
// folder: ctest runs tests in parallel, and two sharing one would remove
// each other's config.
std::string message_of(const std::string& ensemble, const std::vector<std::string>& overrides = {}) {
  const fs::path d = work_dir(std::string("errors_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  const fs::path cfg = write_file(d / "c.toml", std::string(kTiny) + ensemble);
  try {
    make_plan(cfg, overrides, d / "out");
  } catch (const CampaignError& e) {
    return e.what();
  } catch (const io::ConfigError& e) {
    return std::string("ConfigError: ") + e.what();
  }
  ADD_FAILURE() << "accepted:\n" << ensemble;
  return "";
}

// Two doubles equal bit for bit, or both NaN.
bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

void expect_same_values(const std::vector<double>& a, const std::vector<double>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_TRUE(same(a[i], b[i])) << what << "[" << i << "]: " << a[i] << " vs " << b[i];
}

void expect_same_ensemble(const fs::path& a, const fs::path& b) {
  const io::EnsembleOutput x = io::read_ensemble(a), y = io::read_ensemble(b);
  ASSERT_EQ(x.points.size(), y.points.size());
  EXPECT_EQ(x.seeds, y.seeds);
  for (std::size_t p = 0; p < x.points.size(); ++p) {
    const io::EnsemblePoint &u = x.points[p], &v = y.points[p];
    EXPECT_EQ(u.label, v.label);
    ASSERT_EQ(u.observables.size(), v.observables.size());
    for (std::size_t k = 0; k < u.observables.size(); ++k) {
      EXPECT_EQ(u.observables[k].first, v.observables[k].first);
      expect_same_values(u.observables[k].second.value, v.observables[k].second.value, u.observables[k].first);
      expect_same_values(u.observables[k].second.std_error, v.observables[k].second.std_error,
                         u.observables[k].first + " stderr");
    }
    expect_same_values(u.vacf.mean.raw, v.vacf.mean.raw, "vacf raw");
    expect_same_values(u.vacf.raw_stderr, v.vacf.raw_stderr, "vacf raw stderr");
    expect_same_values(u.profiles.mean.density, v.profiles.mean.density, "density profile");
  }
}

// ---- Seeds ----------------------------------------------------------------------

TEST(ReplicaSeeds, AreSplitMix64OfTheBaseSeed) {
  // SplitMix64 seeded with 0 first returns 0xE220A8397B1DCDAF (the reference
  // implementation's test vector); seeds keep its top 63 bits.
  EXPECT_EQ(replica_seed(0, 0), 0xE220A8397B1DCDAFULL >> 1);
  // Pinned: changing the scheme would silently change every campaign.
  EXPECT_EQ(replica_seed(1, 0), 5225608189600411232ULL);
  EXPECT_EQ(replica_seed(1, 1), 6878622605533214259ULL);
}

TEST(ReplicaSeeds, DifferPerReplicaAndBaseSeedAndFitATomlInteger) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t base : {0ULL, 1ULL, 2ULL, 12345ULL}) {
    for (std::size_t i = 0; i < 1000; ++i) {
      const std::uint64_t s = replica_seed(base, i);
      EXPECT_LT(s, 1ULL << 63);
      EXPECT_EQ(s, replica_seed(base, i));  // reproducible
      seen.insert(s);
    }
  }
  EXPECT_EQ(seen.size(), 4000u);
}

TEST(CampaignPlan, SeedsArePairedAcrossGridPointsAndRecordedInEachRunsConfig) {
  const fs::path d = work_dir("plan_seeds");
  const fs::path cfg = write_file(
      d / "c.toml", std::string(kTiny) + "[ensemble]\nreplicas = 3\nsweep = { \"collisions.restitution\" = [0.8, 0.9] }\n");
  const Plan plan = make_plan(cfg, {}, d / "out");
  ASSERT_EQ(plan.points.size(), 2u);
  ASSERT_EQ(plan.runs.size(), 6u);
  std::set<std::uint64_t> seeds;
  for (const RunPlan& r : plan.runs) {
    EXPECT_EQ(r.seed, replica_seed(7, r.replica));
    EXPECT_EQ(r.config.spec.run.seed, r.seed);
    EXPECT_THAT(r.config.resolved_toml, HasSubstr("seed = " + std::to_string(r.seed) + "\n"));
    EXPECT_EQ(r.config.spec.system.restitution.front(), r.point == 0 ? 0.8 : 0.9);
    EXPECT_EQ(r.file, d / "out" / "runs" / plan.points[r.point].label / ("replica-" + std::to_string(r.replica) + ".h5"));
    seeds.insert(r.seed);
  }
  EXPECT_EQ(seeds.size(), 3u);  // one per replica, shared by the points
  EXPECT_EQ(plan.points[0].label, "restitution=0.8");
  EXPECT_EQ(plan.points[1].label, "restitution=0.9");
  // Replica-major order: every point's replica 0 first.
  EXPECT_EQ(plan.runs[1].point, 1u);
  EXPECT_EQ(plan.runs[1].replica, 0u);
  // The same inputs give the same plan.
  EXPECT_EQ(make_plan(cfg, {}, d / "out").fingerprint(), plan.fingerprint());
  EXPECT_NE(make_plan(cfg, {"run.seed=8"}, d / "out").fingerprint(), plan.fingerprint());
}

// ---- The [ensemble] section ----------------------------------------------------------

TEST(CampaignPlan, GridOfSeveralKeysAndAnyConfigKey) {
  const fs::path d = work_dir("plan_grid");
  const fs::path cfg = write_file(d / "c.toml", std::string(kTiny) + R"([ensemble]
replicas = 2
sweep = { "species[1].mass" = [0.1, 0.2, 0.5], base = { amplitude = [0.1, 0.2] } }
)");
  const Plan plan = make_plan(cfg, {}, d / "out");
  ASSERT_EQ(plan.ensemble.sweep.size(), 2u);
  EXPECT_EQ(plan.ensemble.sweep[0].key, "base.amplitude");  // nested tables flattened, keys sorted
  EXPECT_EQ(plan.ensemble.sweep[1].key, "species[1].mass");
  ASSERT_EQ(plan.points.size(), 6u);
  EXPECT_EQ(plan.runs.size(), 12u);
  EXPECT_EQ(plan.points[0].label, "amplitude=0.1,mass=0.1");
  EXPECT_EQ(plan.points[5].label, "amplitude=0.2,mass=0.5");
  EXPECT_EQ(plan.points[4].config.spec.system.base.amplitude, 0.2);
  EXPECT_EQ(plan.points[4].config.spec.system.species[1].mass, 0.2);
  EXPECT_EQ(plan.points[4].config.spec.system.species[0].mass, 1.0);
  // campaign.toml loads back to the same plan.
  const fs::path again = write_file(d / "campaign.toml", plan.campaign_toml());
  EXPECT_EQ(make_plan(again, {}, d / "out").fingerprint(), plan.fingerprint());
}

// Two swept keys that end alike are both labelled by their full keys, so
// that "restitution=0.9" can never name the lid's value.
TEST(CampaignPlan, AxesThatEndAlikeAreAllLabelledByTheirFullKeys) {
  const fs::path d = work_dir("plan_alike");
  const fs::path cfg = write_file(d / "c.toml", std::string(kTiny) + R"([ensemble]
sweep = { "collisions.restitution" = [0.8], "lid.restitution" = [0.9, 1.0], "species[0].mass" = [1.0], "species[1].mass" = [0.1] }
)");
  const Plan plan = make_plan(cfg, {}, d / "out");
  ASSERT_EQ(plan.points.size(), 2u);
  EXPECT_EQ(plan.points[0].label, "collisions.restitution=0.8,lid.restitution=0.9,species0.mass=1.0,species1.mass=0.1");
}

TEST(CampaignPlan, ReplicasOnlyAndOverridesOfTheEnsemble) {
  const fs::path d = work_dir("plan_overrides");
  const fs::path cfg = write_file(d / "c.toml", std::string(kTiny) + "[ensemble]\nreplicas = 2\n");
  const Plan plan = make_plan(cfg, {"ensemble.replicas=4", "system.particles=300"}, d / "out");
  ASSERT_EQ(plan.points.size(), 1u);
  EXPECT_EQ(plan.points[0].label, "base");
  EXPECT_EQ(plan.runs.size(), 4u);
  EXPECT_EQ(plan.runs[3].config.spec.system.particles, 300u);
}

TEST(CampaignPlan, ThePapersCampaignsInAssets) {
  const fs::path assets = GRANMIX_ASSETS_DIR;
  for (const auto& [file, particles, replicas] :
       {std::tuple{"paper.toml", 500000u, 40u}, std::tuple{"paper-small.toml", 20000u, 8u}}) {
    const Plan plan = make_plan(assets / file, {}, work_dir("assets") / "out");
    EXPECT_EQ(plan.ensemble.replicas, replicas) << file;
    ASSERT_EQ(plan.points.size(), 4u) << file;
    EXPECT_EQ(plan.runs.size(), 4u * replicas) << file;
    const double e[] = {0.80, 0.85, 0.90, 0.95};
    for (std::size_t p = 0; p < 4; ++p) {
      EXPECT_EQ(plan.points[p].config.spec.system.restitution, std::vector<double>(4, e[p])) << file;
      EXPECT_EQ(plan.points[p].config.spec.system.particles, particles) << file;
      EXPECT_EQ(plan.points[p].config.spec.run.relax_time, 100.0) << file;
      EXPECT_EQ(plan.points[p].config.spec.run.time, 1000.0) << file;
    }
  }
  // The sweep can be replaced from the command line.
  const Plan other = make_plan(assets / "paper-small.toml", {"ensemble.sweep={\"base.amplitude\" = [0.05, 0.2]}"},
                               work_dir("assets") / "out");
  ASSERT_EQ(other.points.size(), 2u);
  EXPECT_EQ(other.points[1].label, "amplitude=0.2");
}

TEST(CampaignPlan, BadEnsembleSectionsAreClearErrors) {
  EXPECT_THAT(message_of("[ensemble]\nreplica = 3\n"),
              AllOf(HasSubstr("c.toml:17"), HasSubstr("unknown key 'ensemble.replica'"),
                    HasSubstr("did you mean 'ensemble.replicas'")));
  EXPECT_THAT(message_of("[ensemble]\nreplicas = 0\n"), HasSubstr("ensemble.replicas must be at least 1 (got 0)"));
  EXPECT_THAT(message_of("[ensemble]\nreplicas = 100000000\n"),
              HasSubstr("ensemble.replicas must be at most 100000 (got 100000000)"));
  EXPECT_THAT(message_of("[ensemble]\nreplicas = 2.5\n"), HasSubstr("ensemble.replicas must be a whole number"));
  EXPECT_THAT(message_of("[ensemble]\nreplicas = 2\nsweep = { \"collisions.restitution\" = [] }\n"),
              HasSubstr("ensemble.sweep \"collisions.restitution\" is an empty list"));
  EXPECT_THAT(message_of("[ensemble]\nsweep = { \"collisions.restitution\" = 0.8 }\n"),
              HasSubstr("must be a list of values"));
  EXPECT_THAT(message_of("[ensemble]\nsweep = { \"collisions.restitutoin\" = [0.8] }\n"),
              AllOf(HasSubstr("ensemble.sweep \"collisions.restitutoin\" = 0.8"),
                    HasSubstr("unknown key 'collisions.restitutoin'")));
  EXPECT_THAT(message_of("[ensemble]\nsweep = { \"collisions.restitution\" = [0.8, 1.5] }\n"),
              AllOf(HasSubstr("= 1.5"), HasSubstr("restitution")));
  EXPECT_THAT(message_of("[ensemble]\nsweep = { \"run.seed\" = [1, 2] }\n"), HasSubstr("run.seed cannot be swept"));
  EXPECT_THAT(message_of("[ensemble]\nsweep = { \"base.amplitude\" = [0.1, 0.1] }\n"), HasSubstr("lists 0.1 twice"));
  EXPECT_THAT(message_of("[ensemble]\nreplicas = 2\n", {"ensemble.replicas=-1"}),
              AllOf(HasSubstr("--set ensemble.replicas=-1"), HasSubstr("at least 1")));
  EXPECT_THAT(message_of(""), HasSubstr("no [ensemble] section"));
}

// The keys of rough spheres and viscoelastic restitution sweep like any
// other; a value their checks refuse is an error naming the key.
TEST(CampaignPlan, SweepsTheRoughSpheresAndViscoelasticKeys) {
  const fs::path d = work_dir("plan_rough");
  const fs::path cfg = write_file(d / "c.toml", std::string(kTiny) + R"([ensemble]
sweep = { "collisions.tangential_restitution" = [-1.0, 0.0, 1.0], "collisions.viscoelastic_delta" = [0.0, 0.1], "species[1].inertia" = [0.25] }
)");
  const Plan plan = make_plan(cfg, {"collisions.restitution_model=\"viscoelastic\""}, d / "out");
  ASSERT_EQ(plan.points.size(), 6u);
  EXPECT_EQ(plan.points[0].label, "tangential_restitution=-1.0,viscoelastic_delta=0.0,inertia=0.25");
  EXPECT_EQ(plan.points[5].label, "tangential_restitution=1.0,viscoelastic_delta=0.1,inertia=0.25");
  const SystemSpec& last = plan.points[5].config.spec.system;
  EXPECT_EQ(tangential_matrix(last), std::vector<double>(4, 1.0));
  EXPECT_EQ(last.viscoelastic_delta, 0.1);
  EXPECT_EQ(last.restitution_model, RestitutionModel::viscoelastic);
  EXPECT_EQ(last.species[1].inertia, 0.25);
  EXPECT_FALSE(is_rough(plan.points[1].config.spec.system));  // beta = -1: smooth
  EXPECT_TRUE(is_rough(plan.points[2].config.spec.system));
  EXPECT_THAT(message_of("[ensemble]\nsweep = { \"collisions.tangential_restitution\" = [0.5, 1.5] }\n"),
              AllOf(HasSubstr("= 1.5"), HasSubstr("collisions.tangential_restitution must be in [-1, 1]")));
  EXPECT_THAT(message_of("[ensemble]\nsweep = { \"collisions.viscoelastic_delta\" = [0.1, -0.1] }\n"),
              AllOf(HasSubstr("= -0.1"), HasSubstr("collisions.viscoelastic_delta must be zero or positive")));
  EXPECT_THAT(message_of("[ensemble]\nsweep = { \"species[0].inertia\" = [0.4, 0.7] }\n"),
              AllOf(HasSubstr("= 0.7"), HasSubstr("species[0].inertia must be in (0, 2/3")));
}

TEST(CampaignCommand, BadInputExitsWithStatus2AndWritesNothing) {
  const fs::path d = work_dir("cmd_bad");
  const fs::path cfg = write_file(d / "c.toml", std::string(kTiny) + "[ensemble]\nreplicas = 0\n");
  CampaignOptions o;
  o.config = cfg.string();
  o.output = (d / "out").string();
  o.quiet = true;
  EXPECT_EQ(run_campaign_threads(o), 2);
  EXPECT_FALSE(fs::exists(d / "out"));
  o.config = (d / "missing.toml").string();
  EXPECT_EQ(run_campaign_threads(o), 2);
}

// ---- Aggregation -------------------------------------------------------------------------

class CampaignRun : public ::testing::Test {
 protected:
  // Runs a campaign in-process (threads); returns its exit status.
  int campaign(const fs::path& cfg, const fs::path& out, const std::vector<std::string>& overrides = {},
               int jobs = 2) {
    CampaignOptions o;
    o.config = cfg.string();
    o.output = out.string();
    o.overrides = overrides;
    o.jobs = jobs;
    o.quiet = true;
    return run_campaign_threads(o);
  }
};

TEST_F(CampaignRun, AggregateEqualsTheMeanComputedByHandFromTheRunFiles) {
  const fs::path d = work_dir("aggregate");
  const fs::path cfg = write_file(
      d / "c.toml", std::string(kTiny) + "[ensemble]\nreplicas = 3\nsweep = { \"collisions.restitution\" = [0.8, 0.9] }\n");
  ASSERT_EQ(campaign(cfg, d / "out"), 0);
  const fs::path ens = d / "out" / "ensemble.h5";
  ASSERT_TRUE(fs::exists(ens));
  ASSERT_TRUE(fs::exists(d / "out" / "campaign.toml"));

  const io::EnsembleOutput index = io::read_ensemble_index(ens);
  ASSERT_EQ(index.points.size(), 2u);
  EXPECT_EQ(index.keys, std::vector<std::string>{"collisions.restitution"});
  EXPECT_EQ(index.replicas, 3u);
  EXPECT_EQ(index.points[1].label, "restitution=0.9");
  EXPECT_EQ(index.points[1].values, std::vector<double>{0.9});
  EXPECT_EQ(index.points[1].files[2], "runs/restitution=0.9/replica-2.h5");
  EXPECT_EQ(index.points[1].species_names, (std::vector<std::string>{"A", "B"}));

  for (const io::EnsemblePoint& p : index.points) {
    std::vector<fs::path> files;
    for (const std::string& f : p.files) files.push_back(d / "out" / f);
    // Each run records its own seed.
    for (std::size_t r = 0; r < 3; ++r)
      EXPECT_THAT(io::read_config_text(files[r]), HasSubstr("seed = " + std::to_string(replica_seed(7, r)) + "\n"));

    auto mean_and_error = [](double a, double b, double c, double& mean, double& err) {
      mean = (a + b + c) / 3.0;
      err = std::sqrt(((a - mean) * (a - mean) + (b - mean) * (b - mean) + (c - mean) * (c - mean)) / 2.0) /
            std::sqrt(3.0);
    };
    const std::vector<std::string> names = io::list_series(files[0]);
    EXPECT_EQ(io::list_ensemble_series(ens, p.label).size(), names.size());
    for (const std::string name : {"temperature", "temperature_ratio", "kinetic_energy", "collisions"}) {
      const io::Series a = io::read_series(files[0], name), b = io::read_series(files[1], name),
                       c = io::read_series(files[2], name);
      const io::EnsembleSeries e = io::read_ensemble_series(ens, p.label, name);
      ASSERT_EQ(e.shape, a.shape) << name;
      EXPECT_EQ(e.time, a.time);
      EXPECT_EQ(e.unit, a.unit);
      ASSERT_EQ(e.step.size(), a.step.size());
      for (std::size_t k = 0; k < a.step.size(); ++k)  // the replicas' mean events, rounded
        EXPECT_EQ(e.step[k], std::llround((a.step[k] + b.step[k] + c.step[k]) / 3.0)) << name << " step " << k;
      for (std::size_t i = 0; i < a.value.size(); ++i) {
        double mean, err;
        mean_and_error(a.value[i], b.value[i], c.value[i], mean, err);
        EXPECT_DOUBLE_EQ(e.value[i], mean) << name << "[" << i << "]";
        EXPECT_NEAR(e.std_error[i], err, 1e-12 * std::max(1.0, std::abs(err))) << name << "[" << i << "]";
      }
    }
    // The three replicas differ (different seeds), so the error is not zero.
    const io::EnsembleSeries t = io::read_ensemble_series(ens, p.label, "temperature");
    EXPECT_GT(t.error_at(t.time.size() - 1, 0), 0.0);

    const VacfResult va = io::read_vacf(files[0]), vb = io::read_vacf(files[1]), vc = io::read_vacf(files[2]);
    const io::EnsembleVacf ev = io::read_ensemble_vacf(ens, p.label);
    EXPECT_EQ(ev.mean.waiting_times, va.waiting_times);
    EXPECT_EQ(ev.mean.lag, va.lag);
    ASSERT_EQ(ev.mean.raw.size(), va.raw.size());
    for (std::size_t i = 0; i < va.raw.size(); ++i) {
      double mean, err;
      mean_and_error(va.normalized[i], vb.normalized[i], vc.normalized[i], mean, err);
      if (std::isnan(mean)) {
        EXPECT_TRUE(std::isnan(ev.mean.normalized[i]));  // lags past the end of the run
      } else {
        EXPECT_DOUBLE_EQ(ev.mean.normalized[i], mean);
        EXPECT_NEAR(ev.normalized_stderr[i], err, 1e-12);
      }
    }
    const HeightProfiles pa = io::read_profiles(files[0]), pb = io::read_profiles(files[1]),
                         pc = io::read_profiles(files[2]);
    const io::EnsembleProfiles ep = io::read_ensemble_profiles(ens, p.label);
    EXPECT_EQ(ep.mean.z, pa.z);
    for (std::size_t i = 0; i < pa.density.size(); ++i) {
      double mean, err;
      mean_and_error(pa.density[i], pb.density[i], pc.density[i], mean, err);
      EXPECT_DOUBLE_EQ(ep.mean.density[i], mean);
    }
    double mean, err;
    mean_and_error(pa.fit_lambda, pb.fit_lambda, pc.fit_lambda, mean, err);
    EXPECT_DOUBLE_EQ(ep.mean.fit_lambda, mean);
    EXPECT_NEAR(ep.mean.fit_lambda_stderr, err, 1e-12 * std::max(1.0, std::abs(err)));
  }
}

// A swept tangential restitution: the rough point's ensemble carries the
// rotational temperatures, the mean of its runs'; the smooth point has none.
TEST_F(CampaignRun, ARoughSweepAggregatesTheRotationalTemperatures) {
  const fs::path d = work_dir("aggregate_rough");
  const fs::path cfg = write_file(
      d / "c.toml",
      std::string(kTiny) + "[ensemble]\nreplicas = 2\nsweep = { \"collisions.tangential_restitution\" = [-1.0, 0.5] }\n");
  ASSERT_EQ(campaign(cfg, d / "out"), 0);
  const fs::path ens = d / "out" / "ensemble.h5";
  const std::string rough = "tangential_restitution=0.5", smooth = "tangential_restitution=-1.0";
  const io::EnsembleSeries t = io::read_ensemble_series(ens, rough, "rotational_temperature");
  const io::Series a = io::read_series(d / "out" / "runs" / rough / "replica-0.h5", "rotational_temperature");
  const io::Series b = io::read_series(d / "out" / "runs" / rough / "replica-1.h5", "rotational_temperature");
  ASSERT_EQ(t.value.size(), a.value.size());
  ASSERT_FALSE(a.value.empty());
  for (std::size_t k = 0; k < a.value.size(); ++k) EXPECT_DOUBLE_EQ(t.value[k], 0.5 * (a.value[k] + b.value[k]));
  EXPECT_THROW(io::read_ensemble_series(ens, smooth, "rotational_temperature"), std::exception);
}

TEST_F(CampaignRun, OneReplicaHasNaNErrors) {
  const fs::path d = work_dir("one_replica");
  const fs::path cfg = write_file(d / "c.toml", std::string(kTiny) + "[ensemble]\nreplicas = 1\n");
  ASSERT_EQ(campaign(cfg, d / "out"), 0);
  const fs::path ens = d / "out" / "ensemble.h5";
  const io::EnsembleSeries t = io::read_ensemble_series(ens, "base", "temperature");
  const io::Series run = io::read_series(d / "out" / "runs" / "base" / "replica-0.h5", "temperature");
  EXPECT_EQ(t.value, run.value);
  for (double e : t.std_error) EXPECT_TRUE(std::isnan(e));
}

TEST_F(CampaignRun, ResumeKeepsDoneRunsAndExtendingReplicasReusesThem) {
  const fs::path d = work_dir("extend");
  const fs::path cfg = write_file(d / "c.toml", std::string(kTiny) + "[ensemble]\nreplicas = 2\n");
  ASSERT_EQ(campaign(cfg, d / "out"), 0);
  const fs::path first = d / "out" / "runs" / "base" / "replica-0.h5";
  struct stat before {};
  ASSERT_EQ(::stat(first.c_str(), &before), 0);
  ASSERT_EQ(campaign(cfg, d / "out", {"ensemble.replicas=3"}), 0);
  struct stat after {};
  ASSERT_EQ(::stat(first.c_str(), &after), 0);
  EXPECT_EQ(before.st_ino, after.st_ino);
  EXPECT_EQ(before.st_mtim.tv_nsec, after.st_mtim.tv_nsec);
  EXPECT_EQ(io::read_ensemble_index(d / "out" / "ensemble.h5").replicas, 3u);
  // The same as a campaign of 3 from scratch.
  ASSERT_EQ(campaign(cfg, d / "fresh", {"ensemble.replicas=3"}), 0);
  expect_same_ensemble(d / "out" / "ensemble.h5", d / "fresh" / "ensemble.h5");
}

// Fewer replicas than before: the ensemble is made of the plan's runs, and the
// start line says that the other run files are kept but not used.
TEST_F(CampaignRun, FewerReplicasThanBeforeNotesTheUnusedRunFiles) {
  const fs::path d = work_dir("fewer");
  const fs::path cfg = write_file(d / "c.toml", std::string(kTiny) + "[ensemble]\nreplicas = 3\n");
  ASSERT_EQ(campaign(cfg, d / "out"), 0);
  ::testing::internal::CaptureStdout();
  const int status = campaign(cfg, d / "out", {"ensemble.replicas=2"});
  const std::string out = ::testing::internal::GetCapturedStdout();
  ASSERT_EQ(status, 0);
  EXPECT_THAT(out, HasSubstr("note: 1 run file under"));
  EXPECT_THAT(out, HasSubstr("kept, but not in the ensemble"));
  EXPECT_TRUE(fs::exists(d / "out" / "runs" / "base" / "replica-2.h5"));
  EXPECT_EQ(io::read_ensemble_index(d / "out" / "ensemble.h5").replicas, 2u);
}

TEST_F(CampaignRun, ADirectoryHoldingAnotherCampaignIsRefused) {
  const fs::path d = work_dir("mismatch");
  const fs::path cfg = write_file(d / "c.toml", std::string(kTiny) + "[ensemble]\nreplicas = 1\n");
  ASSERT_EQ(campaign(cfg, d / "out"), 0);
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(campaign(cfg, d / "out", {"system.particles=300"}), 2);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_THAT(err, AllOf(HasSubstr("replica-0.h5: made with a different config"), HasSubstr("particles = 400"),
                         HasSubstr("particles = 300")));
}

TEST(DirectoryLock, IsExclusive) {
  const fs::path d = work_dir("lock");
  DirectoryLock first(d / "out");
  try {
    DirectoryLock second(d / "out");
    ADD_FAILURE() << "two locks on one directory";
  } catch (const CampaignError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("another campaign is running"), HasSubstr("pid " + std::to_string(getpid()))));
  }
}

TEST(EnsembleWriter, RoundTrip) {
  const fs::path d = work_dir("writer");
  io::EnsembleOutput e;
  e.campaign_text = "# campaign\n";
  e.keys = {"collisions.restitution", "base.model"};
  e.replicas = 2;
  e.seeds = {11, 12};
  io::EnsemblePoint p;
  p.label = "restitution=0.8,model=moving";
  p.value_text = {"0.8", "\"moving\""};
  p.values = {0.8, NAN};
  p.replicas = 2;
  p.seeds = e.seeds;
  p.files = {"runs/x/replica-0.h5", "runs/x/replica-1.h5"};
  p.config_text = "[run]\nseed = 1\n";
  p.species_names = {"A"};
  p.masses = {1.0};
  io::EnsembleSeries s;
  s.step = {0, 1, 2};
  s.time = {0.0, 0.5, 1.0};
  s.value = {1, 2, 3, 4, 5, 6};
  s.std_error = {0.1, 0.2, 0.3, 0.4, NAN, 0.6};
  s.shape = {3, 2};
  p.observables = {{"temperature", s}, {"a_second", s}};
  p.vacf.mean.waiting_times = {1.0};
  p.vacf.mean.lag = {0.0, 1.0};
  p.vacf.mean.species = 1;
  p.vacf.mean.origins_used = {1};
  p.vacf.mean.raw = {1.0, 0.5};
  p.vacf.mean.normalized = {1.0, 0.5};
  p.vacf.raw_stderr = {0.0, 0.1};
  p.vacf.normalized_stderr = {0.0, 0.1};
  p.profiles.mean.z = {0.5, 1.5};
  p.profiles.mean.density = {0.1, 0.2};
  p.profiles.mean.temperature = {1.0, 0.9};
  p.profiles.mean.temperature_total = {1.0, 0.9};
  p.profiles.density_stderr = {0.01, 0.02};
  p.profiles.temperature_stderr = {0.01, 0.02};
  p.profiles.temperature_total_stderr = {0.01, 0.02};
  p.profiles.mean.fit_lambda = 0.3;
  p.profiles.mean.fit_lambda_stderr = 0.01;
  e.points = {p};
  io::write_ensemble(d / "e.h5", e);
  const io::EnsembleOutput r = io::read_ensemble(d / "e.h5");
  EXPECT_EQ(r.keys, e.keys);
  EXPECT_EQ(r.seeds, e.seeds);
  ASSERT_EQ(r.points.size(), 1u);
  const io::EnsemblePoint& q = r.points[0];
  EXPECT_EQ(q.label, p.label);
  EXPECT_EQ(q.value_text, p.value_text);
  EXPECT_EQ(q.values[0], 0.8);
  EXPECT_TRUE(std::isnan(q.values[1]));
  EXPECT_EQ(q.files, p.files);
  EXPECT_EQ(q.config_text, p.config_text);
  ASSERT_EQ(q.observables.size(), 2u);
  EXPECT_EQ(q.observables[0].first, "temperature");  // in the order written
  EXPECT_EQ(q.observables[1].first, "a_second");
  EXPECT_EQ(q.observables[1].second.shape, s.shape);
  EXPECT_EQ(q.observables[1].second.time, s.time);
  expect_same_values(q.observables[0].second.std_error, s.std_error, "stderr");
  EXPECT_EQ(q.vacf.mean.raw, p.vacf.mean.raw);
  EXPECT_EQ(q.profiles.mean.density, p.profiles.mean.density);
  EXPECT_EQ(q.profiles.mean.fit_lambda_stderr, 0.01);
  EXPECT_THROW(io::read_ensemble_series(d / "e.h5", "nope", "temperature"), io::OutputError);
  EXPECT_THROW(io::read_ensemble_index(d / "missing.h5"), io::OutputError);
}

// ---- kill -9 and resume, with the real binary ---------------------------------------

// Starts `granmix args...` with stdout and stderr to `log`.
pid_t spawn(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    std::vector<char*> argv;
    std::string binary = GRANMIX_BINARY;
    argv.push_back(binary.data());
    std::vector<std::string> copy = args;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(binary.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

int wait_for(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Polls until `ready()` holds, for at most a minute (a spawned command's
// progress: a file appears, a log line is printed).
void wait_until(const std::function<bool()>& ready) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!ready() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
}

// Whether `signal`, sent to the process `pid` as a whole (kill(2)), is
// still pending: not yet taken by one of its threads (ShdPnd in
// /proc/PID/status, a mask with bit `signal - 1`).
bool signal_pending(pid_t pid, int signal) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("ShdPnd:", 0) == 0) return (std::stoull(line.substr(7), nullptr, 16) >> (signal - 1)) & 1u;
  return false;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<fs::path> files_named(const fs::path& dir, const std::string& ending) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() >= ending.size() && name.compare(name.size() - ending.size(), ending.size(), ending) == 0)
      out.push_back(it->path());
  }
  return out;
}

// Runs of about 0.2 s each (2000 particles to tau = 200).
const char* kResumeEnsemble = R"([ensemble]
replicas = 3
sweep = { "collisions.restitution" = [0.8, 0.9] }
)";

TEST(CampaignResume, AfterKill9FinishedRunsAreKeptAndTheEnsembleIsTheSame) {
  const fs::path d = work_dir("kill9");
  const fs::path cfg = write_file(d / "c.toml", std::string(kTiny) + kResumeEnsemble);
  const std::vector<std::string> common = {"campaign",     cfg.string(),         "--quiet",
                                           "--jobs",       "1",                  "--set",
                                           "system.particles=2000", "--set",     "run.time=200"};
  auto args = [&](const fs::path& out) {
    std::vector<std::string> a = common;
    a.push_back("-o");
    a.push_back(out.string());
    return a;
  };

  // The reference: uninterrupted.
  ASSERT_EQ(wait_for(spawn(args(d / "reference"), d / "reference.log")), 0) << read_text(d / "reference.log");

  // Killed with SIGKILL once two runs are done.
  const pid_t pid = spawn(args(d / "resumed"), d / "killed.log");
  wait_until([&] { return files_named(d / "resumed" / "runs", ".h5").size() >= 2; });
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  EXPECT_EQ(wait_for(pid), 128 + SIGKILL);
  const std::vector<fs::path> kept = files_named(d / "resumed" / "runs", ".h5");
  ASSERT_GE(kept.size(), 2u);
  ASSERT_LT(kept.size(), 6u) << "the campaign finished before it was killed; make its runs longer";
  EXPECT_FALSE(fs::exists(d / "resumed" / "ensemble.h5"));
  std::map<fs::path, std::pair<ino_t, struct timespec>> before;
  for (const fs::path& f : kept) {
    struct stat st {};
    ASSERT_EQ(::stat(f.c_str(), &st), 0);
    before[f] = {st.st_ino, st.st_mtim};
    EXPECT_TRUE(io::is_complete(f)) << f;
  }

  // A kill between writing a run's file and removing its checkpoint leaves
  // both; the next start removes the checkpoint of the finished run.
  const fs::path stale = fs::path(kept[0]).replace_extension(".ckpt");
  write_file(stale, "a checkpoint left by a kill");

  // Started again: only the unfinished runs are done.
  ASSERT_EQ(wait_for(spawn(args(d / "resumed"), d / "resumed.log")), 0) << read_text(d / "resumed.log");
  EXPECT_FALSE(fs::exists(stale));
  const std::string log = read_text(d / "resumed.log");
  EXPECT_THAT(log, HasSubstr(std::to_string(kept.size()) + " already done"));
  for (const auto& [f, id] : before) {
    struct stat st {};
    ASSERT_EQ(::stat(f.c_str(), &st), 0);
    EXPECT_EQ(st.st_ino, id.first) << f << " was rewritten";
    EXPECT_EQ(st.st_mtim.tv_sec, id.second.tv_sec) << f;
    EXPECT_EQ(st.st_mtim.tv_nsec, id.second.tv_nsec) << f;
    EXPECT_THAT(log, Not(HasSubstr(fs::relative(f, d / "resumed" / "runs").replace_extension().string() + " done")));
  }
  EXPECT_EQ(files_named(d / "resumed" / "runs", ".h5").size(), 6u);
  for (const fs::path& f : files_named(d / "resumed", "")) EXPECT_EQ(f.string().find(".partial-"), std::string::npos) << f;
  expect_same_ensemble(d / "reference" / "ensemble.h5", d / "resumed" / "ensemble.h5");
}

// `granmix campaign cfg` on one thread, with runs of about half a second
// (3000 particles to tau = 300) and periodic checkpoints. With two replicas,
// base/replica-1's checkpoint appearing says that the first run is done and
// the second is running (a signal sent when the first run's file appears
// may arrive before the second run starts: a stop with no run in progress).
std::vector<std::string> stop_args(const fs::path& cfg, const fs::path& out) {
  return {"campaign", cfg.string(), "-o", out.string(), "--quiet", "--jobs", "1", "--checkpoint-every", "0.05",
          "--set", "system.particles=3000", "--set", "run.time=300"};
}
const char* kStoppedRun = "base/replica-1";

// What follows `before` in `text`, up to `end`; empty when `before` is not there.
std::string text_between(const std::string& text, const std::string& before, const std::string& end) {
  const std::size_t from = text.find(before);
  if (from == std::string::npos) return "";
  const std::size_t start = from + before.size();
  return text.substr(start, text.find(end, start) - start);
}

// SIGTERM (a cluster's scheduler ending the job) or Ctrl-C: the running run
// saves a checkpoint, the command exits with 130, and the next start goes on
// from there: from the checkpoint written at the stop (the same tau), not
// from an earlier periodic one.
TEST(CampaignResume, SigtermCheckpointsTheRunningRunAndTheNextStartResumesIt) {
  const fs::path d = work_dir("sigterm");
  const fs::path cfg = write_file(d / "c.toml", std::string(kTiny) + "[ensemble]\nreplicas = 2\n");
  ASSERT_EQ(wait_for(spawn(stop_args(cfg, d / "reference"), d / "reference.log")), 0) << read_text(d / "reference.log");
  const fs::path checkpoint = d / "resumed" / "runs" / (std::string(kStoppedRun) + ".ckpt");
  const pid_t pid = spawn(stop_args(cfg, d / "resumed"), d / "stopped.log");
  wait_until([&] { return fs::exists(checkpoint); });
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  const int status = wait_for(pid);
  const std::string stopped = read_text(d / "stopped.log");
  if (status == 0) GTEST_SKIP() << "the campaign finished before SIGTERM arrived";
  EXPECT_EQ(status, 130) << stopped;
  EXPECT_THAT(stopped, AllOf(HasSubstr(std::string(kStoppedRun) + " stopped at tau"),
                             HasSubstr("its checkpoint keeps the progress"), HasSubstr("interrupted; 1/2 runs done")));
  EXPECT_TRUE(fs::exists(checkpoint));
  const std::string stopped_at = text_between(stopped, std::string(kStoppedRun) + " stopped at tau = ", ";");
  ASSERT_FALSE(stopped_at.empty()) << stopped;
  ASSERT_EQ(wait_for(spawn(stop_args(cfg, d / "resumed"), d / "resumed.log")), 0) << read_text(d / "resumed.log");
  const std::string resumed = read_text(d / "resumed.log");
  EXPECT_THAT(resumed, AllOf(HasSubstr("1 already done, 1 to run (1 from its checkpoint)"),
                             HasSubstr(std::string(kStoppedRun) + " done"),
                             HasSubstr("resumed from its checkpoint at tau = " + stopped_at + "\n")));
  EXPECT_FALSE(fs::exists(checkpoint));
  expect_same_ensemble(d / "reference" / "ensemble.h5", d / "resumed" / "ensemble.h5");
}

// GNU timeout(1) signals its child and then the child's process group: the
// campaign gets SIGTERM twice within a millisecond. That is one request, a
// clean stop with checkpoints, not a second interrupt that loses the runs'
// progress (`timeout 3600 granmix campaign ...` in a batch script). The
// second signal is sent as soon as the first has been taken, so that the
// two are two deliveries (the kernel merges a signal sent while the same one
// is pending) within the 50 ms that count as one request.
TEST(CampaignResume, ASignalDeliveredTwiceAtOnceIsOneCleanStop) {
  const fs::path d = work_dir("sigterm_twice");
  const fs::path cfg = write_file(d / "c.toml", std::string(kTiny) + "[ensemble]\nreplicas = 2\n");
  const fs::path checkpoint = d / "out" / "runs" / (std::string(kStoppedRun) + ".ckpt");
  const pid_t pid = spawn(stop_args(cfg, d / "out"), d / "stopped.log");
  wait_until([&] { return fs::exists(checkpoint); });
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  const auto sent = std::chrono::steady_clock::now();
  while (signal_pending(pid, SIGTERM) && std::chrono::steady_clock::now() - sent < std::chrono::seconds(60))
    std::this_thread::yield();
  const auto taken = std::chrono::steady_clock::now();
  ASSERT_FALSE(signal_pending(pid, SIGTERM)) << "the campaign never took the first SIGTERM";
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  const double apart_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - taken).count();
  const int status = wait_for(pid);
  const std::string stopped = read_text(d / "stopped.log");
  if (status == 0) GTEST_SKIP() << "the campaign finished before SIGTERM arrived";
  EXPECT_EQ(status, 130) << stopped << "(the second SIGTERM was sent " << apart_ms << " ms after the first was taken)";
  EXPECT_THAT(stopped, Not(HasSubstr("second interrupt")));
  EXPECT_THAT(stopped, HasSubstr(std::string(kStoppedRun) + " stopped at tau"));
  EXPECT_THAT(stopped, HasSubstr("its checkpoint keeps the progress"));
  EXPECT_TRUE(fs::exists(checkpoint));
}

// The threads a campaign starts take no stop signal, so both deliveries of
// a double SIGTERM run the handler on the main thread, back to back.
TEST(StopRequest, ThreadsStartedWhileStopSignalsAreBlockedNeverTakeThem) {
  const auto blocked_here = [] {
    sigset_t mask;
    pthread_sigmask(SIG_BLOCK, nullptr, &mask);
    return sigismember(&mask, SIGTERM) == 1 && sigismember(&mask, SIGINT) == 1;
  };
  ASSERT_FALSE(blocked_here());
  bool worker_blocked = false;
  {
    const cli::StopSignalsBlocked blocked;
    std::thread([&] { worker_blocked = blocked_here(); }).join();
  }
  EXPECT_TRUE(worker_blocked);
  EXPECT_FALSE(blocked_here());  // the caller's mask is back
}

// The rule that makes those two signals one request, without a clock: less
// than 50 ms after the first, the same request; from 50 ms on, a second one
// (a person pressing Ctrl-C twice).
TEST(StopRequest, ASignalLessThan50msAfterTheFirstIsTheSameRequest) {
  const long long first = 1'000'000'000;
  EXPECT_TRUE(cli::same_stop_request(first, first));
  EXPECT_TRUE(cli::same_stop_request(first, first + 1'000'000));
  EXPECT_TRUE(cli::same_stop_request(first, first + 49'999'999));
  EXPECT_FALSE(cli::same_stop_request(first, first + 50'000'000));
  EXPECT_FALSE(cli::same_stop_request(first, first + 120'000'000));
}

// `granmix run` of kTiny in `d` (config d/c.toml, output d/out.h5) with
// `args` after it: its exit status, and its stderr and stdout in `log`.
int run_tiny(const fs::path& d, const std::vector<std::string>& args, std::string& log) {
  const fs::path cfg = write_file(d / "c.toml", kTiny);
  std::vector<std::string> command = {"run", cfg.string(), "-o", (d / "out.h5").string()};
  command.insert(command.end(), args.begin(), args.end());
  const int status = wait_for(spawn(command, d / "run.log"));
  log = read_text(d / "run.log");
  return status;
}

// `granmix run` keeps a checkpoint beside its output (OUT.ckpt, shared code
// with the campaign's runs): interrupted, it keeps the progress there, and
// the same command continues from it to the same file as an uninterrupted run.
TEST(RunCommand, InterruptedRunContinuesFromItsCheckpointBitForBit) {
  const fs::path d = work_dir("run_resume");
  const fs::path cfg = write_file(d / "c.toml", kTiny);
  auto args = [&](const fs::path& out) {
    return std::vector<std::string>{"run", cfg.string(), "-o", out.string(), "--quiet", "--checkpoint-every", "0.05",
                                    "--set", "system.particles=3000", "--set", "run.time=300"};
  };
  ASSERT_EQ(wait_for(spawn(args(d / "reference.h5"), d / "reference.log")), 0) << read_text(d / "reference.log");
  EXPECT_FALSE(fs::exists(d / "reference.h5.ckpt")) << "removed when the run ends";

  const pid_t pid = spawn(args(d / "resumed.h5"), d / "stopped.log");
  wait_until([&] { return fs::exists(d / "resumed.h5.ckpt"); });
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  const int status = wait_for(pid);
  if (status == 0) GTEST_SKIP() << "the run finished before SIGTERM arrived";
  EXPECT_EQ(status, 130) << read_text(d / "stopped.log");
  EXPECT_THAT(read_text(d / "stopped.log"), HasSubstr("resumed.h5.ckpt keeps the progress"));
  EXPECT_FALSE(fs::exists(d / "resumed.h5"));

  ASSERT_EQ(wait_for(spawn(args(d / "resumed.h5"), d / "resumed.log")), 0) << read_text(d / "resumed.log");
  EXPECT_THAT(read_text(d / "resumed.log"), HasSubstr("resumed from " + (d / "resumed.h5.ckpt").string() + " at tau"));
  EXPECT_FALSE(fs::exists(d / "resumed.h5.ckpt"));
  const io::RunOutput a = io::read_run(d / "reference.h5"), b = io::read_run(d / "resumed.h5");
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    expect_same_values(a.samples[k].kinetic_energy, b.samples[k].kinetic_energy, "kinetic_energy");
    EXPECT_EQ(a.samples[k].counters.events, b.samples[k].counters.events) << k;
  }
  expect_same_values(a.vacf.raw, b.vacf.raw, "vacf raw");
  EXPECT_EQ(a.counters.pair_collisions, b.counters.pair_collisions);
}

// A checkpoint at OUT.ckpt of another config (here another seed), or a file
// that is no checkpoint at all, is not used: the run starts from the
// beginning and says so.
// A second Ctrl-C stops at once and says so, never in silence; the next start
// finishes the campaign.
TEST(CampaignResume, ASecondInterruptStopsAtOnceWithAMessage) {
  const fs::path d = work_dir("sigint2");
  // two runs: the next start finishes the one stopped and the one not begun
  const fs::path cfg = write_file(d / "c.toml", std::string(kTiny) + "[ensemble]\nreplicas = 2\n");
  // Large enough runs that the first interrupt's clean stop (finish the
  // batch, write the checkpoint) is still going when the second arrives; two
  // signals sent at once would merge into one.
  const std::vector<std::string> args = {"campaign", cfg.string(), "-o", (d / "out").string(), "--quiet",
                                         "--jobs", "1", "--set", "system.particles=200000", "--set", "run.time=2",
                                         "--set", "run.relax_time=1", "--set", "vacf.waiting_times=[1]"};
  const pid_t pid = spawn(args, d / "stopped.log");
  // the start line is printed just before the stop handlers are installed
  wait_until([&] { return read_text(d / "stopped.log").find("to run on") != std::string::npos; });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  // later than 50 ms: sooner, it counts as the same request delivered twice
  std::this_thread::sleep_for(std::chrono::milliseconds(120));
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  const int status = wait_for(pid);
  const std::string log = read_text(d / "stopped.log");
  if (status == 0) GTEST_SKIP() << "the campaign finished before the interrupts arrived";
  EXPECT_EQ(status, 128 + SIGINT) << log;
  if (log.find("second interrupt") == std::string::npos && log.find("interrupted;") != std::string::npos)
    GTEST_SKIP() << "the first interrupt's clean stop ended the process before the second arrived";
  EXPECT_THAT(log, HasSubstr("second interrupt: stopped at once"));
  ASSERT_EQ(wait_for(spawn(args, d / "resumed.log")), 0) << read_text(d / "resumed.log");
  EXPECT_TRUE(fs::exists(d / "out" / "ensemble.h5"));
}

// --jobs -1: refused, and the message says that 0 (one run per core) is
// allowed (not "must be positive").
TEST(CampaignCommand, NegativeJobsIsRefusedNamingTheAllowedValues) {
  const fs::path d = work_dir("cmd_jobs");
  const fs::path cfg = write_file(d / "c.toml", std::string(kTiny) + "[ensemble]\nreplicas = 1\n");
  EXPECT_EQ(wait_for(spawn({"campaign", cfg.string(), "-o", (d / "out").string(), "--jobs", "-1"}, d / "log")), 2);
  EXPECT_THAT(read_text(d / "log"), HasSubstr("--jobs must be 0 (one run per core) or more (got -1)"));
  EXPECT_FALSE(fs::exists(d / "out"));
}

// A system that cannot fit in memory is refused by name before anything is
// set up: 1e8 particles (the largest the config allows) would be killed by
// the kernel part way through placing them.
TEST(RunCommand, ASystemTooLargeForTheMachinesMemoryIsRefused) {
  const fs::path d = work_dir("too_large");
  const fs::path cfg = write_file(d / "c.toml", kTiny);
  Spec big = io::load_config(cfg.string(), {"system.particles=100000000"}).spec;
  if (cli::estimated_run_bytes(big) <= cli::physical_memory_bytes())
    GTEST_SKIP() << "this machine has room for 1e8 particles";
  const int status = wait_for(spawn({"run", cfg.string(), "-o", (d / "out.h5").string(), "--set",
                                     "system.particles=100000000"}, d / "log"));
  EXPECT_EQ(status, 2);
  EXPECT_THAT(read_text(d / "log"), HasSubstr("system.particles = 100000000 needs about"));
  EXPECT_FALSE(fs::exists(d / "out.h5"));
}

// A fraction that rounds to no particle is allowed but said (the summary
// then showed T = 0 for the species with no word why); the summary gives
// every species' count.
TEST(RunCommand, ASpeciesWithNoParticlesIsNotedAndCountsAreSummarised) {
  const fs::path d = work_dir("empty_species");
  std::string log;
  ASSERT_EQ(run_tiny(d, {"--set", "species[0].fraction=0.999", "--set", "species[1].fraction=0.001"}, log), 0) << log;
  EXPECT_THAT(log, HasSubstr("note: species B gets no particles (fraction 0.001 of 400)"));
  EXPECT_THAT(log, HasSubstr("N = 400 "));
  EXPECT_THAT(log, HasSubstr("N = 0 "));
}

// A run killed with SIGKILL leaves OUT.partial-<pid> (and perhaps
// OUT.ckpt.partial-<pid>), 200 MB at the paper's size: the next run of the
// same output removes them once that process is gone, and says so.
TEST(RunCommand, TemporariesOfAKilledRunAreRemovedByTheNextRunWithANote) {
  const fs::path d = work_dir("run_killed_leftovers");
  const pid_t gone = spawn({"--help"}, d / "help.log");
  ASSERT_EQ(wait_for(gone), 0);  // reaped: no process has this pid now
  const fs::path output = write_file(d / ("out.h5.partial-" + std::to_string(gone)), "half a file");
  const fs::path checkpoint = write_file(d / ("out.h5.ckpt.partial-" + std::to_string(gone)), "half a checkpoint");
  std::string log;
  ASSERT_EQ(run_tiny(d, {"--quiet"}, log), 0) << log;
  EXPECT_THAT(log, HasSubstr("note: removed " + output.string() + ", left by a run that was killed"));
  EXPECT_THAT(log, HasSubstr("note: removed " + checkpoint.string() + ", left by a run that was killed"));
  EXPECT_FALSE(fs::exists(output));
  EXPECT_FALSE(fs::exists(checkpoint));
  EXPECT_TRUE(fs::exists(d / "out.h5"));
}

TEST(MemoryCheck, ASmallRunFitsAndTheEstimateGrowsWithWhatItKeeps) {
  Spec spec = io::load_config_string(kTiny, {}, "tiny").spec;
  EXPECT_TRUE(cli::memory_problem(spec, 2).empty());
  const double plain = cli::estimated_run_bytes(spec);
  spec.run.snapshot_interval = 1.0;  // 21 snapshots held until the file is written
  EXPECT_GT(cli::estimated_run_bytes(spec), plain);
}

// A waiting time at the very end of the run has no lag after it: the summary
// says so instead of printing A = nan.
TEST(RunCommand, AWaitingTimeAtTheEndOfTheRunIsSummarisedWithoutNan) {
  const fs::path d = work_dir("run_tw_end");
  std::string log;
  ASSERT_EQ(run_tiny(d, {"--quiet", "--set", "run.time=20", "--set", "vacf.waiting_times=[2, 20]"}, log), 0) << log;
  EXPECT_THAT(log, HasSubstr("VACF tw=20     (no lag near 1, 5 or 20 left before the end of the run)"));
  EXPECT_THAT(log, HasSubstr("VACF tw=2      A(+1) ="));
  EXPECT_THAT(log, Not(HasSubstr("nan")));
}

// With sample_interval = 3 the summary's VACF lags are 3 and 6, and say so
// (not A(+1) and A(+5), the sample indices); a last
// sample before the run's end is said to be what tau_end means.
TEST(RunCommand, TheSummaryLabelsTheLagsAndTheLastSampleItQuotes) {
  const fs::path d = work_dir("run_coarse_samples");
  std::string log;
  ASSERT_EQ(run_tiny(d,
                     {"--quiet", "--set", "run.time=10", "--set", "run.relax_time=3", "--set", "run.sample_interval=3",
                      "--set", "vacf.waiting_times=[0, 3]"},
                     log),
            0)
      << log;
  EXPECT_THAT(log, HasSubstr("VACF tw=0      A(+3) ="));
  EXPECT_THAT(log, HasSubstr(" A(+6) ="));
  EXPECT_THAT(log, Not(HasSubstr("A(+1)")));
  EXPECT_THAT(log, Not(HasSubstr("A(+5)")));
  EXPECT_THAT(log, HasSubstr("samples     the last at tau = 9, before the end (run.time = 10, sample_interval = 3)"));
}

// Particles that come to rest on a plate that does not carry them crawl: the
// TC model keeps them bouncing elastically at a height that no longer
// shrinks. The run says why, while running, instead of seeming to hang.
// Without gravity a very inelastic moving plate (e_w = 0.05) does this; under
// gravity with a plate too weak to lift them (A omega^2 = 3.9 < g = 5) the
// velocity-kick plane does (its grains show as kicks that would point into
// the plate, reversed instead), while the moving plate carries them (below).
TEST(RunCommand, ARunCrawlingOnParticlesRestingOnThePlateSaysWhy) {
  for (const std::string model : {"moving", "velocity-kick"}) {
    const fs::path d = work_dir("run_resting_" + model);
    const fs::path cfg = write_file(d / "c.toml", kTiny);
    const std::vector<std::string> resting =
        model == "moving" ? std::vector<std::string>{"--set", "base.restitution=0.05"}
                          : std::vector<std::string>{"--set", "system.gravity=5", "--set", "collisions.restitution=0.5"};
    std::vector<std::string> command = {"run", cfg.string(), "-o", (d / "out.h5").string(), "--quiet", "--set",
                                        "system.particles=200", "--set", "run.time=100", "--set",
                                        "base.model=\"" + model + "\""};
    command.insert(command.end(), resting.begin(), resting.end());
    const pid_t pid = spawn(command, d / "run.log");
    const std::string note = model == "moving" ? "were wall contacts made elastic by the TC model"
                                               : "were velocity-kick contacts that would have sent a particle into";
    wait_until([&] { return read_text(d / "run.log").find(note) != std::string::npos; });
    ::kill(pid, SIGTERM);
    EXPECT_EQ(wait_for(pid), 130);
    const std::string log = read_text(d / "run.log");
    EXPECT_THAT(log, HasSubstr(note)) << model;
    EXPECT_THAT(log, HasSubstr("particles are resting on the plate and the run crawls")) << model;
  }
}

// The same grains on the moving plate under gravity ride it (base.rest_speed
// derived from tc): the run ends, with no crawling note, and its summary
// and file count the rides.
TEST(RunCommand, GrainsRestingOnTheMovingPlateRideItAndTheRunEnds) {
  const fs::path d = work_dir("run_riding");
  std::string log;
  ASSERT_EQ(run_tiny(d, {"--set", "system.particles=200", "--set", "run.time=100", "--set", "system.gravity=5", "--set",
                         "collisions.restitution=0.5"},
                     log),
            0)
      << log;
  EXPECT_THAT(log, Not(HasSubstr("crawls")));
  EXPECT_THAT(log, HasSubstr("rides on the plate (a grain that came to rest on it"));
  const io::RunOutput out = io::read_run(d / "out.h5");
  EXPECT_GT(out.counters.rides, 0u);
  EXPECT_EQ(out.samples.back().counters.rides, out.counters.rides);
  EXPECT_LE(out.counters.takeoffs, out.counters.rides);
}

// A campaign extended with a newer build reuses the older run files, whose
// sample times were now - relax_time (last bits off k * interval): times equal
// but for rounding aggregate; other times are still refused.
TEST(Aggregate, RunFilesWhoseSampleTimesDifferOnlyInTheLastBitsAggregate) {
  const fs::path d = work_dir("aggregate_rounding");
  std::string log;
  ASSERT_EQ(run_tiny(d, {"--quiet"}, log), 0) << log;
  const auto shifted_copy = [&](const std::string& name, double shift) {
    io::RunOutput out = io::read_run(d / "out.h5");
    for (Sample& s : out.samples)
      if (s.tau != 0.0) s.tau = shift == 0.0 ? std::nextafter(s.tau, HUGE_VAL) : s.tau + shift;
    io::write_run(d / name, out);
    return d / name;
  };
  const fs::path rounded = shifted_copy("rounded.h5", 0.0), later = shifted_copy("later.h5", 0.01);
  EXPECT_NO_THROW(campaign::aggregate_runs({d / "out.h5", rounded}));
  try {
    campaign::aggregate_runs({d / "out.h5", later});
    ADD_FAILURE() << "aggregated runs sampled at other times";
  } catch (const io::OutputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("the sample times of"));
  }
}

// ---- Files of the layout before docs/file-format.md's (tests/data/layout1) -------

const fs::path kLayout1 = fs::path(GRANMIX_TEST_DATA_DIR) / "layout1" / "campaign";

// The old build's ensemble (read by today's reader) equals today's aggregate
// of the old build's run files: the same formula over the same numbers.
TEST(Aggregate, RunFilesOfTheOlderLayoutAggregateAsTheOlderBuildDid) {
  const fs::path point = kLayout1 / "runs" / "restitution=0.9";
  const io::EnsemblePoint now = aggregate_runs({point / "replica-0.h5", point / "replica-1.h5"});
  const io::EnsembleOutput then = io::read_ensemble(kLayout1 / "ensemble.h5");
  const auto at = std::find_if(then.points.begin(), then.points.end(),
                               [](const io::EnsemblePoint& p) { return p.label == "restitution=0.9"; });
  ASSERT_NE(at, then.points.end());
  ASSERT_EQ(now.observables.size(), at->observables.size());
  for (std::size_t k = 0; k < now.observables.size(); ++k) {
    EXPECT_EQ(now.observables[k].first, at->observables[k].first);
    expect_same_values(now.observables[k].second.value, at->observables[k].second.value, now.observables[k].first);
    // units the old files lacked, from today's table of the same names
    EXPECT_FALSE(now.observables[k].second.unit.empty()) << now.observables[k].first;
  }
  expect_same_values(now.vacf.mean.raw, at->vacf.mean.raw, "vacf raw");
  expect_same_values(now.profiles.mean.density, at->profiles.mean.density, "density profile");
  EXPECT_TRUE(now.left_out.empty());
}

// A campaign of the older build extended by this one (a third replica): the
// old run files are kept and averaged with the new ones.
TEST_F(CampaignRun, ACampaignOfTheOlderLayoutIsExtendedWithNewRuns) {
  const fs::path d = work_dir("layout1_extended");
  fs::copy(kLayout1, d / "out", fs::copy_options::recursive);
  const fs::path kept = d / "out" / "runs" / "restitution=0.9" / "replica-0.h5";
  const auto size_before = fs::file_size(kept);
  ASSERT_EQ(campaign(d / "out" / "campaign.toml", d / "out", {"ensemble.replicas=3"}), 0);
  EXPECT_EQ(fs::file_size(kept), size_before);
  EXPECT_FALSE(io::read_series(kept, "temperature").unit.empty());  // the reader's table
  const io::EnsembleOutput e = io::read_ensemble(d / "out" / "ensemble.h5");
  EXPECT_EQ(e.replicas, 3u);
  ASSERT_EQ(e.points.size(), 2u);
  for (const auto& [name, series] : e.points[0].observables) EXPECT_FALSE(series.unit.empty()) << name;
}

TEST(RunCommand, ACheckpointOfAnotherConfigIsIgnoredWithANote) {
  const fs::path d = work_dir("run_foreign_ckpt");
  const fs::path cfg = write_file(d / "c.toml", kTiny);
  auto args = [&](const std::string& seed) {
    return std::vector<std::string>{"run",          cfg.string(), "-o",  (d / "out.h5").string(), "--quiet",
                                    "--checkpoint-every", "0.05", "--set", "system.particles=3000",   "--set",
                                    "run.time=300", "--set",      "run.seed=" + seed};
  };
  const pid_t pid = spawn(args("1"), d / "seed1.log");
  wait_until([&] { return fs::exists(d / "out.h5.ckpt"); });
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  if (wait_for(pid) == 0) GTEST_SKIP() << "the run finished before SIGTERM arrived";
  ASSERT_TRUE(fs::exists(d / "out.h5.ckpt"));

  ASSERT_EQ(wait_for(spawn(args("2"), d / "seed2.log")), 0) << read_text(d / "seed2.log");
  EXPECT_THAT(read_text(d / "seed2.log"),
              AllOf(HasSubstr("ignored checkpoint out.h5.ckpt (it was written for a different config)"),
                    HasSubstr("starting from the beginning"), Not(HasSubstr("resumed from"))));
  EXPECT_TRUE(io::is_complete(d / "out.h5"));
  EXPECT_FALSE(fs::exists(d / "out.h5.ckpt"));

  write_file(d / "out.h5.ckpt", "not a checkpoint");
  ASSERT_EQ(wait_for(spawn(args("2"), d / "garbage.log")), 0) << read_text(d / "garbage.log");
  EXPECT_THAT(read_text(d / "garbage.log"), HasSubstr("ignored checkpoint out.h5.ckpt"));
}

// What `granmix campaign CFG -o OUT --dry-run` prints (exit status 0 expected).
std::string dry_run_output(const fs::path& cfg, const fs::path& out_dir) {
  CampaignOptions o;
  o.config = cfg.string();
  o.output = out_dir.string();
  o.dry_run = true;
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(run_campaign_threads(o), 0);
  return ::testing::internal::GetCapturedStdout();
}

TEST(CampaignCommand, DryRunListsTheRunsAndWritesNothing) {
  const fs::path d = work_dir("dry_run");
  const fs::path cfg = write_file(d / "c.toml", std::string(kTiny) + "[ensemble]\nreplicas = 2\n");
  const std::string out = dry_run_output(cfg, d / "out");
  EXPECT_THAT(out, AllOf(HasSubstr("1 grid point x 2 replicas = 2 runs"), HasSubstr(std::to_string(replica_seed(7, 1))),
                         HasSubstr("to do")));
  EXPECT_FALSE(fs::exists(d / "out"));
}

// A dry run beside a campaign at work says so: the runs it lists as not done
// may be running (it listed them as "to do").
TEST(CampaignCommand, DryRunBesideARunningCampaignSaysRunsMayBeInProgress) {
  const fs::path d = work_dir("dry_run_running");
  const fs::path cfg = write_file(d / "c.toml", std::string(kTiny) + "[ensemble]\nreplicas = 2\n");
  const DirectoryLock running(d / "out");  // as a campaign holds it (flock: another open file)
  const std::string out = dry_run_output(cfg, d / "out");
  EXPECT_THAT(out, AllOf(HasSubstr("a campaign is running in"), HasSubstr("pid " + std::to_string(::getpid())),
                         HasSubstr("to do or running")));
}

// ---- Checkpoints ----------------------------------------------------------------------

TEST(CampaignCheckpoint, FileRoundTripAndCorruptionIsDetected) {
  const fs::path d = work_dir("ckpt_file");
  Checkpoint c;
  c.config = "[run]\nseed = 1\n";
  c.wall_seconds = 12.5;
  c.tau = 3.25;
  c.engine = {1, 2, 3, 4, 5};
  write_checkpoint(d / "x.ckpt", c);
  const Checkpoint r = read_checkpoint(d / "x.ckpt");
  EXPECT_EQ(r.config, c.config);
  EXPECT_EQ(r.wall_seconds, c.wall_seconds);
  EXPECT_EQ(r.tau, c.tau);
  EXPECT_EQ(r.engine, c.engine);
  {
    std::fstream f(d / "x.ckpt", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(20);
    f.put('\x7f');
  }
  EXPECT_THROW(read_checkpoint(d / "x.ckpt"), CheckpointError);
  EXPECT_THROW(read_checkpoint(d / "missing.ckpt"), CheckpointError);
}

// A run stopped midway (as by Ctrl-C) leaves a checkpoint; executed again it
// continues from it and ends with the same file as an uninterrupted run.
TEST(CampaignCheckpoint, StoppedRunContinuesBitForBit) {
  const fs::path d = work_dir("ckpt_stop");
  const fs::path cfg = write_file(d / "c.toml", std::string(kTiny) + "[ensemble]\nreplicas = 1\n");
  const Plan plan = make_plan(cfg, {"system.particles=2000", "run.time=200"}, d / "out");
  prepare_directory(plan, std::vector<RunState>(plan.runs.size(), RunState::todo));
  RunPlan straight = plan.runs[0];
  straight.file = d / "straight.h5";
  straight.checkpoint = d / "straight.ckpt";
  JobOptions options;
  options.checkpoint_every = 0;
  ASSERT_EQ(execute_run(straight, options, {}).status, RunResult::Status::done);

  std::atomic<bool> stop{false};
  options.stop = &stop;
  const RunResult first = execute_run(plan.runs[0], options, [&](double f) {
    if (f > 0.4) stop = true;
  });
  ASSERT_EQ(first.status, RunResult::Status::interrupted);
  EXPECT_TRUE(first.checkpoint_saved);
  ASSERT_TRUE(fs::exists(plan.runs[0].checkpoint));
  stop = false;
  const RunResult second = execute_run(plan.runs[0], options, {});
  ASSERT_EQ(second.status, RunResult::Status::done) << second.message;
  EXPECT_TRUE(second.resumed);
  EXPECT_NEAR(second.resumed_at_tau, first.stopped_at_tau, 1e-12);
  EXPECT_FALSE(fs::exists(plan.runs[0].checkpoint));
  for (const std::string& name : io::list_series(straight.file)) {
    expect_same_values(io::read_series(plan.runs[0].file, name).value, io::read_series(straight.file, name).value,
                       name);
  }
  expect_same_values(io::read_vacf(plan.runs[0].file).raw, io::read_vacf(straight.file).raw, "vacf");
}

// kill -9 while a long run is in progress: it resumes from its last periodic
// checkpoint and the campaign ends as an uninterrupted one.
TEST(CampaignCheckpoint, KilledRunResumesFromItsCheckpoint) {
  const fs::path d = work_dir("ckpt_kill");
  const fs::path cfg = write_file(d / "c.toml", std::string(kTiny) + "[ensemble]\nreplicas = 1\n");
  auto args = [&](const fs::path& out) {
    return std::vector<std::string>{"campaign", cfg.string(), "-o", out.string(), "--quiet",
                                    "--checkpoint-every", "0.02", "--set", "system.particles=4000",
                                    "--set", "run.time=300"};
  };
  ASSERT_EQ(wait_for(spawn(args(d / "reference"), d / "reference.log")), 0) << read_text(d / "reference.log");
  const pid_t pid = spawn(args(d / "resumed"), d / "killed.log");
  const fs::path ckpt = d / "resumed" / "runs" / "base" / "replica-0.ckpt";
  wait_until([&] { return fs::exists(ckpt); });
  ::kill(pid, SIGKILL);
  wait_for(pid);
  if (!fs::exists(ckpt)) GTEST_SKIP() << "the run finished before a checkpoint was written";
  ASSERT_EQ(wait_for(spawn(args(d / "resumed"), d / "resumed.log")), 0) << read_text(d / "resumed.log");
  EXPECT_THAT(read_text(d / "resumed.log"), HasSubstr("resumed from its checkpoint"));
  expect_same_ensemble(d / "reference" / "ensemble.h5", d / "resumed" / "ensemble.h5");
}

// The summary names species by their own names, in columns as wide as the
// longest, and labels the temperature ratio with them.
TEST(RunCommand, TheSummaryAlignsLongSpeciesNamesAndLabelsTheRatioWithThem) {
  const fs::path d = work_dir("run_long_names");
  std::string log;
  ASSERT_EQ(run_tiny(d, {"--quiet", "--set", "species[0].name=\"big_grain_of_sand\"", "--set", "species[1].name=\"s\""},
                     log),
            0)
      << log;
  const std::size_t big = log.find("  species big_grain_of_sand m = "), small = log.find("  species s ");
  ASSERT_NE(big, std::string::npos) << log;
  ASSERT_NE(small, std::string::npos) << log;
  auto column = [&](std::size_t line, const std::string& field) { return log.find(field, line) - line; };
  EXPECT_EQ(column(big, " m = "), column(small, " m = ")) << log;
  EXPECT_EQ(column(big, " N = "), column(small, " N = ")) << log;
  EXPECT_EQ(column(big, " T(tau_end) = "), column(small, " T(tau_end) = ")) << log;
  EXPECT_EQ(column(big, " <v^2>/3 = "), column(small, " <v^2>/3 = ")) << log;
  EXPECT_THAT(log, HasSubstr("  T_big_grain_of_sand/T_s "));
  EXPECT_THAT(log, Not(HasSubstr("T_A/T_B")));
}

// Under gravity strong enough to stratify the gas (m g L_z / T well above
// 0.2), the summary says the Enskog cooling rate does not apply and why; a
// homogeneous periodic gas gets no such caveat.
TEST(RunCommand, UnderGravityTheSummarySaysTheEnskogRateDoesNotApply) {
  const fs::path d = work_dir("run_gravity_caveat");
  std::string log;
  ASSERT_EQ(run_tiny(d, {"--quiet", "--set", "system.gravity=0.5"}, log), 0) << log;
  EXPECT_THAT(log, HasSubstr("Enskog's zeta is that of a homogeneous gas at the mean density and does not apply: "
                             "under gravity the density falls with height (m g L_z / T = "));
  ASSERT_EQ(run_tiny(d, {"--quiet", "--set", "system.boundary=\"periodic\"", "--set", "vacf.waiting_times=[2]"}, log), 0)
      << log;
  EXPECT_THAT(log, HasSubstr("  cooling     measured zeta = "));
  EXPECT_THAT(log, Not(HasSubstr("does not apply")));
}

// The summary gives each species' Sonine a2 and kurtosis, and kinetic
// theory's values only where they apply: an elastic periodic gas (the
// Maxwellian), not a vibrated box; and each species' D from its MSD, over
// the horizontal axes in a vibrated box.
TEST(RunCommand, TheSummaryGivesTheVelocityDistributionsShapeAndTheTheoryWhereItApplies) {
  const fs::path d = work_dir("run_distribution_summary");
  std::string log;
  ASSERT_EQ(run_tiny(d, {"--quiet"}, log), 0) << log;
  EXPECT_THAT(log, HasSubstr("  velocities  Sonine a2 and kurtosis <v_x^4>/<v_x^2>^2 at the end (second-half mean): A a2 = "));
  EXPECT_THAT(log, Not(HasSubstr("theory: a2")));
  EXPECT_THAT(log, HasSubstr("  diffusion   D = slope of the MSD / 4 over the second half (x, y: the vibrated box's "
                             "horizontal axes): A "));
  ASSERT_EQ(run_tiny(d, {"--quiet", "--set", "system.boundary=\"periodic\"", "--set", "collisions.restitution=1.0",
                         "--set", "vacf.waiting_times=[2]"},
                     log),
            0)
      << log;
  EXPECT_THAT(log, HasSubstr("theory: a2 = 0.0000, kurtosis = 3 (1 + a2) = 3.0000 (an elastic gas: the Maxwellian)"));
  EXPECT_THAT(log, HasSubstr("  diffusion   D = slope of the MSD / 6 over the second half (x, y, z): A "));
  EXPECT_THAT(log, Not(HasSubstr("Chapman-Enskog")));  // two species: no one-species value
}

// ---- granmix info ----------------------------------------------------------------

// The lines of `text` from the one starting with `first` to the one starting
// with `last`, both included.
std::string lines_between(const std::string& text, const std::string& first, const std::string& last) {
  const std::size_t a = text.find(first);
  if (a == std::string::npos) return "";
  const std::size_t b = text.find(last, a);
  if (b == std::string::npos) return "";
  return text.substr(a, text.find('\n', b) - a);
}

// `granmix info` of a finished run prints the summary `granmix run` printed,
// line for line, says the file is complete and gives the config it ran.
TEST(InfoCommand, ReprintsTheRunsSummaryAndConfigAndSaysItIsComplete) {
  const fs::path d = work_dir("info_complete");
  std::string log;
  ASSERT_EQ(run_tiny(d, {"--quiet"}, log), 0) << log;
  const std::string summary = lines_between(log, "granmix run:", "  output ");
  ASSERT_FALSE(summary.empty()) << log;
  ASSERT_EQ(wait_for(spawn({"info", (d / "out.h5").string()}, d / "info.log")), 0) << read_text(d / "info.log");
  const std::string info = read_text(d / "info.log");
  EXPECT_THAT(info, HasSubstr("  file        complete: the run finished"));
  EXPECT_THAT(info, HasSubstr("file layout 2"));
  EXPECT_EQ(lines_between(info, "granmix run:", "  output "), summary);
  EXPECT_THAT(info, HasSubstr(io::read_config_text(d / "out.h5")));
  ASSERT_EQ(wait_for(spawn({"info", (d / "out.h5").string(), "--no-config"}, d / "short.log")), 0);
  EXPECT_THAT(read_text(d / "short.log"), Not(HasSubstr("[system]")));
}

// A file saved part way (the viewer's Write HDF5) is said to be incomplete,
// with how far it got.
TEST(InfoCommand, AFileSavedPartWayIsSaidToBeIncomplete) {
  const fs::path d = work_dir("info_partial");
  std::string log;
  ASSERT_EQ(run_tiny(d, {"--quiet"}, log), 0) << log;
  io::RunOutput r = io::read_run(d / "out.h5");
  r.completed = false;
  r.samples.resize(r.samples.size() / 2);
  io::write_run(d / "partial.h5", r);
  ASSERT_EQ(wait_for(spawn({"info", (d / "partial.h5").string()}, d / "info.log")), 0) << read_text(d / "info.log");
  EXPECT_THAT(read_text(d / "info.log"),
              HasSubstr("incomplete: saved part way, at tau = " + shortest_text(r.samples.back().tau) +
                        " of run.time = 20"));
}

// Not a run's file: exit status 2 and a message naming the file and why.
TEST(InfoCommand, WhatIsNotARunsFileIsRefusedByName) {
  const fs::path d = work_dir("info_bad");
  EXPECT_EQ(wait_for(spawn({"info", (d / "missing.h5").string()}, d / "missing.log")), 2);
  EXPECT_THAT(read_text(d / "missing.log"), HasSubstr("cannot read '" + (d / "missing.h5").string() + "': no such file"));
  const fs::path toml = write_file(d / "c.toml", kTiny);
  EXPECT_EQ(wait_for(spawn({"info", toml.string()}, d / "toml.log")), 2);
  EXPECT_THAT(read_text(d / "toml.log"), HasSubstr("granmix: error: cannot read '" + toml.string() + "'"));
  const fs::path ensemble = fs::path(GRANMIX_TEST_DATA_DIR) / "layout1" / "campaign" / "ensemble.h5";
  EXPECT_EQ(wait_for(spawn({"info", ensemble.string()}, d / "ensemble.log")), 2);
  EXPECT_THAT(read_text(d / "ensemble.log"), HasSubstr("it is a campaign's ensemble, not a run's file"));
}

}  // namespace
}  // namespace granmix::campaign
