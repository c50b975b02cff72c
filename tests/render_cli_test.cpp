// `granmix render`, `figures` and `export` as a user runs them, on small
// runs made here with `granmix run`; with DISPLAY unset (no X server).
#include <gtest/gtest.h>

#include <hdf5.h>
#include <vtkCell.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkXMLPolyDataReader.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include "campaign/aggregate.hpp"
#include "granmix/rough_theory.hpp"
#include "granmix/theory.hpp"
#include "io/ensemble_writer.hpp"
#include "io/h5_writer.hpp"
#include "offscreen_window.hpp"
#include "render_support.hpp"
#include "style.hpp"

namespace granmix {
namespace {

namespace fs = std::filesystem;

const fs::path& work() {
  static const fs::path dir = [] {
    fs::path d = fs::path(GRANMIX_TEST_WORK_DIR) / std::to_string(getpid());
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

// The work files stay for a look when a test failed, and go when all passed.
class RemoveWorkWhenPassed : public ::testing::Environment {
 public:
  void TearDown() override {
    if (::testing::UnitTest::GetInstance()->Passed()) {
      std::error_code ec;
      std::filesystem::remove_all(work(), ec);
    }
  }
};
[[maybe_unused]] ::testing::Environment* const kRemoveWork =
    ::testing::AddGlobalTestEnvironment(new RemoveWorkWhenPassed);

struct Result {
  int status = -1;
  std::string output;  // stdout and stderr
};

// Runs granmix with `args` (a shell-quoted string) in the work directory.
Result granmix(const std::string& args, const std::string& env = "") {
  const fs::path log = work() / "last_command.log";
  const std::string cmd = "cd '" + work().string() + "' && " + env + " '" + GRANMIX_BINARY + "' " + args + " > '" +
                          log.string() + "' 2>&1";
  Result r;
  const int raw = std::system(cmd.c_str());
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.output = test::read_text(log);
  return r;
}

// The small vibrated binary mixture of these tests: 600 particles (a box of
// 31 sigma), the plate at A = 1 sigma (big enough to see it move), f = 1,
// a frame every quarter period.
std::string tiny_config(double e, int seed = 1) {
  char buf[1200];
  std::snprintf(buf, sizeof buf, R"([system]
particles = 600
number_density = 0.02
[[species]]
name = "A"
mass = 1.0
diameter = 1.0
fraction = 0.5
[[species]]
name = "B"
mass = 0.1
diameter = 1.0
fraction = 0.5
[collisions]
restitution = %g
[base]
amplitude = 1.0
frequency = 1.0
[run]
seed = %d
relax_time = 1
time = 8
sample_interval = 0.25
snapshot_interval = 0.25
[vacf]
waiting_times = [1, 2, 4]
[profiles]
bins = 12
)",
                e, seed);
  return buf;
}

// Makes (once) RUN e0.9.h5 and friends from tiny_config.
fs::path tiny_run(double e, int seed = 1) {
  char name[64];
  std::snprintf(name, sizeof name, "tiny_e%.2f_s%d", e, seed);
  const fs::path h5 = work() / (std::string(name) + ".h5");
  if (fs::exists(h5)) return h5;
  const fs::path toml = work() / (std::string(name) + ".toml");
  std::ofstream(toml) << tiny_config(e, seed);
  const Result r = granmix("run '" + toml.string() + "' -o '" + h5.string() + "' --quiet");
  EXPECT_EQ(r.status, 0) << r.output;
  return h5;
}

std::size_t count_files(const fs::path& dir, const std::string& ext) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().extension() == ext ? 1 : 0;
  return n;
}

// Makes (once) rough.h5 from tiny_config with rough spheres (beta = 0.5),
// beside its config rough.toml.
fs::path rough_run() {
  const fs::path toml = work() / "rough.toml", run = work() / "rough.h5";
  if (fs::exists(run)) return run;
  std::string cfg = tiny_config(0.9, 3);
  cfg.replace(cfg.find("[collisions]\n"), 13, "[collisions]\ntangential_restitution = 0.5\n");
  std::ofstream(toml) << cfg;
  const Result r = granmix("run '" + toml.string() + "' -o '" + run.string() + "' --quiet");
  EXPECT_EQ(r.status, 0) << r.output;
  return run;
}

// ---- render ---------------------------------------------------------------------

// --color spin draws |omega| of rough spheres, from a run's file or a config;
// smooth spheres have none: exit status 2 naming the option, no folder made.
TEST(RenderCommand, ColourBySpinOfRoughSpheresAndARefusalForSmoothOnes) {
  const fs::path rough = rough_run();
  Result r = granmix("render '" + rough.string() + "' --out spin --size 240x180 --every 16 --color spin");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("colour by spin"), std::string::npos) << r.output;
  const viewer::Image img = viewer::read_png(work() / "spin" / "frame_00001.png");
  EXPECT_GT(test::count_pixels(img, [](const std::uint8_t* p) { return !test::is_white(p); }), 2000u);
  r = granmix("render rough.toml --out spin_cfg --size 240x180 --interval 4 -q --color spin");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(count_files(work() / "spin_cfg", ".png"), 3u);

  const fs::path smooth = tiny_run(0.9);
  r = granmix("render '" + smooth.string() + "' --out spin_smooth --color spin");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--color spin needs rough spheres"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no angular velocities"), std::string::npos) << r.output;
  r = granmix("render tiny_e0.90_s1.toml --out spin_smooth --color spin");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("collisions.tangential_restitution"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(work() / "spin_smooth"));
}


TEST(RenderCommand, OnePngPerSnapshotShowingBothSpeciesAndThePlate) {
  EXPECT_EQ(std::getenv("DISPLAY"), nullptr);
  const fs::path run = tiny_run(0.9);
  const Result r = granmix("render '" + run.string() + "' --out frames --size 320x240");
  ASSERT_EQ(r.status, 0) << r.output;
  // tau = 0, 0.25, ..., 8: 33 snapshots.
  ASSERT_EQ(count_files(work() / "frames", ".png"), 33u);
  std::vector<viewer::Image> frames;
  for (int k : {0, 1, 3, 32}) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", k);
    frames.push_back(viewer::read_png(work() / "frames" / name));
  }
  for (const viewer::Image& img : frames) {
    ASSERT_EQ(img.width, 320);
    ASSERT_EQ(img.height, 240);
    // Not blank: a good part of the image is drawn.
    const auto drawn = test::count_pixels(img, [](const std::uint8_t* p) { return !test::is_white(p); });
    EXPECT_GT(drawn, 320u * 240u / 20);
    // Half A, half B: about as many pixels of each colour (below the caption).
    const double a = static_cast<double>(test::count_pixels(img, test::is_species_a, 0, 0.25, 1, 1));
    const double b = static_cast<double>(test::count_pixels(img, test::is_species_b, 0, 0.25, 1, 1));
    ASSERT_GT(a, 300);
    ASSERT_GT(b, 300);
    EXPECT_GT(a / b, 0.6);
    EXPECT_LT(a / b, 1.6);
  }
  // Frames 1 and 3 are half a period apart (tau = 0.25 and 0.75): the plate
  // is at +A and -A, 2 sigma apart, about 9 pixels in this image.
  const int up = test::top_of_lowest_band(frames[1], test::is_plate, 0.35, 0.65, 0.5);
  const int down = test::top_of_lowest_band(frames[2], test::is_plate, 0.35, 0.65, 0.5);
  ASSERT_GT(up, 120);  // in the lower half
  ASSERT_GT(down, 120);
  EXPECT_GE(down - up, 6) << "plate top rows " << up << " and " << down;
  std::printf("plate top rows %d and %d\n", up, down);
}

TEST(RenderCommand, SimulatesAConfigAndDrawsTheSameFrames) {
  const fs::path run = tiny_run(0.9);
  ASSERT_EQ(granmix("render '" + run.string() + "' --out from_file --size 200x150 --every 8 -q").status, 0);
  const fs::path toml = work() / "tiny_e0.90_s1.toml";
  const Result r = granmix("render '" + toml.string() + "' --out from_config --size 200x150 --every 8");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("5 frames"), std::string::npos) << r.output;
  ASSERT_EQ(count_files(work() / "from_config", ".png"), 5u);  // tau = 0, 2, 4, 6, 8
  // The same spec gives the same trajectory: the frames match the stored snapshots.
  for (const char* name : {"frame_00000.png", "frame_00004.png"}) {
    const viewer::Image a = viewer::read_png(work() / "from_file" / name);
    const viewer::Image b = viewer::read_png(work() / "from_config" / name);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < a.rgb.size(); ++i) differ += std::abs(a.rgb[i] - b.rgb[i]) > 8 ? 1 : 0;
    EXPECT_LT(differ, a.rgb.size() / 100) << name;
  }
}

// --color-range: a fixed MIN:MAX (a top far above every speed leaves all
// particles at the dark end of the map), auto (each frame its own range,
// which reaches the bright end in every frame), and the first frame's range
// by default; a bad range is exit status 2.
TEST(RenderCommand, ColourRangeFixedPerFrameOrTheFirstFrames) {
  const fs::path run = tiny_run(0.9);
  const auto colours = [&](const std::string& opts, const std::string& dir) {
    const Result r = granmix("render '" + run.string() + "' --out " + dir + " --size 320x240 --every 16 --color speed " + opts);
    EXPECT_EQ(r.status, 0) << r.output;
    const viewer::Image img = viewer::read_png(work() / dir / "frame_00002.png");  // tau = 8
    // Dark (the map's low end, purple) and bright (green to yellow) particle pixels.
    const std::size_t dark = test::count_pixels(img, [](const std::uint8_t* p) {
      const test::Hsv c = test::hsv(p);
      return c.s > 0.4 && c.h > 260 && c.h < 320 && c.v < 0.6;
    }, 0.0, 0.0, 0.8, 1.0);  // left of the colour bar
    const std::size_t bright = test::count_pixels(img, [](const std::uint8_t* p) {
      const test::Hsv c = test::hsv(p);
      return c.s > 0.4 && c.h > 50 && c.h < 130 && c.v > 0.5;
    }, 0.0, 0.0, 0.8, 1.0);
    return std::make_pair(r.output, std::make_pair(dark, bright));
  };
  const auto [fixed_out, fixed] = colours("--color-range 0:1000", "range_fixed");
  EXPECT_NE(fixed_out.find("colours     speed 0 to 1000 in every frame (--color-range)"), std::string::npos) << fixed_out;
  EXPECT_GT(fixed.first, 100u);
  EXPECT_EQ(fixed.second, 0u);
  const auto [auto_out, per_frame] = colours("--color-range auto", "range_auto");
  EXPECT_NE(auto_out.find("each frame its own range (auto"), std::string::npos) << auto_out;
  EXPECT_GT(per_frame.second, 20u);
  const auto [first_out, first] = colours("", "range_first");
  EXPECT_NE(first_out.find("in every frame (the first frame's range)"), std::string::npos) << first_out;
  for (const char* bad : {"2:1", "0:x", "fast", "1:inf"}) {
    const Result r = granmix("render '" + run.string() + "' --out range_bad --color speed --color-range " + bad);
    EXPECT_EQ(r.status, 2) << bad;
    EXPECT_NE(r.output.find("--color-range must be first, auto or MIN:MAX"), std::string::npos) << r.output;
  }
  EXPECT_EQ(granmix("render '" + run.string() + "' --out range_bad --color-range 0:1").status, 2);  // by species
  EXPECT_FALSE(fs::exists(work() / "range_bad"));
}

