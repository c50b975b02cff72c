// HDF5 output: a synthetic run written and read back, the H5MD layout checked
// with the plain HDF5 C API, and failed writes leaving nothing behind.
#include "io/h5_writer.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "io/atomic_file.hpp"
#include "io/h5_support.hpp"
#include "io/config.hpp"

namespace granmix::io {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A scratch directory per test, removed afterwards.
class H5WriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("granmix_h5_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  // Files in the scratch directory other than `keep`.
  std::vector<std::string> stray_files(const std::string& keep = "") const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_))
      if (e.path().filename() != keep) out.push_back(e.path().filename().string());
    return out;
  }
  fs::path dir_;
};

// A small but complete run: 2 species, 5 samples, 2 waiting times x 4 lags,
// 3 profile bins, 2 snapshots of 4 particles, a steered parameter.
RunOutput synthetic_run() {
  RunOutput r;
  Config cfg = load_config_string("[system]\nparticles = 4\n[run]\nsnapshot_interval = 50\n");
  r.config_text = cfg.resolved_toml;
  r.spec = cfg.spec;
  const std::size_t S = 2;
  for (int i = 0; i < 5; ++i) {
    Sample s;
    s.tau = -1.0 + 0.5 * i;
    s.kinetic_energy = {1.0 + i, 2.0 + i};
    s.temperature = {0.5 + i, 0.25 + i};
    s.mean_square_velocity = {0.1 * i, 0.2 * i};
    s.momentum = {1e-15 * i, -2e-15, 3e-15};
    s.temperature_ratio = 1.0 + 0.1 * i;
    s.cooling_rate = 0.01 * i;
    s.enskog_cooling_rate = 0.011 * i;
    s.counters.events = 1000u * i;
    s.counters.pair_collisions = 100u * i;
    s.counters.pair_collisions_by_species = {10u * i, 20u * i, 20u * i, 50u * i};
    s.counters.cell_crossings = 700u * i;
    s.counters.plate_contacts = 7u * i;
    s.counters.lid_contacts = 3u * i;
    s.counters.tc_activations = static_cast<std::uint64_t>(i);
    s.counters.tc_wall_activations = static_cast<std::uint64_t>(i / 2);
    s.counters.kick_reversals = 0;
    s.counters.rides = 4u * i;
    s.counters.takeoffs = 2u * i;
    s.counters.stale_events = 50u * i;
    s.counters.energy_injected = 0.3 * i;
    s.counters.energy_dissipated = 0.2 * i;
    s.counters.pair_energy_dissipated = 0.15 * i;
    s.counters.virial = 12.5 * i;
    s.potential_energy = 0.125 * i;
    s.plate_height = std::sin(i);
    s.plate_velocity = std::cos(i);
    s.mean_height = {1.0 + i, 2.0 + 0.5 * i};
    s.height_spread = {0.5, 0.25 * i};
    s.height_ratio = s.mean_height[0] / s.mean_height[1];
    s.sonine_a2 = {0.01 * i, -0.02 * i};
    s.velocity_kurtosis = {3.0 + 0.03 * i, 3.0 - 0.06 * i};
    s.mean_square_displacement = {i < 2 ? std::nan("") : 1.5 * i, i < 2 ? std::nan("") : 2.5 * i};
    for (std::size_t k = 0; k < S * velocity_bins::kComponentBins; ++k) s.velocity_distribution.push_back(0.001 * k + i);
    for (std::size_t k = 0; k < S * velocity_bins::kSpeedBins; ++k) s.speed_distribution.push_back(0.002 * k + i);
    r.samples.push_back(s);
  }
  VacfResult& v = r.vacf;
  v.waiting_times = {10, 50};
  v.lag = {0, 1, 2, 3};
  v.species = S;
  for (std::size_t w = 0; w < 2; ++w)
    for (std::size_t k = 0; k < 4; ++k)
      for (std::size_t a = 0; a < S; ++a) {
        const double x = 100.0 * w + 10.0 * k + a;
        v.raw.push_back(x);
        v.normalized.push_back(k == 3 && w == 1 ? std::numeric_limits<double>::quiet_NaN() : x / 1000);
        v.paper_form.push_back(x / 500);
      }
  v.origins_used = {1, 1};
  HeightProfiles& p = r.profiles;
  p.z = {0.5, 1.5, 2.5};
  p.bin_width = 1.0;
  p.density = {1, 2, 3, 4, 5, 6};
  p.temperature = {6, 5, 4, 3, 2, 1};
  p.temperature_total = {5.5, 3.5, 1.5};
  p.samples = 17;
  p.fit_t0 = 6.1;
  p.fit_lambda = 0.3;
  p.fit_lambda_stderr = 0.01;
  p.fit_lambda_blocks = 10;
  for (int f = 0; f < 2; ++f) {
    Snapshot s;
    s.tau = 50.0 * f;
    s.events = 3000u + 500u * static_cast<unsigned>(f);
    s.phase = Phase::inelastic;
    s.box = {10, 10, 10};
    for (int i = 0; i < 4; ++i) {
      for (int d = 0; d < 3; ++d) {
        s.position.push_back(i + 0.1 * d + f);
        s.velocity.push_back(-i - 0.1 * d - f);
      }
      s.species.push_back(static_cast<std::uint8_t>(i % 2));
    }
    s.plate_height = 0.05 * f;
    s.plate_velocity = -0.5 * f;
    r.snapshots.push_back(s);
  }
  r.parameter_log = {{12.5, "restitution 0.8"}, {40.0, "plate A = 0.2, f = 2"}};
  r.box = {10, 10, 10};
  r.counters = r.samples.back().counters;
  r.wall_seconds = 1.25;
  r.collisions_per_second = 3.2e6;
  return r;
}