// Frames a whole plate period apart all find the plate at z_b = 0: the
// summary says so and suggests an interval; a quarter period apart, nothing.
TEST(RenderCommand, FramesThatAliasThePlatePeriodAreNoted) {
  const fs::path toml = work() / "tiny_e0.90_s1.toml";
  tiny_run(0.9);
  Result r = granmix("render '" + toml.string() + "' --out alias --size 160x120 --interval 1");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("note        the frames are 1 apart, 1 plate period (1/f = 1): the plate is at the same "
                          "height in every frame"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("a frame interval of 0.05 (20 frames a period) shows its motion"), std::string::npos);
  r = granmix("render '" + toml.string() + "' --out alias_half --size 160x120 --interval 0.5");
  EXPECT_NE(r.output.find("the plate is at the same height in every frame"), std::string::npos) << r.output;
  r = granmix("render '" + toml.string() + "' --out no_alias --size 160x120 --interval 0.25");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.find("plate is at the same height"), std::string::npos) << r.output;
}

TEST(RenderCommand, ColourModesCamerasAndSlab) {
  const fs::path run = tiny_run(0.9);
  for (const char* opts : {"--color speed --camera orbit", "--color height --camera top", "--color energy --camera side",
                           "--camera perspective --slab y:0.5:0.3"}) {
    const Result r = granmix("render '" + run.string() + "' --out modes --size 240x180 --every 16 -q " + opts);
    ASSERT_EQ(r.status, 0) << opts << "\n" << r.output;
    const viewer::Image img = viewer::read_png(work() / "modes" / "frame_00001.png");
    EXPECT_GT(test::count_pixels(img, [](const std::uint8_t* p) { return !test::is_white(p); }), 2000u) << opts;
  }
}

// --msaa auto (the default) multisamples a small system with 4 samples a
// pixel and says so; a number is taken as asked; anything else is refused.
TEST(RenderCommand, MultisamplingIsAutoUnlessAsked) {
  const fs::path run = tiny_run(0.9);
  Result r = granmix("render '" + run.string() + "' --out msaa --size 160x120 --every 16");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("4 x multisampling (--msaa auto: up to 200 000 particles)"), std::string::npos) << r.output;
  r = granmix("render '" + run.string() + "' --out msaa --size 160x120 --every 16 --msaa 0");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("0 x multisampling\n"), std::string::npos) << r.output;
  r = granmix("render '" + run.string() + "' --out msaa --size 160x120 --every 16 --msaa 3");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--msaa must be 0, 2, 4, 8 or auto (got '3')"), std::string::npos) << r.output;
}

TEST(RenderCommand, Mp4WithFfmpegAndAClearMessageWithout) {
  const fs::path run = tiny_run(0.9);
  const bool have_ffmpeg = std::system("command -v ffmpeg > /dev/null 2>&1") == 0;
  if (have_ffmpeg) {
    const Result r = granmix("render '" + run.string() + "' --out movie --size 161x121 --every 4 --mp4 movie.mp4");
    ASSERT_EQ(r.status, 0) << r.output;
    ASSERT_TRUE(fs::exists(work() / "movie.mp4"));
    EXPECT_GT(fs::file_size(work() / "movie.mp4"), 1000u);
  }
  // No ffmpeg on PATH: the frames are written, and the message says what to do.
  const Result r = granmix("render '" + run.string() + "' --out movie2 --size 160x120 --every 8 --mp4 m2.mp4 -q",
                           "PATH=/nonexistent");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("ffmpeg is not installed"), std::string::npos) << r.output;
  EXPECT_EQ(count_files(work() / "movie2", ".png"), 5u);
  EXPECT_FALSE(fs::exists(work() / "m2.mp4"));
}

TEST(RenderCommand, BadInputIsExitStatus2) {
  // A run without snapshots.
  const fs::path toml = work() / "nosnap.toml";
  std::string cfg = tiny_config(0.9);
  cfg.replace(cfg.find("snapshot_interval = 0.25"), 24, "snapshot_interval = 0");
  std::ofstream(toml) << cfg;
  ASSERT_EQ(granmix("run '" + toml.string() + "' -o nosnap.h5 -q").status, 0);
  Result r = granmix("render nosnap.h5 --out x");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("snapshot_interval"), std::string::npos) << r.output;
  r = granmix("render nosnap.toml --out x");  // a config without a frame interval
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("snapshot_interval"), std::string::npos) << r.output;
  EXPECT_EQ(granmix("render '" + tiny_run(0.9).string() + "' --out x --size 10").status, 2);
  EXPECT_EQ(granmix("render '" + tiny_run(0.9).string() + "' --out x --color rainbow").status, 2);
  EXPECT_EQ(granmix("render '" + tiny_run(0.9).string() + "' --out x --camera fisheye").status, 2);
  EXPECT_EQ(granmix("render missing.h5 --out x").status, 2);
  std::ofstream(work() / "frames.toml") << tiny_config(0.9);
  r = granmix("render frames.toml --out x --interval 1e-9");  // 10^9 frames
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("more than 10^6 frames"), std::string::npos) << r.output;
  r = granmix("render '" + tiny_run(0.9).string() + "' --out x --interval 0.5");  // a config's option
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--interval applies to a config"), std::string::npos) << r.output;
  r = granmix("render '" + tiny_run(0.9).string() + "' --out mp4_dir_missing --mp4 /nonexistent/m.mp4");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("/nonexistent"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(work() / "mp4_dir_missing")) << "refused before drawing, and no folder made";
  r = granmix("render '" + tiny_run(0.9).string() + "' --out x --every -1");  // once wrapped to 2^64 - 1
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--every"), std::string::npos) << r.output;
}

// A copy of the tiny run with one value of a frame overwritten: element
// `offset` of /particles/all/<name>/value[frame], stored as `type`. A
// time-independent element (species) is /particles/all/<name> itself, [N].
fs::path damaged_copy(const std::string& copy, const char* name, hid_t type, hsize_t offset, const void* value,
                      hsize_t frame = 0) {
  const fs::path out = work() / copy;
  fs::copy_file(tiny_run(0.9), out, fs::copy_options::overwrite_existing);
  const hid_t file = H5Fopen(out.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  const std::string element = "/particles/all/" + std::string(name);
  const bool time_dependent = H5Lexists(file, (element + "/value").c_str(), H5P_DEFAULT) > 0;
  const hid_t d = H5Dopen2(file, (time_dependent ? element + "/value" : element).c_str(), H5P_DEFAULT);
  const hid_t space = H5Dget_space(d);
  hsize_t dims[3] = {0, 0, 0};
  const int rank = H5Sget_simple_extent_dims(space, dims, nullptr);
  hsize_t start[3] = {frame, offset / (rank == 3 ? 3 : 1), rank == 3 ? offset % 3 : 0};
  if (!time_dependent) start[0] = offset;
  hsize_t count[3] = {1, 1, 1};
  H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
  const hid_t mem = H5Screate_simple(1, count, nullptr);
  EXPECT_GE(H5Dwrite(d, type, mem, space, H5P_DEFAULT, value), 0);
  H5Sclose(mem);
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(file);
  return out;
}

// A frame that cannot be a run's state in other ways: a particle far outside
// the box, a dataset that is missing, frame times that go backwards. All are
// a damaged input: exit status 2, nothing drawn or exported.
TEST(RenderCommand, AFrameOutsideTheBoxMissingDataOrTimeGoingBackIsBadInput) {
  const double far = 1e6;
  const fs::path outside = damaged_copy("outside.h5", "position", H5T_NATIVE_DOUBLE, 3 * 3 + 0, &far);
  Result r = granmix("export '" + outside.string() + "' --format xyz --out damaged2 -q");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("particle 3 is outside the box (coordinate 0 = 1e+06"), std::string::npos) << r.output;

  const fs::path no_velocity = work() / "no_velocity.h5";
  fs::copy_file(tiny_run(0.9), no_velocity, fs::copy_options::overwrite_existing);
  {
    const hid_t file = H5Fopen(no_velocity.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    EXPECT_GE(H5Ldelete(file, "/particles/all/velocity/value", H5P_DEFAULT), 0);
    H5Fclose(file);
  }
  r = granmix("render '" + no_velocity.string() + "' --out damaged2 --size 64x64 -q");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("no dataset /particles/all/velocity/value"), std::string::npos) << r.output;

  const fs::path backwards = work() / "backwards.h5";
  fs::copy_file(tiny_run(0.9), backwards, fs::copy_options::overwrite_existing);
  {
    const hid_t file = H5Fopen(backwards.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t d = H5Dopen2(file, "/particles/all/position/time", H5P_DEFAULT);
    std::vector<double> t(static_cast<std::size_t>(H5Sget_simple_extent_npoints(H5Dget_space(d))));
    H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, t.data());
    ASSERT_GE(t.size(), 3u);
    std::swap(t[1], t[2]);
    EXPECT_GE(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, t.data()), 0);
    H5Dclose(d);
    H5Fclose(file);
  }
  r = granmix("export '" + backwards.string() + "' --out damaged2 -q");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("frame 2 is not later than frame 1"), std::string::npos) << r.output;
}

// Rendering again into a directory of a longer render left its last frames
// there, which ffmpeg's frame_%05d.png then took for part of the movie: they
// are named (not deleted: they may be someone's).
TEST(RenderCommand, FramesLeftByAnEarlierRenderAreNamed) {
  const std::string run = tiny_run(0.9).string();
  ASSERT_EQ(granmix("render '" + run + "' --out leftovers --size 64x64 -q").status, 0);
  const std::size_t all = count_files(work() / "leftovers", ".png");
  ASSERT_GE(all, 3u);
  const Result r = granmix("render '" + run + "' --out leftovers --size 64x64 --every 2");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::size_t now = (all + 1) / 2;
  EXPECT_NE(r.output.find("note: " + std::to_string(all - now) + " files in"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("frame_" + std::string(5 - std::to_string(now).size(), '0') + std::to_string(now) + ".png"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(count_files(work() / "leftovers", ".png"), all) << "nothing is deleted";
}

TEST(RenderCommand, ADamagedFrameIsRefusedNamingTheParticle) {
  // none is drawn (with a made-up colour, or nowhere) or exported as is
  const std::uint8_t species = 7;
  const double nan = std::nan("");
  const fs::path bad_species = damaged_copy("bad_species.h5", "species", H5T_NATIVE_UINT8, 5, &species);
  const fs::path bad_position = damaged_copy("bad_position.h5", "position", H5T_NATIVE_DOUBLE, 3 * 4 + 2, &nan);
  Result r = granmix("render '" + bad_species.string() + "' --out damaged --size 64x64 -q");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("frame 0 of " + bad_species.string() + ": particle 5 has species 7, but the run has 2"),
            std::string::npos)
      << r.output;
  r = granmix("export '" + bad_position.string() + "' --format xyz --out damaged -q");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("particle 4 has a position or velocity that is not a finite number"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(work() / "damaged" / "bad_position.xyz"));
  const fs::path bad_plate = damaged_copy("bad_plate.h5", "plate_height", H5T_NATIVE_DOUBLE, 0, &nan, 2);
  r = granmix("render '" + bad_plate.string() + "' --out damaged --size 64x64 -q");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("frame 2 of " + bad_plate.string() + ": its time or plate state is not a finite number"),
            std::string::npos)
      << r.output;
}

// Every file under a directory (its path below it) with its size and time of change.
std::map<std::string, std::pair<std::uintmax_t, fs::file_time_type>> listing(const fs::path& dir) {
  std::map<std::string, std::pair<std::uintmax_t, fs::file_time_type>> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file())
      out[fs::relative(e.path(), dir).string()] = {fs::file_size(e.path()), fs::last_write_time(e.path())};
  return out;
}

TEST(ExportCommand, AFailedVtpExportLeavesTheEarlierSetAsItWas) {
  // an earlier export of the same run's name, every 8th frame
  const fs::path late = work() / "late_damage.h5";
  fs::copy_file(tiny_run(0.9), late, fs::copy_options::overwrite_existing);
  ASSERT_EQ(granmix("export '" + late.string() + "' --format vtp --out late --every 8 -q").status, 0);
  const auto before = listing(work() / "late");
  ASSERT_EQ(before.size(), 12u) << "frames 0, 8, ..., 32 and the .pvd, and the same of the walls in walls/";
  // frame 6 is damaged: frames 0-5 were written as .vtp files without a .pvd
  const double inf = HUGE_VAL;
  damaged_copy("late_damage.h5", "velocity", H5T_NATIVE_DOUBLE, 0, &inf, 6);
  const Result r = granmix("export '" + late.string() + "' --format vtp --out late -q");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("frame 6 of"), std::string::npos) << r.output;
  EXPECT_EQ(listing(work() / "late"), before) << "no new .vtp, no temporary file, the old ones untouched";
}

// ---- figures ----------------------------------------------------------------------

// The PNG has more pixels of colour c inside the plot area than the
// fraction `share` of its pixels (a legend's swatch is under 0.03%).
void expect_curve(const fs::path& png, std::array<unsigned char, 3> c, double share) {
  const viewer::Image img = viewer::read_png(png);
  const std::size_t n = test::count_pixels(img, test::near_color(c, 30), 0.05, 0.05, 0.98, 0.95);
  EXPECT_GT(static_cast<double>(n), share * img.width * img.height)
      << png << " colour " << int(c[0]) << "," << int(c[1]) << "," << int(c[2]);
}

void expect_vector_files(const fs::path& dir, const std::string& stem) {
  EXPECT_TRUE(test::looks_like_pdf(dir / (stem + ".pdf"))) << stem;
  vtkNew<vtkXMLDataParser> parser;
  parser->SetFileName((dir / (stem + ".svg")).c_str());
  ASSERT_EQ(parser->Parse(), 1) << stem;
  EXPECT_STREQ(parser->GetRootElement()->GetName(), "svg");
}

// A grid point of e = `e` over replica files of seeds 1, 2, ..., aggregated
// as a campaign does.
io::EnsemblePoint ensemble_point(const std::vector<fs::path>& files, double e) {
  io::EnsemblePoint p = campaign::aggregate_runs(files);
  char label[32];
  std::snprintf(label, sizeof label, "e%.2f", e);
  p.label = label;
  p.value_text = {std::to_string(e)};
  p.values = {e};
  p.replicas = files.size();
  for (std::size_t k = 0; k < files.size(); ++k) {
    p.seeds.push_back(k + 1);
    p.files.push_back(files[k].filename().string());
  }
  p.config_text = io::read_config_text(files[0]);
  return p;
}

// An ensemble of `points` sweeping e, replicas of seeds 1, 2, ...
io::EnsembleOutput ensemble_of(std::vector<io::EnsemblePoint> points) {
  io::EnsembleOutput ens;
  ens.keys = {"collisions.restitution"};
  ens.replicas = points.front().replicas;
  ens.seeds = points.front().seeds;
  ens.points = std::move(points);
  return ens;
}

TEST(FiguresCommand, FromOneRun) {
  const fs::path run = tiny_run(0.9);
  const Result r = granmix("figures '" + run.string() + "' --out figs1 --dpi 100");
  ASSERT_EQ(r.status, 0) << r.output;
  const fs::path d = work() / "figs1";
  // e = 0.9: the paper's Fig. 4 panels; no Fig. 3 (e = 0.80, 0.85).
  for (const char* stem : {"fig1_energy_semilog", "fig2_energy_loglog", "fig4_vacf", "fig5_temperature_ratio",
                           "fig6_height_profiles"}) {
    for (const char* ext : {".png", ".pdf", ".svg"}) ASSERT_TRUE(fs::exists(d / (std::string(stem) + ext))) << stem << ext;
    expect_vector_files(d, stem);
  }
  EXPECT_FALSE(fs::exists(d / "fig3_vacf.png"));
  EXPECT_NE(r.output.find("fig3_vacf: no run"), std::string::npos) << r.output;
  // One run: the total in black and each species in its colour.
  expect_curve(d / "fig1_energy_semilog.png", viewer::style::kBlack, 0.002);
  expect_curve(d / "fig1_energy_semilog.png", viewer::style::species(0), 0.001);  // dashed
  expect_curve(d / "fig1_energy_semilog.png", viewer::style::species(1), 0.001);
  // One colour per waiting time (1, 2, 4).
  for (std::size_t w = 0; w < 3; ++w) expect_curve(d / "fig4_vacf.png", viewer::style::series(w), 0.001);
  // The Garzo-Dufty curve.
  expect_curve(d / "fig5_temperature_ratio.png", viewer::style::series(1), 0.001);
  // e = 0.9, species A and B: two panels, one above the other in a single
  // column (the default width).
  const viewer::Image vacf = viewer::read_png(d / "fig4_vacf.png");
  EXPECT_LT(vacf.width, vacf.height);
  // The PNG says its print resolution (pHYs, pixels per metre), so that LaTeX
  // places it at its size: 100 dpi is 3937 per metre.
  const std::string png = test::read_text(d / "fig1_energy_semilog.png");
  const std::size_t phys = png.find("pHYs");
  ASSERT_NE(phys, std::string::npos);
  const auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(png[at + k]);
    return v;
  };
  EXPECT_EQ(phys, 8u + 25u + 4u);  // right after IHDR (signature, IHDR chunk, this chunk's length)
  EXPECT_EQ(be32(phys - 4), 9u);   // its length
  EXPECT_EQ(be32(phys + 4), 3937u);
  EXPECT_EQ(be32(phys + 8), 3937u);
  EXPECT_EQ(png[phys + 12], 1);  // the metre
  // Its CRC-32 (PNG specification, annex D) over the type and the data.
  std::uint32_t crc = 0xffffffffu;
  for (std::size_t k = phys; k < phys + 4 + 9; ++k) {
    crc ^= static_cast<unsigned char>(png[k]);
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  EXPECT_EQ(be32(phys + 13), crc ^ 0xffffffffu);
}

// A run file written mid-run (completed = 0, as the viewer's Write HDF5 makes
// one) is drawn with a note saying so; a file given twice is refused (it
// would make two identical curves under two legend entries).
TEST(FiguresCommand, AnUnfinishedRunIsNotedAndAFileGivenTwiceIsRefused) {
  const fs::path unfinished = work() / "unfinished.h5";
  fs::copy_file(tiny_run(0.9), unfinished, fs::copy_options::overwrite_existing);
  {
    const hid_t file = H5Fopen(unfinished.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t group = H5Gopen2(file, "/granmix", H5P_DEFAULT);
    const hid_t attr = H5Aopen(group, "completed", H5P_DEFAULT);
    const std::int32_t zero = 0;
    EXPECT_GE(H5Awrite(attr, H5T_NATIVE_INT32, &zero), 0);
    H5Aclose(attr);
    H5Gclose(group);
    H5Fclose(file);
  }
  Result r = granmix("figures '" + unfinished.string() + "' --out fig_unfinished --format png");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find(unfinished.string() + " is not a finished run (completed = 0)"), std::string::npos)
      << r.output;
  r = granmix("figures '" + tiny_run(0.9).string() + "' '" + tiny_run(0.9).string() + "' --out fig_twice -q");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("is given twice"), std::string::npos) << r.output;
}