// ---- plain HDF5 access for checking the layout -------------------------------

std::vector<hsize_t> dims_of(hid_t file, const char* path) {
  const hid_t ds = H5Dopen2(file, path, H5P_DEFAULT);
  EXPECT_GE(ds, 0) << path;
  if (ds < 0) return {};
  const hid_t sp = H5Dget_space(ds);
  std::vector<hsize_t> d(static_cast<std::size_t>(H5Sget_simple_extent_ndims(sp)));
  H5Sget_simple_extent_dims(sp, d.data(), nullptr);
  H5Sclose(sp);
  H5Dclose(ds);
  return d;
}

std::string string_attr(hid_t loc, const char* obj, const char* name) {
  const hid_t a = H5Aopen_by_name(loc, obj, name, H5P_DEFAULT, H5P_DEFAULT);
  EXPECT_GE(a, 0) << obj << "@" << name;
  if (a < 0) return "";
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);  // granmix writes UTF-8 strings
  char* p = nullptr;
  H5Aread(a, t, &p);
  std::string s = p ? p : "";
  H5free_memory(p);
  H5Tclose(t);
  H5Aclose(a);
  return s;
}

std::vector<int> int_attr(hid_t loc, const char* obj, const char* name) {
  const hid_t a = H5Aopen_by_name(loc, obj, name, H5P_DEFAULT, H5P_DEFAULT);
  EXPECT_GE(a, 0) << obj << "@" << name;
  if (a < 0) return {};
  const hid_t sp = H5Aget_space(a);
  std::vector<int> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(sp)));
  H5Aread(a, H5T_NATIVE_INT, v.data());
  H5Sclose(sp);
  H5Aclose(a);
  return v;
}

// ---- tests ---------------------------------------------------------------------