TEST(FiguresCommand, FromSeveralRunsOneCurvePerRestitution) {
  const fs::path a = tiny_run(0.8), b = tiny_run(0.9);
  const Result r = granmix("figures '" + b.string() + "' '" + a.string() + "' --out figs2 --dpi 100 --format png,svg");
  ASSERT_EQ(r.status, 0) << r.output;
  const fs::path d = work() / "figs2";
  EXPECT_TRUE(fs::exists(d / "fig3_vacf.png"));  // e = 0.8
  EXPECT_TRUE(fs::exists(d / "fig4_vacf.png"));  // e = 0.9
  EXPECT_FALSE(fs::exists(d / "fig1_energy_semilog.pdf"));
  // Sorted by e: 0.8 first (blue), 0.9 second (vermilion).
  expect_curve(d / "fig1_energy_semilog.png", viewer::style::series(0), 0.002);
  expect_curve(d / "fig1_energy_semilog.png", viewer::style::series(1), 0.002);
  const std::string svg = test::read_text(d / "fig1_energy_semilog.svg");
  EXPECT_NE(svg.find("e = 0.80"), std::string::npos);
  EXPECT_NE(svg.find("e = 0.90"), std::string::npos);
}

TEST(FiguresCommand, FromAnEnsembleWithErrorBands) {
  // Two points (e = 0.8, 0.9) of two replicas each, aggregated as a campaign does.
  std::vector<io::EnsemblePoint> points;
  for (double e : {0.8, 0.9}) points.push_back(ensemble_point({tiny_run(e, 1), tiny_run(e, 2)}, e));
  const io::EnsembleOutput ens = ensemble_of(std::move(points));
  io::write_ensemble(work() / "ensemble.h5", ens);
  const Result r = granmix("figures ensemble.h5 --out figs3 --dpi 100 --format png,pdf");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("standard error"), std::string::npos) << r.output;
  // fig5(b)'s bar is at least the mean of the replicas' standard errors over
  // the late window and, here, no more than their largest (their sum would be
  // 100 times too large). The points are printed in order of e, as in `ens`.
  const std::regex quoted("fig5\\(b\\) +T_A/T_B at [^:]+: ([0-9.e+-]+) \\+- ([0-9.e+-]+)");
  std::vector<double> bars;
  for (std::sregex_iterator m(r.output.begin(), r.output.end(), quoted), end; m != end; ++m)
    bars.push_back(std::stod((*m)[2]));
  ASSERT_EQ(bars.size(), ens.points.size()) << r.output;
  for (std::size_t i = 0; i < ens.points.size(); ++i) {
    const auto& obs = ens.points[i].observables;
    const auto ratio =
        std::find_if(obs.begin(), obs.end(), [](const auto& o) { return o.first == "temperature_ratio"; });
    ASSERT_NE(ratio, obs.end());
    const io::EnsembleSeries& series = ratio->second;
    double sum = 0.0, largest = 0.0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < series.time.size(); ++k) {
      if (series.time[k] < 0.5 * series.time.back()) continue;
      sum += series.error_at(k);
      largest = std::max(largest, series.error_at(k));
      ++n;
    }
    ASSERT_GT(n, 1u);
    EXPECT_GE(bars[i], 0.999 * sum / static_cast<double>(n)) << r.output;
    EXPECT_LE(bars[i], largest) << r.output;
  }
  const fs::path d = work() / "figs3";
  for (const char* stem : {"fig1_energy_semilog", "fig3_vacf", "fig4_vacf", "fig5_temperature_ratio",
                           "fig6_height_profiles"}) {
    EXPECT_TRUE(fs::exists(d / (std::string(stem) + ".png"))) << stem;
    EXPECT_TRUE(test::looks_like_pdf(d / (std::string(stem) + ".pdf"))) << stem;
  }
  // The bands: light tints of the series colours around the means.
  const viewer::Image img = viewer::read_png(d / "fig1_energy_semilog.png");
  const auto tint = [](std::array<unsigned char, 3> c) {
    std::array<unsigned char, 3> t{};
    for (int k = 0; k < 3; ++k) t[k] = static_cast<unsigned char>(255 - (255 - c[k]) * 60 / 255);
    return t;
  };
  EXPECT_GT(test::count_pixels(img, test::near_color(tint(viewer::style::series(0)), 12)), 200u);
}

// Garzo-Dufty's HCS ratio here is that of a binary mixture: with a third
// species fig5 draws no theory curve (it drew the first two species' mixture
// as if it were this one) and says why.
TEST(FiguresCommand, AThreeSpeciesRunGetsNoBinaryTheoryCurve) {
  std::string config = tiny_config(0.9);
  config.replace(config.find("fraction = 0.5"), 14, "fraction = 0.4");
  config.replace(config.find("fraction = 0.5"), 14, "fraction = 0.4");
  config.insert(config.find("[collisions]"), "[[species]]\nname = \"C\"\nmass = 0.5\ndiameter = 1.0\nfraction = 0.2\n");
  const fs::path toml = work() / "three_species.toml", h5 = work() / "three_species.h5";
  std::ofstream(toml) << config;
  ASSERT_EQ(granmix("run '" + toml.string() + "' -o '" + h5.string() + "' --quiet").status, 0);
  const Result r = granmix("figures '" + h5.string() + "' --out figs_three --dpi 100 --format png");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("fig5: no Garzo-Dufty curve (the theory is for two species; e = 0.90 has 3)"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("fig5(b)     T_A/T_B at e = 0.90: "), std::string::npos) << r.output;
  EXPECT_EQ(test::count_pixels(viewer::read_png(work() / "figs_three" / "fig5_temperature_ratio.png"),
                               test::near_color(viewer::style::series(1), 12)),
            0u);
}

TEST(FiguresCommand, BadInput) {
  EXPECT_EQ(granmix("figures missing.h5 --out f").status, 2);
  EXPECT_EQ(granmix("figures '" + tiny_run(0.9).string() + "' --out f --format gif").status, 2);
  for (const char* width : {"3furlongs", "50pt", "40in", "wide"}) {
    const Result r = granmix("figures '" + tiny_run(0.9).string() + "' --out f_width --width " + width);
    EXPECT_EQ(r.status, 2) << width;
    EXPECT_NE(r.output.find("--width must be single, double or a length"), std::string::npos) << r.output;
  }
  EXPECT_FALSE(fs::exists(work() / "f_width"));
}

// The rows of a figure's CSV table (header first), split at commas outside quotes.
std::vector<std::vector<std::string>> read_csv(const fs::path& file) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> row(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (c == '"' && quoted && i + 1 < line.size() && line[i + 1] == '"') {
        row.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = !quoted;
      } else if (c == ',' && !quoted) {
        row.emplace_back();
      } else {
        row.back() += c;
      }
    }
    rows.push_back(row);
  }
  return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  EXPECT_NE(it, header.end()) << name;
  return static_cast<std::size_t>(it - header.begin());
}

// --width sets the printed width (a single column by default, the page with
// double), and every figure gets a CSV table of its numbers, with units.
TEST(FiguresCommand, JournalWidthsAndATableBesideEachFigure) {
  const fs::path run = tiny_run(0.9);
  Result r = granmix("figures '" + run.string() + "' --out figs_cm --dpi 100 --format png --width 8.6cm");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(viewer::read_png(work() / "figs_cm" / "fig1_energy_semilog.png").width, 339);  // 8.6 cm at 100 dpi
  r = granmix("figures '" + run.string() + "' --out figs_double --dpi 100 --format png --width double");
  ASSERT_EQ(r.status, 0) << r.output;
  const viewer::Image vacf = viewer::read_png(work() / "figs_double" / "fig4_vacf.png");
  EXPECT_EQ(vacf.width, 708);  // 510 pt
  EXPECT_GT(vacf.width, vacf.height);  // the two panels side by side
  const fs::path d = work() / "figs_cm";
  for (const char* stem : {"fig1_energy_semilog", "fig2_energy_loglog", "fig4_vacf", "fig5_temperature_ratio",
                           "fig6_height_profiles"})
    EXPECT_TRUE(fs::exists(d / (std::string(stem) + ".csv"))) << stem;
  const auto fig5 = read_csv(d / "fig5_temperature_ratio.csv");
  ASSERT_GT(fig5.size(), 10u);
  const auto& header = fig5[0];
  EXPECT_EQ(header[0], "panel");
  EXPECT_EQ(header[1], "series");
  const std::size_t tau = column(header, "tau [sigma sqrt(m_A/T_0)]"), ratio = column(header, "T_A / T_B [1]"),
                    e = column(header, "e [1]");
  std::size_t in_time = 0, theory = 0, simulated = 0;
  for (std::size_t k = 1; k < fig5.size(); ++k) {
    const auto& row = fig5[k];
    ASSERT_EQ(row.size(), header.size());
    EXPECT_FALSE(row[ratio].empty());
    if (row[0] == "a") {
      ++in_time;
      EXPECT_FALSE(row[tau].empty());
      EXPECT_TRUE(row[e].empty());
    } else {
      EXPECT_FALSE(row[e].empty());
      theory += row[1] == "Garz\xc3\xb3-Dufty HCS (Enskog)";
      simulated += row[1].starts_with("simulation");
    }
  }
  EXPECT_EQ(in_time, 33u);  // tau = 0, 0.25, ..., 8
  EXPECT_EQ(theory, 81u);
  EXPECT_EQ(simulated, 1u);
}

// Inputs of different systems: one theory curve per system, each named; a
// run whose pairs differ is labelled by its matrix and drawn at e_AA with
// the theory's value for that matrix beside it; every figure notes the mix.
TEST(FiguresCommand, RunsOfDifferentSystemsAreNamedAndAMatrixIsLabelled) {
  std::string config = tiny_config(0.9);
  config.replace(config.find("mass = 0.1"), 10, "mass = 0.2");
  config.replace(config.find("restitution = 0.9"), 17, "restitution = [0.9, 0.8]");
  const fs::path toml = work() / "matrix.toml", h5 = work() / "matrix.h5";
  std::ofstream(toml) << config;
  ASSERT_EQ(granmix("run '" + toml.string() + "' -o '" + h5.string() + "' --quiet").status, 0);
  const Result r = granmix("figures '" + tiny_run(0.9).string() + "' '" + h5.string() +
                           "' --out figs_systems --dpi 100 --format png");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("note        the inputs simulate different systems (m_B = 0.1, 0.2)"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("T_A/T_B at e_AA = 0.9, e_AB = 0.85, e_BB = 0.8, m_B = 0.2: "), std::string::npos)
      << r.output;
  const auto fig5 = read_csv(work() / "figs_systems" / "fig5_temperature_ratio.csv");
  const std::size_t e = column(fig5[0], "e [1]"), ratio = column(fig5[0], "T_A / T_B [1]");
  std::set<std::string> series;
  double matrix_e = NAN, matrix_theory = NAN;
  for (std::size_t k = 1; k < fig5.size(); ++k) {
    if (fig5[k][0] != "b") continue;
    series.insert(fig5[k][1]);
    if (fig5[k][1] == "Garz\xc3\xb3-Dufty HCS for that matrix") {
      matrix_e = std::stod(fig5[k][e]);
      matrix_theory = std::stod(fig5[k][ratio]);
    }
  }
  EXPECT_EQ(series.count("Garz\xc3\xb3-Dufty HCS (Enskog), m_B = 0.1"), 1u);
  EXPECT_EQ(series.count("Garz\xc3\xb3-Dufty HCS (Enskog), m_B = 0.2"), 1u);
  EXPECT_EQ(series.count("e_AA = 0.9, e_AB = 0.85, e_BB = 0.8, m_B = 0.2, at e = e_AA"), 1u);
  EXPECT_EQ(series.count("simulation, tau > tau_end / 2, m_B = 0.1"), 1u);
  EXPECT_DOUBLE_EQ(matrix_e, 0.9);
  // Garzo & Dufty's ratio for e_AA = 0.9, e_BB = 0.8, e_AB = 0.85 at m_B = 0.2.
  const auto mix = theory::binary_mixture(0.02, 0.5, 1.0, 1.0, 1.0, 0.2, 0.9, 0.8, 0.85);
  EXPECT_NEAR(matrix_theory, theory::hcs_temperature_ratio(mix), 1e-8);
}

// With gravity the top bins can hold no particles (their T is NaN): the fit
// T_0 exp(-lambda z) is drawn over the heights of the data only, not on up
// to the lid (where it fell by decades and squashed the data into a corner).
TEST(FiguresCommand, AFitIsDrawnOverTheHeightsOfItsDataOnly) {
  const fs::path h5 = work() / "empty_top.h5";
  fs::copy_file(tiny_run(0.9), h5, fs::copy_options::overwrite_existing);
  {
    // The top four of the 12 bins emptied, as a settled gas leaves them.
    const hid_t file = H5Fopen(h5.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t set = H5Dopen2(file, "/analysis/profiles/temperature_total", H5P_DEFAULT);
    std::vector<double> t(12);
    ASSERT_GE(H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, t.data()), 0);
    for (std::size_t k = 8; k < 12; ++k) t[k] = NAN;
    ASSERT_GE(H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, t.data()), 0);
    H5Dclose(set);
    H5Fclose(file);
  }
  const Result r = granmix("figures '" + h5.string() + "' --out figs_empty_top --dpi 100 --format png");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto fig6 = read_csv(work() / "figs_empty_top" / "fig6_height_profiles.csv");
  const std::size_t z = column(fig6[0], "z [sigma]");
  double data_top = 0, fit_top = 0;
  std::size_t fit_rows = 0;
  for (std::size_t k = 1; k < fig6.size(); ++k) {
    if (fig6[k][0] != "a") continue;
    const double h = std::stod(fig6[k][z]);
    if (fig6[k][1] == "mixture") data_top = std::max(data_top, h);
    if (fig6[k][1].starts_with("fit T_0 exp")) {
      fit_top = std::max(fit_top, h);
      ++fit_rows;
    }
  }
  EXPECT_EQ(fit_rows, 8u);
  EXPECT_GT(data_top, 15.0);
  EXPECT_LT(data_top, 22.0);  // the eighth bin's centre, 7.5/12 of the box
  EXPECT_DOUBLE_EQ(fit_top, data_top);
}

// Under gravity fig7 draws each species' mean height above the plate with
// its spread, and their ratio, from the run's segregation series; a vibrated
// box without gravity and a periodic box get none (and a note).
TEST(FiguresCommand, ASegregationFigureForARunUnderGravityOnly) {
  std::string config = tiny_config(0.9);
  config.replace(config.find("[system]\n"), 9, "[system]\ngravity = 1.0\n");
  const fs::path toml = work() / "gravity.toml", h5 = work() / "gravity.h5";
  std::ofstream(toml) << config;
  ASSERT_EQ(granmix("run '" + toml.string() + "' -o '" + h5.string() + "' --quiet").status, 0);
  Result r = granmix("figures '" + h5.string() + "' --out figs_gravity --dpi 100");
  ASSERT_EQ(r.status, 0) << r.output;
  const fs::path d = work() / "figs_gravity";
  for (const char* ext : {".png", ".pdf", ".svg", ".csv"})
    ASSERT_TRUE(fs::exists(d / (std::string("fig7_segregation") + ext))) << ext;
  expect_vector_files(d, "fig7_segregation");
  expect_curve(d / "fig7_segregation.png", viewer::style::species(0), 0.001);
  expect_curve(d / "fig7_segregation.png", viewer::style::species(1), 0.001);
  expect_curve(d / "fig7_segregation.png", viewer::style::kBlack, 0.001);
  // The table holds the file's series at tau >= 0, the spread beside each mean.
  const io::Series mean = io::read_series(h5, "mean_height"), spread = io::read_series(h5, "height_spread"),
                   ratio = io::read_series(h5, "height_ratio");
  const auto fig7 = read_csv(d / "fig7_segregation.csv");
  const std::size_t tau = column(fig7[0], "tau [sigma sqrt(m_A/T_0)]"),
                    h = column(fig7[0], "h [sigma]"), hs = column(fig7[0], "h [sigma] spread"),
                    q = column(fig7[0], "h_A / h_B [1]");
  std::map<std::string, std::size_t> rows;
  for (std::size_t k = 1; k < fig7.size(); ++k) {
    const auto& row = fig7[k];
    ++rows[row[0] + " " + row[1]];
    if (row[1].starts_with("mean of ")) continue;  // (b)'s late-time mean, two points
    const double t = std::stod(row[tau]);
    const std::size_t i = static_cast<std::size_t>(
        std::find_if(mean.time.begin(), mean.time.end(), [&](double x) { return std::abs(x - t) < 1e-9; }) -
        mean.time.begin());
    ASSERT_LT(i, mean.time.size()) << t;
    if (row[0] == "a") {
      const std::size_t a = row[1] == "h_A" ? 0 : 1;
      EXPECT_NEAR(std::stod(row[h]), mean.at(i, a), 1e-8 * (1 + mean.at(i, a)));
      EXPECT_NEAR(std::stod(row[hs]), spread.at(i, a), 1e-8 * (1 + spread.at(i, a)));
    } else {
      EXPECT_NEAR(std::stod(row[q]), ratio.at(i), 1e-8);
      EXPECT_NEAR(ratio.at(i), mean.at(i, 0) / mean.at(i, 1), 1e-12);
    }
  }
  EXPECT_EQ(rows["a h_A"], 33u);  // tau = 0, 0.25, ..., 8
  EXPECT_EQ(rows["a h_B"], 33u);
  EXPECT_EQ(rows["b e = 0.90"], 33u);
  EXPECT_EQ(rows["b mean of e = 0.90 over tau > tau_end / 2"], 2u);
  EXPECT_NE(r.output.find("fig7(b)     h_A/h_B at e = 0.90: "), std::string::npos) << r.output;

  r = granmix("figures '" + tiny_run(0.9).string() + "' --out figs_no_gravity --format png -q");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(fs::exists(work() / "figs_no_gravity" / "fig7_segregation.png"));
  const fs::path periodic = work() / "periodic_figs.h5";
  ASSERT_EQ(granmix("run '" + tiny_run(0.9).replace_extension(".toml").string() + "' -o '" + periodic.string() +
                    "' --quiet --set 'system.boundary=\"periodic\"'")
                .status,
            0);
  r = granmix("figures '" + periodic.string() + "' --out figs_periodic --format png");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(fs::exists(work() / "figs_periodic" / "fig7_segregation.png"));
  EXPECT_NE(r.output.find("fig7_segregation: no run under gravity with the species' heights; not written"),
            std::string::npos)
      << r.output;
}

// An ensemble of runs under gravity: fig7's ratio carries the replicas'
// standard error (its table's stderr column), the heights their mean spread.
TEST(FiguresCommand, AnEnsembleUnderGravityGetsTheSegregationWithItsStandardErrors) {
  std::vector<fs::path> files;
  for (int seed : {1, 2}) {
    std::string config = tiny_config(0.9, seed);
    config.replace(config.find("[system]\n"), 9, "[system]\ngravity = 1.0\n");
    const fs::path toml = work() / ("gravity_s" + std::to_string(seed) + ".toml");
    files.push_back(work() / ("gravity_s" + std::to_string(seed) + ".h5"));
    std::ofstream(toml) << config;
    ASSERT_EQ(granmix("run '" + toml.string() + "' -o '" + files.back().string() + "' --quiet").status, 0);
  }
  io::write_ensemble(work() / "gravity_ensemble.h5", ensemble_of({ensemble_point(files, 0.9)}));
  const Result r = granmix("figures gravity_ensemble.h5 --out figs_gravity_ensemble --format png");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto fig7 = read_csv(work() / "figs_gravity_ensemble" / "fig7_segregation.csv");
  const std::size_t tau = column(fig7[0], "tau [sigma sqrt(m_A/T_0)]"), q = column(fig7[0], "h_A / h_B [1]"),
                    qe = column(fig7[0], "h_A / h_B [1] stderr"), hs = column(fig7[0], "h [sigma] spread");
  const io::Series r1 = io::read_series(files[0], "height_ratio"), r2 = io::read_series(files[1], "height_ratio");
  const io::Series s1 = io::read_series(files[0], "height_spread"), s2 = io::read_series(files[1], "height_spread");
  std::size_t checked = 0;
  for (std::size_t k = 1; k < fig7.size(); ++k) {
    const auto& row = fig7[k];
    const double t = std::stod(row[tau]);
    const std::size_t i = static_cast<std::size_t>(std::lround(t / 0.25)) + 4;  // samples from tau = -1
    ASSERT_LT(i, r1.time.size());
    if (row[0] == "b" && row[1] == "e = 0.90") {
      // the mean of two and its standard error, |x1 - x2| / 2
      EXPECT_NEAR(std::stod(row[q]), 0.5 * (r1.at(i) + r2.at(i)), 1e-8);
      EXPECT_NEAR(std::stod(row[qe]), 0.5 * std::abs(r1.at(i) - r2.at(i)), 1e-8);
      ++checked;
    } else if (row[0] == "a" && row[1] == "h_A") {
      EXPECT_NEAR(std::stod(row[hs]), 0.5 * (s1.at(i, 0) + s2.at(i, 0)), 1e-8);
    }
  }
  EXPECT_EQ(checked, 33u);
}