TEST_F(H5WriterTest, WritesTheH5mdLayout) {
  const fs::path out = dir_ / "run.h5";
  const RunOutput r = synthetic_run();
  write_run(out, r);
  ASSERT_TRUE(fs::exists(out));
  EXPECT_TRUE(stray_files("run.h5").empty());

  const hid_t f = H5Fopen(out.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  EXPECT_EQ(int_attr(f, "/h5md", "version"), (std::vector<int>{1, 1}));
  EXPECT_EQ(string_attr(f, "/h5md/creator", "name"), "granmix");
  EXPECT_FALSE(string_attr(f, "/h5md/creator", "version").empty());
  EXPECT_FALSE(string_attr(f, "/h5md/author", "name").empty());

  using D = std::vector<hsize_t>;
  for (const char* name : {"kinetic_energy", "temperature", "mean_square_velocity", "mean_height", "height_spread"}) {
    const std::string g = std::string("/observables/") + name;
    EXPECT_EQ(dims_of(f, (g + "/value").c_str()), (D{5, 2})) << name;
    EXPECT_EQ(dims_of(f, (g + "/step").c_str()), (D{5})) << name;
    EXPECT_EQ(dims_of(f, (g + "/time").c_str()), (D{5})) << name;
  }
  for (const char* name :
       {"kinetic_energy_total", "temperature_ratio", "cooling_rate", "enskog_cooling_rate", "collisions",
        "plate_contacts", "lid_contacts", "tc_activations", "tc_wall_activations", "kick_reversals", "rides", "takeoffs", "cell_crossings", "events",
        "energy_injected", "energy_dissipated", "pair_energy_dissipated", "virial", "potential_energy",
        "plate_height", "plate_velocity", "height_ratio"})
    EXPECT_EQ(dims_of(f, (std::string("/observables/") + name + "/value").c_str()), (D{5})) << name;
  EXPECT_EQ(dims_of(f, "/observables/momentum/value"), (D{5, 3}));
  EXPECT_EQ(dims_of(f, "/observables/collisions_by_pair/value"), (D{5, 2, 2}));

  EXPECT_EQ(dims_of(f, "/analysis/vacf/waiting_times"), (D{2}));
  EXPECT_EQ(dims_of(f, "/analysis/vacf/lag"), (D{4}));
  EXPECT_EQ(dims_of(f, "/analysis/vacf/raw"), (D{2, 4, 2}));
  EXPECT_EQ(dims_of(f, "/analysis/vacf/normalized"), (D{2, 4, 2}));
  EXPECT_EQ(dims_of(f, "/analysis/vacf/origins"), (D{2}));
  EXPECT_EQ(dims_of(f, "/analysis/vacf/paper_form"), (D{2, 4, 2}));
  EXPECT_EQ(dims_of(f, "/analysis/profiles/z"), (D{3}));
  EXPECT_EQ(dims_of(f, "/analysis/profiles/density"), (D{3, 2}));
  EXPECT_EQ(dims_of(f, "/analysis/profiles/temperature"), (D{3, 2}));
  EXPECT_EQ(dims_of(f, "/analysis/profiles/temperature_total"), (D{3}));
  for (const char* a : {"fit_T0", "fit_lambda", "fit_lambda_stderr", "fit_lambda_blocks", "samples", "bin_width"})
    EXPECT_GT(H5Aexists_by_name(f, "/analysis/profiles", a, H5P_DEFAULT), 0) << a;

  EXPECT_EQ(dims_of(f, "/particles/all/position/value"), (D{2, 4, 3}));
  EXPECT_EQ(dims_of(f, "/particles/all/velocity/value"), (D{2, 4, 3}));
  EXPECT_EQ(dims_of(f, "/particles/all/species"), (D{4}));  // time-independent
  for (const char* constant : {"/particles/all/id", "/particles/all/mass", "/particles/all/diameter"})
    EXPECT_EQ(dims_of(f, constant), (D{4})) << constant;
  EXPECT_EQ(dims_of(f, "/particles/all/position/step"), (D{2}));
  EXPECT_EQ(dims_of(f, "/particles/all/position/time"), (D{2}));
  EXPECT_EQ(dims_of(f, "/particles/all/box/edges"), (D{3}));
  EXPECT_EQ(int_attr(f, "/particles/all/box", "dimension"), (std::vector<int>{3}));
  {
    const hid_t a = H5Aopen_by_name(f, "/particles/all/box", "boundary", H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(a, 0);
    const hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, H5T_VARIABLE);
    H5Tset_cset(t, H5T_CSET_UTF8);
    char* p[3] = {nullptr, nullptr, nullptr};
    H5Aread(a, t, p);
    EXPECT_STREQ(p[0], "periodic");
    EXPECT_STREQ(p[1], "periodic");
    EXPECT_STREQ(p[2], "none");
    for (char* s : p) H5free_memory(s);
    H5Tclose(t);
    H5Aclose(a);
  }

  EXPECT_EQ(string_attr(f, "/parameters", "config"), r.config_text);
  EXPECT_EQ(dims_of(f, "/parameters/parameter_log/tau"), (D{2}));
  EXPECT_EQ(dims_of(f, "/parameters/parameter_log/text"), (D{2}));
  EXPECT_EQ(int_attr(f, "/granmix", "completed"), (std::vector<int>{1}));
  EXPECT_EQ(dims_of(f, "/granmix/species_names"), (D{2}));
  EXPECT_EQ(dims_of(f, "/granmix/masses"), (D{2}));
  EXPECT_EQ(dims_of(f, "/granmix/diameters"), (D{2}));
  EXPECT_EQ(dims_of(f, "/granmix/restitution"), (D{2, 2}));
  EXPECT_EQ(dims_of(f, "/granmix/counters/pair_collisions_by_species"), (D{2, 2}));
  EXPECT_GT(H5Aexists_by_name(f, "/granmix", "wall_seconds", H5P_DEFAULT), 0);
  H5Fclose(f);
}

// A failed system call is quoted by what failed and why (a full disk), not
// by HDF5's whole record of the call; other messages are kept as they are.
TEST(H5Errors, ASystemCallsFailureIsCutToWhatAndWhy) {
  const std::string write_failed =
      "file write failed: time = Tue Dec 22 14:32:55 2026\n, filename = 'out.h5.partial-755', file descriptor = 3, "
      "errno = 28, error message = 'No space left on device', buf = 0x5646ab95d930, total write size = 3056";
  EXPECT_EQ(io::h5::condensed(write_failed), "file write failed: No space left on device");
  EXPECT_EQ(io::h5::condensed("object 'value' doesn't exist"), "object 'value' doesn't exist");
  EXPECT_EQ(io::h5::condensed("truncated file: eof = 96, sblock->base_addr = 0, stored_eof = 2048"),
            "truncated file: eof = 96, sblock->base_addr = 0, stored_eof = 2048");
}

// A real failing call is quoted by HDF5's innermost entry, the one naming
// the cause (the missing link), not the API's "unable to open dataset".
TEST_F(H5WriterTest, AMissingDatasetIsQuotedByHdf5sInnermostReason) {
  const fs::path file = dir_ / "missing.h5";
  write_run(file, synthetic_run());
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  ASSERT_GE(H5Ldelete(f, "/observables/events/value", H5P_DEFAULT), 0);
  H5Fclose(f);
  try {
    read_run(file);
    FAIL() << "read without error";
  } catch (const OutputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no dataset /observables/events/value (HDF5: object 'value' doesn't exist)"));
  }
}

// A file that cannot be read says why: empty, an HDF5 file cut short (with
// HDF5's own account), or not HDF5 at all.
TEST_F(H5WriterTest, AnUnreadableFileIsNamedEmptyTruncatedOrNotHdf5) {
  const fs::path whole = dir_ / "whole.h5";
  write_run(whole, synthetic_run());
  auto message = [](const fs::path& file) {
    try {
      read_run(file);
    } catch (const OutputError& e) {
      return std::string(e.what());
    }
    return std::string("read without error");
  };
  const fs::path cut = dir_ / "cut.h5", empty = dir_ / "empty.h5", text = dir_ / "text.h5";
  {
    std::ifstream in(whole, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_GT(bytes.size(), 4000u);
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    std::ofstream(empty, std::ios::binary) << "";
    std::ofstream(text, std::ios::binary) << "[system]\nparticles = 10\n";
  }
  EXPECT_THAT(message(cut), HasSubstr("'" + cut.string() + "': an HDF5 file that is truncated or damaged ("));
  EXPECT_THAT(message(cut), HasSubstr("HDF5 says: truncated file"));
  EXPECT_THAT(message(empty), HasSubstr("'" + empty.string() + "': it is empty (0 bytes)"));
  EXPECT_THAT(message(text), HasSubstr("'" + text.string() + "': not an HDF5 file (it does not start with HDF5's signature)"));
}

TEST_F(H5WriterTest, RoundTrip) {
  const fs::path out = dir_ / "run.h5";
  const RunOutput a = synthetic_run();
  write_run(out, a);
  EXPECT_TRUE(is_complete(out));
  const RunOutput b = read_run(out);

  EXPECT_EQ(b.config_text, a.config_text);
  EXPECT_EQ(b.spec.system.particles, a.spec.system.particles);
  EXPECT_EQ(b.spec.run.snapshot_interval, a.spec.run.snapshot_interval);
  ASSERT_EQ(b.samples.size(), a.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    const Sample &x = a.samples[i], &y = b.samples[i];
    EXPECT_EQ(y.tau, x.tau);
    EXPECT_EQ(y.kinetic_energy, x.kinetic_energy);
    EXPECT_EQ(y.temperature, x.temperature);
    EXPECT_EQ(y.mean_square_velocity, x.mean_square_velocity);
    EXPECT_EQ(y.momentum, x.momentum);
    EXPECT_EQ(y.temperature_ratio, x.temperature_ratio);
    EXPECT_EQ(y.cooling_rate, x.cooling_rate);
    EXPECT_EQ(y.enskog_cooling_rate, x.enskog_cooling_rate);
    EXPECT_EQ(y.counters.events, x.counters.events);
    EXPECT_EQ(y.counters.pair_collisions, x.counters.pair_collisions);
    EXPECT_EQ(y.counters.pair_collisions_by_species, x.counters.pair_collisions_by_species);
    EXPECT_EQ(y.counters.cell_crossings, x.counters.cell_crossings);
    EXPECT_EQ(y.counters.plate_contacts, x.counters.plate_contacts);
    EXPECT_EQ(y.counters.lid_contacts, x.counters.lid_contacts);
    EXPECT_EQ(y.counters.tc_activations, x.counters.tc_activations);
    EXPECT_EQ(y.counters.tc_wall_activations, x.counters.tc_wall_activations);
    EXPECT_EQ(y.counters.kick_reversals, x.counters.kick_reversals);
    EXPECT_EQ(y.counters.rides, x.counters.rides);
    EXPECT_EQ(y.counters.takeoffs, x.counters.takeoffs);
    EXPECT_EQ(y.counters.stale_events, x.counters.stale_events);
    EXPECT_EQ(y.counters.energy_injected, x.counters.energy_injected);
    EXPECT_EQ(y.counters.energy_dissipated, x.counters.energy_dissipated);
    EXPECT_EQ(y.counters.pair_energy_dissipated, x.counters.pair_energy_dissipated);
    EXPECT_EQ(y.counters.virial, x.counters.virial);
    EXPECT_EQ(y.potential_energy, x.potential_energy);
    EXPECT_EQ(y.plate_height, x.plate_height);
    EXPECT_EQ(y.plate_velocity, x.plate_velocity);
    EXPECT_EQ(y.mean_height, x.mean_height);
    EXPECT_EQ(y.height_spread, x.height_spread);
    EXPECT_EQ(y.height_ratio, x.height_ratio);
    EXPECT_EQ(y.sonine_a2, x.sonine_a2);
    EXPECT_EQ(y.velocity_kurtosis, x.velocity_kurtosis);
    for (std::size_t j = 0; j < 2; ++j)
      EXPECT_TRUE(y.mean_square_displacement[j] == x.mean_square_displacement[j] ||
                  (std::isnan(y.mean_square_displacement[j]) && std::isnan(x.mean_square_displacement[j])));
    EXPECT_EQ(y.velocity_distribution, x.velocity_distribution);
    EXPECT_EQ(y.speed_distribution, x.speed_distribution);
  }
  EXPECT_EQ(b.vacf.waiting_times, a.vacf.waiting_times);
  EXPECT_EQ(b.vacf.lag, a.vacf.lag);
  EXPECT_EQ(b.vacf.raw, a.vacf.raw);
  EXPECT_EQ(b.vacf.origins_used, a.vacf.origins_used);
  EXPECT_EQ(b.vacf.paper_form, a.vacf.paper_form);
  EXPECT_EQ(b.vacf.species, 2u);
  ASSERT_EQ(b.vacf.normalized.size(), a.vacf.normalized.size());
  for (std::size_t i = 0; i < a.vacf.normalized.size(); ++i) {
    if (std::isnan(a.vacf.normalized[i]))
      EXPECT_TRUE(std::isnan(b.vacf.normalized[i]));
    else
      EXPECT_EQ(b.vacf.normalized[i], a.vacf.normalized[i]);
  }
  EXPECT_EQ(b.vacf.at(b.vacf.raw, 1, 2, 1), 121.0);  // [w][k][a]
  EXPECT_EQ(b.profiles.z, a.profiles.z);
  EXPECT_EQ(b.profiles.density, a.profiles.density);
  EXPECT_EQ(b.profiles.temperature, a.profiles.temperature);
  EXPECT_EQ(b.profiles.temperature_total, a.profiles.temperature_total);
  EXPECT_EQ(b.profiles.samples, 17u);
  EXPECT_EQ(b.profiles.bin_width, 1.0);
  EXPECT_EQ(b.profiles.fit_t0, 6.1);
  EXPECT_EQ(b.profiles.fit_lambda, 0.3);
  EXPECT_EQ(b.profiles.fit_lambda_stderr, 0.01);
  EXPECT_EQ(b.profiles.fit_lambda_blocks, 10u);
  ASSERT_EQ(b.snapshots.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(b.snapshots[k].tau, a.snapshots[k].tau);
    EXPECT_EQ(b.snapshots[k].events, a.snapshots[k].events);
    EXPECT_EQ(b.snapshots[k].position, a.snapshots[k].position);
    EXPECT_EQ(b.snapshots[k].velocity, a.snapshots[k].velocity);
    EXPECT_EQ(b.snapshots[k].species, a.snapshots[k].species);
    EXPECT_EQ(b.snapshots[k].box, a.snapshots[k].box);
    EXPECT_EQ(b.snapshots[k].plate_height, a.snapshots[k].plate_height);
    EXPECT_EQ(b.snapshots[k].plate_velocity, a.snapshots[k].plate_velocity);
  }
  ASSERT_EQ(b.parameter_log.size(), 2u);
  EXPECT_EQ(b.parameter_log[1].tau, 40.0);
  EXPECT_EQ(b.parameter_log[1].what, "plate A = 0.2, f = 2");
  EXPECT_EQ(b.box, a.box);
  EXPECT_EQ(b.wall_seconds, 1.25);
  EXPECT_EQ(b.collisions_per_second, 3.2e6);
  EXPECT_EQ(b.counters.pair_collisions, a.counters.pair_collisions);
  EXPECT_EQ(b.counters.pair_collisions_by_species, a.counters.pair_collisions_by_species);
  EXPECT_EQ(b.counters.energy_injected, a.counters.energy_injected);
  EXPECT_EQ(b.counters.virial, a.counters.virial);
  EXPECT_EQ(b.counters.pair_energy_dissipated, a.counters.pair_energy_dissipated);
  EXPECT_TRUE(b.completed);
}

TEST_F(H5WriterTest, SeriesReaders) {
  const fs::path out = dir_ / "run.h5";
  write_run(out, synthetic_run());
  const Series t = read_series(out, "temperature");
  EXPECT_EQ(t.shape, (std::vector<std::size_t>{5, 2}));
  EXPECT_EQ(t.width(), 2u);
  // the step is the events run before the sample (synthetic_run: 1000 i)
  EXPECT_EQ(t.step, (std::vector<std::int64_t>{0, 1000, 2000, 3000, 4000}));
  EXPECT_EQ(t.unit, "T0");
  EXPECT_TRUE(t.per_species);
  EXPECT_THAT(t.description, HasSubstr("T_a = m_a <v^2>_a / 3"));
  EXPECT_EQ(t.time, (std::vector<double>{-1.0, -0.5, 0.0, 0.5, 1.0}));
  EXPECT_EQ(t.at(3, 1), 3.25);
  const Series c = read_series(out, "collisions");
  EXPECT_EQ(c.at(4), 400.0);
  EXPECT_EQ(read_series(out, "kinetic_energy_total").at(2), 3.0 + 4.0);
  const auto names = list_series(out);
  for (const char* n : {"kinetic_energy", "temperature", "collisions", "energy_injected", "energy_dissipated",
                        "temperature_ratio", "momentum", "cooling_rate", "enskog_cooling_rate"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  EXPECT_THROW(read_series(out, "no_such_thing"), OutputError);
  EXPECT_EQ(read_config_text(out), synthetic_run().config_text);
}

// A file of the layout before docs/file-format.md's (tests/data/layout1,
// written by the build before it) reads back whole: its per-frame species,
// its flat pair table, and units from today's table of the same names.
TEST_F(H5WriterTest, AFileOfTheOlderLayoutReadsBack) {
  const fs::path old = fs::path(GRANMIX_TEST_DATA_DIR) / "layout1" / "run.h5";
  const RunOutput r = read_run(old);
  EXPECT_TRUE(r.completed);
  ASSERT_EQ(r.samples.size(), 11u);
  EXPECT_EQ(r.samples.back().counters.pair_collisions_by_species.size(), 4u);
  ASSERT_EQ(r.snapshots.size(), 5u);
  EXPECT_EQ(r.snapshots.front().species.size(), 60u);
  EXPECT_EQ(r.snapshots.back().species, r.snapshots.front().species);
  EXPECT_EQ(r.snapshots.back().events, 0u);  // layout 1 does not say
  EXPECT_EQ(r.spec.system.species[0].name, "big grain");
  const Series t = read_series(old, "temperature");
  EXPECT_EQ(t.step.front(), 0);
  EXPECT_EQ(t.step.back(), 10);  // layout 1: the sample's index
  EXPECT_EQ(t.unit, "T0");
  EXPECT_TRUE(t.per_species);
  // written before the velocity distributions: none are made up
  EXPECT_TRUE(r.samples.back().sonine_a2.empty());
  EXPECT_TRUE(r.samples.back().velocity_distribution.empty());
  EXPECT_TRUE(r.samples.back().mean_square_displacement.empty());
}

// The velocity distributions per species, [n][S][bins], with their units,
// descriptions and species names (docs/file-format.md).
TEST_F(H5WriterTest, VelocityDistributionsAreSpeciesTablesOfFixedBins) {
  const fs::path out = dir_ / "run.h5";
  const RunOutput r = synthetic_run();
  write_run(out, r);
  const Series d = read_series(out, "velocity_distribution");
  ASSERT_EQ(d.shape, (std::vector<std::size_t>{r.samples.size(), 2, velocity_bins::kComponentBins}));
  EXPECT_EQ(d.at(3, velocity_bins::kComponentBins + 7), r.samples[3].velocity_distribution[velocity_bins::kComponentBins + 7]);
  EXPECT_TRUE(d.per_species);
  EXPECT_EQ(d.unit, "1");
  EXPECT_NE(d.description.find("50 bins of width 0.2 from -5 to 5"), std::string::npos) << d.description;
  const Series c = read_series(out, "speed_distribution");
  ASSERT_EQ(c.shape, (std::vector<std::size_t>{r.samples.size(), 2, velocity_bins::kSpeedBins}));
  const Series a2 = read_series(out, "sonine_a2");
  ASSERT_EQ(a2.shape, (std::vector<std::size_t>{r.samples.size(), 2}));
  EXPECT_EQ(a2.at(4, 1), r.samples[4].sonine_a2[1]);
  EXPECT_NE(a2.description.find("(3/5) <v^4>_a / <v^2>_a^2 - 1"), std::string::npos) << a2.description;
  EXPECT_EQ(read_series(out, "velocity_kurtosis").at(2, 0), r.samples[2].velocity_kurtosis[0]);
}

TEST_F(H5WriterTest, NoSnapshotsNoParticlesGroupAndEmptyVacf) {
  RunOutput r = synthetic_run();
  r.snapshots.clear();
  r.parameter_log.clear();
  r.vacf = VacfResult{};
  r.profiles = HeightProfiles{};  // e.g. a periodic box
  r.spec.system.boundary = Boundary::periodic;
  const fs::path out = dir_ / "run.h5";
  write_run(out, r);
  const hid_t f = H5Fopen(out.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  EXPECT_LE(H5Lexists(f, "/particles", H5P_DEFAULT), 0);
  EXPECT_LE(H5Lexists(f, "/parameters/parameter_log", H5P_DEFAULT), 0);
  EXPECT_EQ(dims_of(f, "/analysis/vacf/raw"), (std::vector<hsize_t>{0, 0, 2}));
  H5Fclose(f);
  const RunOutput b = read_run(out);
  EXPECT_TRUE(b.snapshots.empty());
  EXPECT_TRUE(b.parameter_log.empty());
  EXPECT_TRUE(b.vacf.waiting_times.empty());
  EXPECT_TRUE(b.profiles.z.empty());
}

TEST_F(H5WriterTest, IncompleteRunMarked) {
  RunOutput r = synthetic_run();
  r.completed = false;
  const fs::path out = dir_ / "run.h5";
  write_run(out, r);
  EXPECT_FALSE(is_complete(out));
}

TEST_F(H5WriterTest, WriteThatThrowsMidwayLeavesNoFile) {
  RunOutput r = synthetic_run();
  r.samples[3].kinetic_energy.pop_back();  // discovered after the file is created
  const fs::path out = dir_ / "run.h5";
  try {
    write_run(out, r);
    FAIL() << "no error";
  } catch (const OutputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("sample 3"));
    EXPECT_THAT(e.what(), HasSubstr("kinetic_energy"));
    EXPECT_THAT(e.what(), HasSubstr(out.string()));
  }
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(stray_files().empty());

  // Late failures too: VACF and snapshots are written after the observables.
  r = synthetic_run();
  r.snapshots[1].velocity.pop_back();
  EXPECT_THROW(write_run(out, r), OutputError);
  EXPECT_FALSE(fs::exists(out));
  r = synthetic_run();
  r.vacf.raw.pop_back();
  EXPECT_THROW(write_run(out, r), OutputError);
  EXPECT_FALSE(fs::exists(out));
  r = synthetic_run();
  r.counters.pair_collisions_by_species.clear();  // the very last dataset
  EXPECT_THROW(write_run(out, r), OutputError);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(stray_files().empty());
}

TEST_F(H5WriterTest, FailedWriteKeepsTheExistingFile) {
  const fs::path out = dir_ / "run.h5";
  std::ofstream(out) << "previous results";
  RunOutput r = synthetic_run();
  r.profiles.density.pop_back();
  EXPECT_THROW(write_run(out, r), OutputError);
  std::ifstream in(out);
  std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(content, "previous results");
  EXPECT_TRUE(stray_files("run.h5").empty());
  // A good write replaces it.
  write_run(out, synthetic_run());
  EXPECT_TRUE(is_complete(out));
}

TEST_F(H5WriterTest, TextWrittenAtomicallyReplacesTheFileOnlyWhenComplete) {
  const fs::path out = dir_ / "saved.toml";
  write_text_atomically(out, "[system]\nparticles = 10\n");
  std::ifstream in(out);
  const std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(content, "[system]\nparticles = 10\n");
  EXPECT_TRUE(stray_files("saved.toml").empty());
  EXPECT_THROW(write_text_atomically(dir_ / "missing_dir" / "x.toml", "x"), OutputError);
  EXPECT_TRUE(stray_files("saved.toml").empty());
}

TEST_F(H5WriterTest, UnwritableOutputRejectedUpFront) {
  const fs::path out = dir_ / "nonexistent_dir" / "x.h5";
  try {
    check_output_writable(out);
    FAIL() << "no error";
  } catch (const OutputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot write output '" + out.string() + "'"));
    EXPECT_THAT(e.what(), HasSubstr("directory '" + (dir_ / "nonexistent_dir").string() + "' does not exist"));
  }
  EXPECT_THROW(write_run(out, synthetic_run()), OutputError);
  EXPECT_FALSE(fs::exists(dir_ / "nonexistent_dir"));

  // The output names a directory.
  EXPECT_THROW(check_output_writable(dir_), OutputError);
  // Its "directory" is a file.
  std::ofstream(dir_ / "file") << "x";
  EXPECT_THAT([&] {
    try {
      check_output_writable(dir_ / "file" / "x.h5");
    } catch (const OutputError& e) {
      return std::string(e.what());
    }
    return std::string();
  }(),
              HasSubstr("is not a directory"));
  // A writable directory passes and leaves nothing behind.
  EXPECT_NO_THROW(check_output_writable(dir_ / "ok.h5"));
  EXPECT_NO_THROW(check_output_writable("relative_name_in_cwd.h5"));
  EXPECT_EQ(stray_files("file").size(), 0u);
}

TEST_F(H5WriterTest, AtomicFileRemovesTemporaryUnlessCommitted) {
  const fs::path out = dir_ / "a.dat";
  fs::path temp;
  {
    AtomicFile f(out);
    temp = f.temp_path();
    EXPECT_EQ(temp.parent_path(), out.parent_path());
    EXPECT_THAT(temp.filename().string(), HasSubstr("a.dat.partial-"));
    std::ofstream(temp) << "half";
    EXPECT_TRUE(fs::exists(temp));
  }
  EXPECT_FALSE(fs::exists(temp));
  EXPECT_FALSE(fs::exists(out));
  {
    AtomicFile f(out);
    std::ofstream(f.temp_path()) << "whole";
    f.commit();
    EXPECT_TRUE(f.committed());
  }
  EXPECT_TRUE(fs::exists(out));
  EXPECT_TRUE(stray_files("a.dat").empty());
  // Committing without a temporary file is an error, not a silent success.
  AtomicFile g(dir_ / "b.dat");
  EXPECT_THROW(g.commit(), OutputError);
}

// Rough spheres: the rotational observables and the angular velocities of
// the snapshots, written from a real run and read back.
TEST_F(H5WriterTest, RoughSpheresWriteTheirRotationAndReadItBack) {
  Config cfg = load_config_string(
      "[system]\nparticles = 300\nboundary = \"periodic\"\n[collisions]\ntangential_restitution = 0.4\n"
      "[run]\nrelax_time = 1\ntime = 4\nsnapshot_interval = 2\n[vacf]\nwaiting_times = [0]\n");
  Simulation sim(cfg.spec);
  sim.advance_to(1e9);
  const fs::path out = dir_ / "rough.h5";
  write_run(out, make_run_output(sim, cfg.resolved_toml, 1.0));
  const Series t_rot = read_series(out, "rotational_temperature");
  const Series ratio = read_series(out, "rotational_temperature_ratio");
  const Series e_rot = read_series(out, "rotational_energy_total");
  const std::size_t n = sim.samples().size();
  ASSERT_EQ(t_rot.shape, (std::vector<std::size_t>{n, 2}));
  ASSERT_EQ(ratio.shape, (std::vector<std::size_t>{n, 2}));
  const Sample& last = sim.samples().back();
  EXPECT_EQ(t_rot.at(n - 1, 1), last.rotational_temperature[1]);
  EXPECT_EQ(ratio.at(n - 1, 0), last.rotational_temperature[0] / last.temperature[0]);
  EXPECT_EQ(e_rot.at(n - 1), last.total_rotational_energy());
  const RunOutput back = read_run(out);
  ASSERT_EQ(back.snapshots.size(), sim.stored_snapshots().size());
  EXPECT_EQ(back.snapshots.back().angular_velocity, sim.stored_snapshots().back().angular_velocity);
  EXPECT_EQ(back.samples.back().rotational_temperature, last.rotational_temperature);
  const hid_t f = H5Fopen(out.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  EXPECT_EQ(dims_of(f, "/particles/all/angular_velocity/value"), (std::vector<hsize_t>{3, 300, 3}));
  EXPECT_EQ(dims_of(f, "/granmix/tangential_restitution"), (std::vector<hsize_t>{2, 2}));
  H5Fclose(f);
}

TEST_F(H5WriterTest, SmoothSpheresWriteNoRotation) {
  const fs::path out = dir_ / "run.h5";
  write_run(out, synthetic_run());
  const std::vector<std::string> names = list_series(out);
  EXPECT_EQ(std::count(names.begin(), names.end(), "rotational_temperature"), 0);
  EXPECT_TRUE(read_run(out).snapshots.front().angular_velocity.empty());
}

// A pid that no process has now: a child that has exited and been reaped.
pid_t pid_of_a_finished_process() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  return child;
}

TEST_F(H5WriterTest, TemporariesOfKilledProcessesAreRemovedAndOthersKept) {
  const fs::path out = dir_ / "run.h5";
  const auto make = [&](const std::string& name) {
    std::ofstream(dir_ / name) << "half";
    return dir_ / name;
  };
  const fs::path killed = make("run.h5.partial-" + std::to_string(pid_of_a_finished_process()));
  const fs::path running = make("run.h5.partial-" + std::to_string(::getppid()));
  const fs::path mine = make("run.h5.partial-" + std::to_string(::getpid()));
  const fs::path other_output = make("other.h5.partial-" + std::to_string(pid_of_a_finished_process()));
  const fs::path not_a_pid = make("run.h5.partial-12ab");

  EXPECT_EQ(remove_stale_temporaries(out), std::vector<fs::path>{killed});
  EXPECT_FALSE(fs::exists(killed));
  for (const fs::path& kept : {running, mine, other_output, not_a_pid}) EXPECT_TRUE(fs::exists(kept)) << kept;
}

}  // namespace
}  // namespace granmix::io