// Rough spheres: fig8 draws T_rot/T_tr in time and its late-time mean
// against e beside the Maxwellian HCS of Luding et al. (1998), whose closed
// form for one species is theory::rough_hcs_rotation_ratio; smooth spheres
// get no fig8.
TEST(FiguresCommand, ARotationFigureForRoughSpheresOnly) {
  const std::string config = R"([system]
particles = 500
number_density = 0.02
boundary = "periodic"
[[species]]
name = "A"
mass = 1.0
diameter = 1.0
fraction = 1.0
inertia = 0.4
[collisions]
restitution = 0.8
tangential_restitution = 1.0
[run]
seed = 3
relax_time = 2
time = 40
sample_interval = 0.5
[vacf]
waiting_times = []
)";
  const fs::path toml = work() / "rough.toml", h5 = work() / "rough.h5";
  std::ofstream(toml) << config;
  ASSERT_EQ(granmix("run '" + toml.string() + "' -o '" + h5.string() + "' --quiet").status, 0);
  Result r = granmix("figures '" + h5.string() + "' --out figs_rough --dpi 100");
  ASSERT_EQ(r.status, 0) << r.output;
  const fs::path d = work() / "figs_rough";
  for (const char* ext : {".png", ".pdf", ".svg", ".csv"})
    ASSERT_TRUE(fs::exists(d / (std::string("fig8_rotation") + ext))) << ext;
  expect_vector_files(d, "fig8_rotation");
  expect_curve(d / "fig8_rotation.png", viewer::style::kBlack, 0.001);
  expect_curve(d / "fig8_rotation.png", viewer::style::series(0), 0.001);
  const io::Series ratio = io::read_series(h5, "rotational_temperature_ratio");
  const auto fig8 = read_csv(d / "fig8_rotation.csv");
  const std::size_t tau = column(fig8[0], "tau [sigma sqrt(m_A/T_0)]"), e = column(fig8[0], "e [1]"),
                    y = column(fig8[0], "T_rot / T_tr [1]");
  std::size_t in_time = 0, theory = 0, simulated = 0;
  double late_sum = 0.0;
  std::size_t late_count = 0;
  for (std::size_t k = 0; k < ratio.time.size(); ++k)
    if (ratio.time[k] >= 20.0) late_sum += ratio.at(k), ++late_count;
  for (std::size_t k = 1; k < fig8.size(); ++k) {
    const auto& row = fig8[k];
    if (row[0] == "a") {
      ++in_time;
      const double t = std::stod(row[tau]);
      const std::size_t i = static_cast<std::size_t>(std::lround(t / 0.5)) + 4;  // samples from tau = -2
      ASSERT_LT(i, ratio.time.size());
      EXPECT_NEAR(ratio.time[i], t, 1e-9);
      EXPECT_NEAR(std::stod(row[y]), ratio.at(i), 1e-8 * ratio.at(i));
    } else if (row[1] == "Maxwellian HCS (Luding et al.), beta = 1") {
      ++theory;
      EXPECT_NEAR(std::stod(row[y]), theory::rough_hcs_rotation_ratio(std::stod(row[e]), 1.0, 0.4), 1e-8);
    } else if (row[1] == "simulation, tau > tau_end / 2, beta = 1") {
      ++simulated;
      EXPECT_DOUBLE_EQ(std::stod(row[e]), 0.8);
      EXPECT_NEAR(std::stod(row[y]), late_sum / static_cast<double>(late_count), 1e-8);
    }
  }
  EXPECT_EQ(in_time, 81u);  // tau = 0, 0.5, ..., 40
  EXPECT_EQ(theory, 81u);
  EXPECT_EQ(simulated, 1u);
  // Beside the same gas of smooth spheres, the labels name each one's beta.
  const fs::path smooth = work() / "smooth.h5";
  ASSERT_EQ(granmix("run '" + toml.string() + "' -o '" + smooth.string() +
                    "' --quiet --set collisions.tangential_restitution=-1")
                .status,
            0);
  r = granmix("figures '" + h5.string() + "' '" + smooth.string() + "' --out figs_rough_smooth --format png");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("the inputs simulate different systems (beta = -1, 1)"), std::string::npos) << r.output;
  // A smooth run: no fig8, and a note.
  r = granmix("figures '" + tiny_run(0.9).string() + "' --out figs_smooth --format png");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(fs::exists(work() / "figs_smooth" / "fig8_rotation.png"));
  EXPECT_NE(r.output.find("fig8_rotation: no run of rough spheres; not written"), std::string::npos) << r.output;
}

// fig9 draws each species' velocity-component density over the last tenth of
// the run (from the run's velocity_distribution) against the Maxwellian on a
// log scale, and a2(tau) from sonine_a2; the theory line only where kinetic
// theory gives one (an elastic periodic gas: 0), not for a vibrated box.
TEST(FiguresCommand, AVelocityDistributionFigureAgainstTheMaxwellian) {
  namespace vb = velocity_bins;
  const fs::path run = tiny_run(0.9);
  Result r = granmix("figures '" + run.string() + "' --out figs_distribution --dpi 100");
  ASSERT_EQ(r.status, 0) << r.output;
  const fs::path d = work() / "figs_distribution";
  const std::string stem = "fig9_velocity_distribution";
  for (const char* ext : {".png", ".pdf", ".svg", ".csv"}) ASSERT_TRUE(fs::exists(d / (stem + ext))) << ext;
  expect_vector_files(d, stem);
  expect_curve(d / (stem + ".png"), viewer::style::species(0), 0.001);
  expect_curve(d / (stem + ".png"), viewer::style::species(1), 0.001);
  expect_curve(d / (stem + ".png"), viewer::style::kBlack, 0.0005);  // the Maxwellian, dashed
  const io::Series f = io::read_series(run, "velocity_distribution"), a2 = io::read_series(run, "sonine_a2");
  const auto table = read_csv(d / (stem + ".csv"));
  const std::size_t cx = column(table[0], "c_x [1]"), fx = column(table[0], "f(c_x) [1]"),
                    tau = column(table[0], "tau [sigma sqrt(m_A/T_0)]"), sa2 = column(table[0], "a_2 [1]");
  // the last tenth of tau in [0, 8]: the samples at 7.25, 7.5, 7.75 and 8
  const std::size_t n = f.time.size(), k0 = n - 4;
  ASSERT_NEAR(f.time[k0], 7.25, 1e-12);
  std::map<std::string, std::size_t> rows;
  for (std::size_t k = 1; k < table.size(); ++k) {
    const auto& row = table[k];
    ++rows[row[0] + " " + row[1]];
    const std::size_t a = row[1].starts_with("species A") ? 0 : 1;
    if (row[0] == "a" && row[1] == "Maxwellian") {
      const double c = std::stod(row[cx]);
      EXPECT_NEAR(std::stod(row[fx]), std::exp(-c * c) / std::sqrt(M_PI), 1e-9);
    } else if (row[0] == "a") {
      const double c = std::stod(row[cx]);
      const auto b = static_cast<std::size_t>(std::lround((c + vb::kComponentMax) / vb::kWidth - 0.5));
      double mean = 0;
      for (std::size_t j = k0; j < n; ++j) mean += f.at(j, a * vb::kComponentBins + b) / 4.0;
      EXPECT_GT(mean, 0.0);  // empty bins are left out of a log scale
      EXPECT_NEAR(std::stod(row[fx]), mean, 1e-8 * mean) << row[1] << " c = " << c;
    } else {
      const double t = std::stod(row[tau]);
      const std::size_t i = static_cast<std::size_t>(
          std::find_if(a2.time.begin(), a2.time.end(), [&](double x) { return std::abs(x - t) < 1e-9; }) -
          a2.time.begin());
      ASSERT_LT(i, a2.time.size()) << t;
      EXPECT_NEAR(std::stod(row[sa2]), a2.at(i, a), 1e-9) << row[1];
    }
  }
  EXPECT_GT(rows["a Maxwellian"], 50u);  // down to a third of the smallest density measured
  EXPECT_LT(rows["a Maxwellian"], 201u);
  EXPECT_GT(rows["a species A (m = 1)"], 20u);  // the bins the last tenth reached
  EXPECT_EQ(rows["b species A (m = 1)"], 33u);  // tau = 0, 0.25, ..., 8
  EXPECT_EQ(rows["b species B (m = 0.1)"], 33u);
  EXPECT_EQ(rows.size(), 5u) << "no theory line for a vibrated box";
  // An elastic periodic gas: the Maxwellian's a2 = 0 as the theory line.
  const fs::path elastic = work() / "elastic_periodic.h5";
  ASSERT_EQ(granmix("run '" + tiny_run(0.9).replace_extension(".toml").string() + "' -o '" + elastic.string() +
                    "' --quiet --set 'system.boundary=\"periodic\"' --set collisions.restitution=1.0")
                .status,
            0);
  r = granmix("figures '" + elastic.string() + "' --out figs_distribution_elastic --format png -q");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto elastic_table = read_csv(work() / "figs_distribution_elastic" / (stem + ".csv"));
  std::size_t theory_rows = 0;
  for (const auto& row : elastic_table)
    if (row[0] == "b" && row[1].starts_with("theory of ")) {
      ++theory_rows;
      EXPECT_EQ(std::stod(row[column(elastic_table[0], "a_2 [1]")]), 0.0);
    }
  EXPECT_EQ(theory_rows, 2u);
}

// A campaign's directory given instead of its ensemble.h5: the message says
// it is a directory and names the file (not "no such file").
TEST(FiguresCommand, ACampaignDirectoryIsNamedAsOneWithItsEnsembleFile) {
  const fs::path dir = work() / "a-campaign";
  fs::create_directories(dir);
  fs::copy_file(tiny_run(0.9), dir / "ensemble.h5", fs::copy_options::overwrite_existing);
  const Result r = granmix("figures a-campaign --out f");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("it is a directory"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("a-campaign/ensemble.h5"), std::string::npos) << r.output;
}

// ---- export -------------------------------------------------------------------------

TEST(ExportCommand, VtpFilesAndTimeSeriesForParaView) {
  const fs::path run = tiny_run(0.9);
  const Result r = granmix("export '" + run.string() + "' --format vtp --out vtp --every 4");
  ASSERT_EQ(r.status, 0) << r.output;
  const fs::path d = work() / "vtp";
  const std::string stem = run.stem().string();
  // Snapshots 0, 4, ..., 32, and the walls of each in their own folder.
  ASSERT_EQ(count_files(d, ".vtp"), 9u);
  ASSERT_EQ(count_files(d / "walls", ".vtp"), 9u);
  const io::RunOutput out = io::read_run(run);
  for (std::size_t k : {0u, 4u, 32u}) {
    char name[64];
    std::snprintf(name, sizeof name, "_%05zu.vtp", k);
    vtkNew<vtkXMLPolyDataReader> reader;
    reader->SetFileName((d / (stem + name)).c_str());
    reader->Update();
    vtkPolyData* pd = reader->GetOutput();
    ASSERT_EQ(pd->GetNumberOfPoints(), 600);
    EXPECT_EQ(pd->GetNumberOfVerts(), 600);
    vtkPointData* pt = pd->GetPointData();
    for (const char* a : {"id", "species", "mass", "diameter", "radius", "velocity"}) ASSERT_NE(pt->GetArray(a), nullptr) << a;
    EXPECT_EQ(pt->GetArray("angular_velocity"), nullptr);  // smooth spheres do not spin
    EXPECT_EQ(pt->GetArray("velocity")->GetNumberOfComponents(), 3);
    const Snapshot& s = out.snapshots[k];
    double p[3];
    pd->GetPoint(17, p);
    EXPECT_DOUBLE_EQ(p[0], s.position[3 * 17]);
    EXPECT_DOUBLE_EQ(p[2], s.position[3 * 17 + 2]);
    EXPECT_DOUBLE_EQ(pt->GetArray("velocity")->GetComponent(17, 1), s.velocity[3 * 17 + 1]);
    EXPECT_EQ(pt->GetArray("species")->GetTuple1(17), s.species[17]);
    EXPECT_EQ(pt->GetArray("mass")->GetTuple1(17), s.species[17] == 0 ? 1.0 : 0.1);
    EXPECT_EQ(pt->GetArray("diameter")->GetTuple1(17), 1.0);
    // Each point's id is its particle's /particles/all/id (the index), the same in every frame.
    ASSERT_EQ(pt->GetArray("id")->GetDataType(), VTK_TYPE_INT64);
    for (vtkIdType i : {0, 17, 599}) EXPECT_EQ(pt->GetArray("id")->GetTuple1(i), static_cast<double>(i));
    ASSERT_NE(pd->GetFieldData()->GetArray("TimeValue"), nullptr);
    EXPECT_DOUBLE_EQ(pd->GetFieldData()->GetArray("TimeValue")->GetTuple1(0), s.tau);
    // The names of the species indices.
    auto* names = vtkStringArray::SafeDownCast(pd->GetFieldData()->GetAbstractArray("species_names"));
    ASSERT_NE(names, nullptr);
    ASSERT_EQ(names->GetNumberOfValues(), 2);
    EXPECT_EQ(names->GetValue(0), "A");
    EXPECT_EQ(names->GetValue(1), "B");
  }
  // The .pvd: one DataSet per file, with its time; the same for the walls.
  for (const fs::path& folder : {d, d / "walls"}) {
    vtkNew<vtkXMLDataParser> parser;
    parser->SetFileName((folder / (stem + ".pvd")).c_str());
    ASSERT_EQ(parser->Parse(), 1) << folder;
    vtkXMLDataElement* collection = parser->GetRootElement()->GetNestedElement(0);
    ASSERT_STREQ(collection->GetName(), "Collection");
    ASSERT_EQ(collection->GetNumberOfNestedElements(), 9);
    EXPECT_STREQ(collection->GetNestedElement(1)->GetAttribute("timestep"), "1");
    EXPECT_TRUE(fs::exists(folder / collection->GetNestedElement(8)->GetAttribute("file")));
  }
  // The walls of snapshot 4: the box's 12 edges and the plate as a quad at
  // its height then.
  vtkNew<vtkXMLPolyDataReader> walls;
  walls->SetFileName((d / "walls" / (stem + "_00004.vtp")).c_str());
  walls->Update();
  vtkPolyData* w = walls->GetOutput();
  EXPECT_EQ(w->GetNumberOfLines(), 12);
  ASSERT_EQ(w->GetNumberOfPolys(), 1);
  double bounds[6];
  w->GetBounds(bounds);
  EXPECT_DOUBLE_EQ(bounds[1], out.box[0]);
  EXPECT_DOUBLE_EQ(bounds[5], out.box[2]);
  const vtkIdType quad = w->GetNumberOfLines();  // cells: the lines first, then the quad
  vtkCell* plate = w->GetCell(quad);
  ASSERT_EQ(plate->GetNumberOfPoints(), 4);
  for (vtkIdType k = 0; k < 4; ++k) EXPECT_DOUBLE_EQ(w->GetPoint(plate->GetPointId(k))[2], out.snapshots[4].plate_height);
  EXPECT_EQ(w->GetCellData()->GetArray("part")->GetTuple1(quad), 1.0);
  EXPECT_EQ(w->GetCellData()->GetArray("part")->GetTuple1(0), 0.0);
}

TEST(ExportCommand, ExtendedXyzForOvito) {
  const fs::path run = tiny_run(0.9);
  const Result r = granmix("export '" + run.string() + "' --format xyz --out xyz --every 8");
  ASSERT_EQ(r.status, 0) << r.output;
  const fs::path file = work() / "xyz" / (run.stem().string() + ".xyz");
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  // 5 frames (tau = 0, 2, 4, 6, 8) of a count line, a header line and 600 particles.
  ASSERT_EQ(lines.size(), 5u * 602u);
  const double L = std::cbrt(600 / 0.02);
  const std::regex header(
      R"re(^Lattice="([0-9.e+]+) 0 0 0 ([0-9.e+]+) 0 0 0 ([0-9.e+]+)" Origin="0 0 0" )re"
      R"re(Properties=species:S:1:pos:R:3:velo:R:3:mass:R:1:radius:R:1:id:I:1 Time=([-0-9.e+]+) pbc="T T F" .*$)re");
  const std::regex particle(R"(^[AB]( \S+){8} (\d+)$)");
  for (std::size_t f = 0; f < 5; ++f) {
    EXPECT_EQ(lines[f * 602], "600");
    std::smatch m;
    ASSERT_TRUE(std::regex_match(lines[f * 602 + 1], m, header)) << lines[f * 602 + 1];
    EXPECT_NEAR(std::stod(m[1]), L, 1e-9 * L);
    EXPECT_NEAR(std::stod(m[4]), 2.0 * f, 1e-12);
    for (std::size_t i = 0; i < 600; ++i) {
      ASSERT_TRUE(std::regex_match(lines[f * 602 + 2 + i], m, particle)) << lines[f * 602 + 2 + i];
      EXPECT_EQ(std::stoul(m[2]), i);  // the particle's id, /particles/all/id, in every frame
    }
  }
  // Columns: name x y z vx vy vz m r id.
  double x, y, z, vx, vy, vz, m, rad;
  char name[8];
  ASSERT_EQ(std::sscanf(lines[2].c_str(), "%7s %lf %lf %lf %lf %lf %lf %lf %lf", name, &x, &y, &z, &vx, &vy, &vz, &m, &rad), 9);
  EXPECT_EQ(rad, 0.5);
  EXPECT_TRUE((std::string(name) == "A" && m == 1.0) || (std::string(name) == "B" && m == 0.1));
}

// Rough spheres: the VTP files carry `angular_velocity` and the XYZ lines
// three more columns, the run file's spins.
TEST(ExportCommand, AngularVelocitiesOfRoughSpheres) {
  const fs::path run = rough_run();
  Result r;
  const Snapshot s = io::read_run(run).snapshots[4];
  ASSERT_EQ(s.angular_velocity.size(), 3u * 600u);
  r = granmix("export '" + run.string() + "' --format vtp --out rough_vtp --every 4");
  ASSERT_EQ(r.status, 0) << r.output;
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName((work() / "rough_vtp" / "rough_00004.vtp").c_str());
  reader->Update();
  vtkDataArray* w = reader->GetOutput()->GetPointData()->GetArray("angular_velocity");
  ASSERT_NE(w, nullptr);
  ASSERT_EQ(w->GetNumberOfComponents(), 3);
  for (int d = 0; d < 3; ++d) EXPECT_DOUBLE_EQ(w->GetComponent(17, d), s.angular_velocity[3 * 17 + static_cast<std::size_t>(d)]);
  r = granmix("export '" + run.string() + "' --format xyz --out rough_xyz --every 4");
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(work() / "rough_xyz" / "rough.xyz");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_GT(lines.size(), 602u + 2u + 17u);
  EXPECT_NE(lines[603].find("Properties=species:S:1:pos:R:3:velo:R:3:mass:R:1:radius:R:1:angular_velocity:R:3:id:I:1 "),
            std::string::npos)
      << lines[603];
  double v[11];
  char name[8];
  unsigned id = 0;
  ASSERT_EQ(std::sscanf(lines[604 + 17].c_str(), "%7s %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %u", name, &v[0], &v[1],
                        &v[2], &v[3], &v[4], &v[5], &v[6], &v[7], &v[8], &v[9], &v[10], &id),
            13);
  EXPECT_EQ(id, 17u);
  for (std::size_t d = 0; d < 3; ++d)
    EXPECT_NEAR(v[8 + d], s.angular_velocity[3 * 17 + d], 1e-9 * std::abs(s.angular_velocity[3 * 17 + d]));
}

// The plate's height and velocity belong to a vibrated box's frames; a
// periodic box has no plate, and its frames carry no plate values.
TEST(ExportCommand, ExtendedXyzNamesThePlateOnlyInAVibratedBox) {
  const fs::path toml = work() / "periodic_xyz.toml", h5 = work() / "periodic_xyz.h5";
  std::ofstream(toml) << tiny_config(0.9, 1);
  Result r = granmix("run '" + toml.string() + "' -o '" + h5.string() + "' --quiet --set 'system.boundary=\"periodic\"'");
  ASSERT_EQ(r.status, 0) << r.output;
  r = granmix("export '" + h5.string() + "' --format xyz --out xyz_periodic --every 100 -q");
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream periodic(work() / "xyz_periodic" / "periodic_xyz.xyz");
  std::string count, header;
  std::getline(periodic, count);
  std::getline(periodic, header);
  EXPECT_NE(header.find("pbc=\"T T T\""), std::string::npos) << header;
  EXPECT_EQ(header.find("plate_"), std::string::npos) << header;
  r = granmix("export '" + tiny_run(0.9).string() + "' --format xyz --out xyz_vibrated --every 100 -q");
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream vibrated(work() / "xyz_vibrated" / (tiny_run(0.9).stem().string() + ".xyz"));
  std::getline(vibrated, count);
  std::getline(vibrated, header);
  EXPECT_NE(header.find("plate_height="), std::string::npos) << header;
}

// A species name may hold a space ("big grain"), which would split an XYZ
// line into one column too many for its header: it is written with '_', and
// with its index appended when that makes it another species' name.
TEST(ExportCommand, ExtendedXyzWritesASpeciesNameWithASpaceAsOneColumn) {
  for (const std::string other : {"B", "big_grain"}) {
    std::string config = tiny_config(0.9);
    config.replace(config.find("name = \"A\""), 10, "name = \"big grain\"");
    config.replace(config.find("name = \"B\""), 10, "name = \"" + other + "\"");
    const fs::path toml = work() / "spaced_name.toml", h5 = work() / "spaced_name.h5";
    std::ofstream(toml) << config;
    ASSERT_EQ(granmix("run '" + toml.string() + "' -o '" + h5.string() + "' --quiet").status, 0);
    const Result r = granmix("export '" + h5.string() + "' --format xyz --out xyz_spaced --every 100");
    ASSERT_EQ(r.status, 0) << r.output;
    const std::string token = other == "B" ? "big_grain" : "big_grain_0";
    EXPECT_NE(r.output.find("species 'big grain' is written as " + token + " "), std::string::npos) << r.output;
    std::ifstream in(work() / "xyz_spaced" / "spaced_name.xyz");
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    ASSERT_EQ(lines.size(), 602u);
    std::map<std::string, std::size_t> count;
    for (std::size_t i = 2; i < lines.size(); ++i) {
      ASSERT_TRUE(std::regex_match(lines[i], std::regex(R"(^\S+( \S+){9}$)"))) << lines[i];
      ++count[lines[i].substr(0, lines[i].find(' '))];
    }
    EXPECT_EQ(count[token], 300u) << other;
    EXPECT_EQ(count[other], 300u) << other;
  }
}

// ---- files of the layout before docs/file-format.md's (tests/data/layout1) -------

// render, export and figures read a run file and an ensemble written by the
// build before today's layout (per-frame species, a flat pair table, no
// units), and draw or export the same particles as read_run reads.
TEST(OlderLayout, RenderExportAndFiguresReadItsFiles) {
  const fs::path data = fs::path(GRANMIX_TEST_DATA_DIR) / "layout1";
  const fs::path run = data / "run.h5";
  Result r = granmix("render '" + run.string() + "' --out layout1_frames --size 320x240 -q");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(count_files(work() / "layout1_frames", ".png"), 5u);
  r = granmix("export '" + run.string() + "' --format xyz --out layout1_xyz -q");
  ASSERT_EQ(r.status, 0) << r.output;
  const io::RunOutput old = io::read_run(run);
  std::ifstream in(work() / "layout1_xyz" / "run.xyz");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 5u * 62u);
  const std::string first_species = old.snapshots[0].species[0] == 0 ? "big_grain" : "B";
  EXPECT_EQ(lines[2].substr(0, lines[2].find(' ')), first_species) << lines[2];
  r = granmix("export '" + run.string() + "' --format vtp --out layout1_vtp -q");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(count_files(work() / "layout1_vtp", ".vtp"), 5u);
  r = granmix("figures '" + run.string() + "' --out layout1_figs --format png --dpi 60");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(work() / "layout1_figs" / "fig1_energy_semilog.png"));
  EXPECT_FALSE(fs::exists(work() / "layout1_figs" / "fig9_velocity_distribution.png"));  // no distributions then
  EXPECT_NE(r.output.find("fig9_velocity_distribution: no input has the velocity distributions"), std::string::npos)
      << r.output;
  r = granmix("figures '" + (data / "campaign" / "ensemble.h5").string() + "' --out layout1_ensemble --format png --dpi 60");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(work() / "layout1_ensemble" / "fig5_temperature_ratio.png"));
}

// A LAMMPS text dump, as LAMMPS's `dump custom` with `dump_modify time yes`
// writes it (docs.lammps.org/dump.html): per frame ITEM: TIME, TIMESTEP (the
// file's step), NUMBER OF ATOMS, BOX BOUNDS with its flags and bounds, and
// ATOMS naming the columns; ids and types from 1; the values of the file.
TEST(ExportCommand, LammpsDumpInTheLayoutOfDumpCustom) {
  const fs::path run = tiny_run(0.9);
  const Result r = granmix("export '" + run.string() + "' --format lammps --out lammps --every 8");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("type 1 = species A"), std::string::npos) << r.output;
  const io::RunOutput file = io::read_run(run);
  std::ifstream in(work() / "lammps" / (run.stem().string() + ".lammpstrj"));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  const std::size_t N = 600, per_frame = 11 + N;
  ASSERT_EQ(lines.size(), 5 * per_frame);
  for (std::size_t f = 0; f < 5; ++f) {
    const std::string* l = &lines[f * per_frame];
    const Snapshot& s = file.snapshots[8 * f];
    EXPECT_EQ(l[0], "ITEM: TIME");
    EXPECT_DOUBLE_EQ(std::stod(l[1]), s.tau);
    EXPECT_EQ(l[2], "ITEM: TIMESTEP");
    EXPECT_EQ(l[3], std::to_string(s.events));
    EXPECT_GT(s.events, 0u);
    EXPECT_EQ(l[4], "ITEM: NUMBER OF ATOMS");
    EXPECT_EQ(l[5], "600");
    EXPECT_EQ(l[6], "ITEM: BOX BOUNDS pp pp ff");
    double lo = 1, hi = 0;
    ASSERT_EQ(std::sscanf(l[7].c_str(), "%lf %lf", &lo, &hi), 2) << l[7];
    EXPECT_EQ(lo, 0.0);
    EXPECT_DOUBLE_EQ(hi, file.box[0]);
    ASSERT_EQ(std::sscanf(l[9].c_str(), "%lf %lf", &lo, &hi), 2) << l[9];
    EXPECT_EQ(lo, std::min(0.0, s.plate_height));
    EXPECT_DOUBLE_EQ(hi, file.box[2]);
    EXPECT_EQ(l[10], "ITEM: ATOMS id type mass diameter x y z vx vy vz");
    for (std::size_t i = 0; i < N; i += 97) {
      unsigned long id = 0;
      int type = 0;
      double m, d, x, y, z, vx, vy, vz;
      ASSERT_EQ(std::sscanf(l[11 + i].c_str(), "%lu %d %lf %lf %lf %lf %lf %lf %lf %lf", &id, &type, &m, &d, &x, &y,
                            &z, &vx, &vy, &vz),
                10)
          << l[11 + i];
      EXPECT_EQ(id, i + 1);
      EXPECT_EQ(type, s.species[i] + 1);
      EXPECT_EQ(m, file.spec.system.species[s.species[i]].mass);
      EXPECT_EQ(d, file.spec.system.species[s.species[i]].diameter);
      EXPECT_NEAR(x, s.position[3 * i], 1e-8 * file.box[0]);
      EXPECT_NEAR(z, s.position[3 * i + 2], 1e-8 * file.box[2]);
      EXPECT_NEAR(vy, s.velocity[3 * i + 1], 1e-8 * (1 + std::abs(s.velocity[3 * i + 1])));
    }
  }
}

// A render whose --mp4 cannot be written, and an export of a file missing a
// dataset, fail by name and leave no output folder behind (not even nested
// ones they created); a folder that was there before is kept.
TEST(RenderCommand, FailedRenderAndExportLeaveNoFolderTheyCreated) {
  const std::string run = tiny_run(0.9).string();
  Result r = granmix("render '" + run + "' --out no_mp4/frames --size 64x64 --mp4 /nonexistent/x.mp4 -q");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("cannot write output '/nonexistent/x.mp4': directory '/nonexistent' does not exist"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(work() / "no_mp4")) << "the render left its folder";

  const fs::path no_velocity = work() / "no_velocity_export.h5";
  fs::copy_file(run, no_velocity, fs::copy_options::overwrite_existing);
  {
    const hid_t file = H5Fopen(no_velocity.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    EXPECT_GE(H5Ldelete(file, "/particles/all/velocity/value", H5P_DEFAULT), 0);
    H5Fclose(file);
  }
  for (const char* format : {"xyz", "vtp"}) {
    r = granmix("export '" + no_velocity.string() + "' --format " + format + " --out no_export/" + format + " -q");
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("no dataset /particles/all/velocity/value"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(work() / "no_export")) << format << ": the export left its folder";
  }
  fs::create_directories(work() / "kept");
  r = granmix("export '" + no_velocity.string() + "' --out kept -q");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(fs::is_directory(work() / "kept")) << "a folder that was there before is not removed";
}

TEST(ExportCommand, BadInput) {
  EXPECT_EQ(granmix("export '" + tiny_run(0.9).string() + "' --format csv --out e").status, 2);
  EXPECT_EQ(granmix("export missing.h5 --out e").status, 2);
  EXPECT_EQ(granmix("export '" + tiny_run(0.9).string() + "' --format xyz --out e --every -1").status, 2);
}

}  // namespace
}  // namespace granmix
