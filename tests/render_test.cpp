// viewer/ without a display: the OSMesa context and its GLX stand-ins, the
// offscreen render window, the particle scene, the plots and their vector
// export. Runs with DISPLAY unset.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <dlfcn.h>
#include <sys/resource.h>
#include <unistd.h>

#include <vtkActor.h>
#include <vtkAxis.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnsignedCharArray.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkGL2PSExporter.h>
#include <vtkContext2D.h>
#include <vtkContextActor.h>
#include <vtkContextItem.h>
#include <vtkContextScene.h>
#include <vtkChartXY.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPen.h>
#include <vtkOutputWindow.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <qpdf/Buffer.hh>
#include <qpdf/QPDF.hh>
#include <qpdf/QPDFObjectHandle.hh>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numbers>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <regex>
#include <string>
#include <vector>

#include "charts.hpp"
#include "gl2ps_page.hpp"
#include "offscreen_window.hpp"
#include "osmesa_context.hpp"
#include "pdf_compress.hpp"
#include "plot.hpp"
#include "render_support.hpp"
#include "rich_text.hpp"
#include "scene.hpp"
#include "series.hpp"
#include "sphere_mapper.hpp"
#include "style.hpp"
#include "viewer_io/png_file.hpp"

namespace granmix::viewer {
namespace {

namespace fs = std::filesystem;

// Every stream of a PDF decoded, sorted, as qpdf reads the file (a reader
// walking its cross-references), and how many are stored without a filter.
// No streams when qpdf cannot read the file without a warning.
struct PdfStreams {
  std::vector<std::string> decoded;
  std::size_t unfiltered = 0;
};
PdfStreams pdf_streams(const std::string& pdf) {
  PdfStreams out;
  try {
    QPDF reader;
    reader.setSuppressWarnings(true);
    reader.processMemoryFile("test.pdf", pdf.data(), pdf.size());
    for (QPDFObjectHandle& object : reader.getAllObjects()) {
      if (!object.isStream()) continue;
      const std::shared_ptr<Buffer> data = object.getStreamData(qpdf_dl_all);
      out.decoded.emplace_back(reinterpret_cast<const char*>(data->getBuffer()), data->getSize());
      out.unfiltered += object.getDict().hasKey("/Filter") ? 0 : 1;
    }
    if (reader.anyWarnings()) return {};
  } catch (const std::exception&) {
    return {};
  }
  std::sort(out.decoded.begin(), out.decoded.end());
  return out;
}

// What a reader reports as errors in a PDF's graphics states: each state a
// page selects (`/GSn gs`) that its resources do not define ("ExtGState
// 'GS70' is unknown"), and each opacity written as a bare `ca` or `CA`
// operator ("Unknown operator 'ca'"). A journal's preflight rejects both.
std::vector<std::string> graphics_state_errors(const std::string& pdf) {
  std::vector<std::string> errors;
  QPDF reader;
  reader.setSuppressWarnings(true);
  reader.processMemoryFile("test.pdf", pdf.data(), pdf.size());
  const std::regex selected(R"(/(\w+)\s+gs\b)");
  const std::regex opacity(R"((^|\s)[0-9]*\.?[0-9]+\s+(ca|CA)(?=\s))");
  for (QPDFObjectHandle page : reader.getAllPages()) {
    QPDFObjectHandle states = page.getKey("/Resources").getKey("/ExtGState");
    std::string content;
    for (QPDFObjectHandle& stream : page.getPageContents()) {
      const std::shared_ptr<Buffer> data = stream.getStreamData(qpdf_dl_all);
      content.append(reinterpret_cast<const char*>(data->getBuffer()), data->getSize());
    }
    for (std::sregex_iterator m(content.begin(), content.end(), selected), end; m != end; ++m) {
      std::string name("/");
      name += (*m)[1].str();
      if (!states.isDictionary() || !states.hasKey(name)) errors.push_back(name + " undefined");
    }
    for (std::sregex_iterator m(content.begin(), content.end(), opacity), end; m != end; ++m)
      errors.push_back((*m)[2].str() + " operator");
  }
  return errors;
}

// A one-page PDF whose content stream is `content`, its cross-reference
// table at the right offsets (so qpdf reads it without repairing it).
std::string one_page_pdf(const std::string& content, const std::string& states) {
  std::vector<std::string> objects = {
      "<< /Type /Catalog /Pages 2 0 R >>",
      "<< /Type /Pages /Kids [3 0 R] /Count 1 >>",
      "<< /Type /Page /Parent 2 0 R /MediaBox [0 0 100 100] /Contents 4 0 R /Resources << /ExtGState << " +
          states + " >> >> >>",
      "<< /Length " + std::to_string(content.size()) + " >>\nstream\n" + content + "\nendstream",
      "<< /ca 0.5 >>"};
  std::string pdf = "%PDF-1.4\n";
  std::vector<std::size_t> offsets;
  for (std::size_t k = 0; k < objects.size(); ++k) {
    offsets.push_back(pdf.size());
    pdf += std::to_string(k + 1) + " 0 obj\n" + objects[k] + "\nendobj\n";
  }
  const std::size_t xref = pdf.size();
  pdf += "xref\n0 " + std::to_string(objects.size() + 1) + "\n0000000000 65535 f \n";
  for (std::size_t at : offsets) {
    std::string n = std::to_string(at);
    pdf += std::string(10 - n.size(), '0') + n + " 00000 n \n";
  }
  pdf += "trailer\n<< /Size " + std::to_string(objects.size() + 1) + " /Root 1 0 R >>\nstartxref\n" +
         std::to_string(xref) + "\n%%EOF\n";
  return pdf;
}

// Collects everything VTK reports (errors, warnings, text) instead of
// printing it.
class RecordingOutput : public vtkOutputWindow {
 public:
  static RecordingOutput* New() {
    auto* o = new RecordingOutput;
    o->InitializeObjectBase();
    return o;
  }
  void DisplayText(const char* t) override { messages.emplace_back(t ? t : ""); }
  void DisplayErrorText(const char* t) override { DisplayText(t); }
  void DisplayWarningText(const char* t) override { DisplayText(t); }
  void DisplayGenericWarningText(const char* t) override { DisplayText(t); }
  void DisplayDebugText(const char* t) override { DisplayText(t); }
  std::vector<std::string> messages;
};

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& m : v) s += m + "\n";
  return s;
}

fs::path work_root() { return fs::temp_directory_path() / ("granmix_render_test_" + std::to_string(getpid())); }

fs::path work_dir(const std::string& name) {
  const fs::path d = work_root() / name;
  fs::create_directories(d);
  return d;
}

// The work files stay for a look when a test failed, and go when all passed.
class RemoveWorkWhenPassed : public ::testing::Environment {
 public:
  void TearDown() override {
    if (::testing::UnitTest::GetInstance()->Passed()) {
      std::error_code ec;
      std::filesystem::remove_all(work_root(), ec);
    }
  }
};
[[maybe_unused]] ::testing::Environment* const kRemoveWork =
    ::testing::AddGlobalTestEnvironment(new RemoveWorkWhenPassed);

// A vibrated-box snapshot of N particles at random, a fraction `xa` of species 0.
Snapshot random_snapshot(std::size_t n, double xa, double L, double plate, unsigned seed = 3) {
  Snapshot s;
  s.box = {L, L, L};
  s.plate_height = plate;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.5, L - 0.5), g(-1.0, 1.0), f(0.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    s.position.insert(s.position.end(), {u(rng), u(rng), u(rng) + std::max(0.0, plate)});
    s.velocity.insert(s.velocity.end(), {g(rng), g(rng), g(rng)});
    s.species.push_back(f(rng) < xa ? 0 : 1);
  }
  return s;
}

SceneInfo binary_info() { return SceneInfo{{"A", "B"}, {1.0, 0.1}, {1.0, 1.0}}; }

// ---- The OSMesa context -----------------------------------------------------

TEST(OsmesaContext, GlxStandInsAreWhatGlewSees) {
  EXPECT_EQ(std::getenv("DISPLAY"), nullptr);
  ASSERT_TRUE(glx_shim_active());
  OsmesaContext ctx(64, 48);
  // GLEW resolves GL functions through the exported glXGetProcAddressARB.
  using Proc = void (*)();
  auto* get = reinterpret_cast<Proc (*)(const unsigned char*)>(dlsym(RTLD_DEFAULT, "glXGetProcAddressARB"));
  ASSERT_NE(get, nullptr);
  EXPECT_NE(get(reinterpret_cast<const unsigned char*>("glGenBuffers")), nullptr);
  EXPECT_NE(get(reinterpret_cast<const unsigned char*>("glXGetCurrentDisplay")), nullptr);
  EXPECT_EQ(get(reinterpret_cast<const unsigned char*>("glXCreateContext")), nullptr);
}

TEST(OsmesaContext, IsACoreProfileOfAtLeastOpenGL32) {
  OsmesaContext ctx(32, 32);
  const std::string version = ctx.version();
  int major = 0, minor = 0;
  ASSERT_EQ(std::sscanf(version.c_str(), "%d.%d", &major, &minor), 2) << version;
  EXPECT_GE(major * 10 + minor, 32) << version;
  EXPECT_NE(version.find("Core"), std::string::npos) << version;
  EXPECT_FALSE(ctx.renderer().empty());
  ctx.resize(100, 20);
  EXPECT_EQ(ctx.width(), 100);
  EXPECT_THROW(ctx.resize(0, 10), std::runtime_error);
}

// ---- The offscreen window -----------------------------------------------------

TEST(OffscreenWindow, VtkDrawsIntoItWithoutComplaint) {
  vtkNew<RecordingOutput> out;
  vtkOutputWindow::SetInstance(out);
  {
    OffscreenWindow window(200, 150);
    vtkNew<vtkRenderer> ren;
    ren->SetBackground(0.2, 0.4, 0.6);
    vtkNew<vtkSphereSource> sphere;
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputConnection(sphere->GetOutputPort());
    vtkNew<vtkActor> actor;
    actor->SetMapper(mapper);
    actor->GetProperty()->SetColor(1.0, 0.0, 0.0);
    actor->GetProperty()->SetAmbient(1.0);
    actor->GetProperty()->SetDiffuse(0.0);
    ren->AddActor(actor);
    window.window()->AddRenderer(ren);
    for (int i = 0; i < 3; ++i) window.render();  // GLEW must not fail on any frame
    const Image img = window.capture();
    ASSERT_EQ(img.width, 200);
    ASSERT_EQ(img.height, 150);
    const std::uint8_t* corner = img.at(2, 2);
    EXPECT_NEAR(corner[0], 51, 2);
    EXPECT_NEAR(corner[1], 102, 2);
    EXPECT_NEAR(corner[2], 153, 2);
    const std::uint8_t* centre = img.at(100, 75);
    EXPECT_GT(centre[0], 200);
    EXPECT_LT(centre[1], 40);
    window.set_size(320, 100);
    const Image wide = window.capture();
    EXPECT_EQ(wide.width, 320);
    EXPECT_EQ(wide.height, 100);
    EXPECT_NE(window.gl_info().find("OpenGL"), std::string::npos);
  }
  vtkOutputWindow::SetInstance(nullptr);
  EXPECT_TRUE(out->messages.empty()) << joined(out->messages);
}

TEST(OffscreenWindow, PngRoundTrip) {
  Image img;
  img.width = 7;
  img.height = 5;
  img.rgb.resize(7 * 5 * 3);
  for (std::size_t i = 0; i < img.rgb.size(); ++i) img.rgb[i] = static_cast<std::uint8_t>(i * 7);
  const fs::path f = work_dir("png") / "t.png";
  viewer_io::write_png(img, f);
  const Image back = read_png(f);
  EXPECT_EQ(back.width, 7);
  EXPECT_EQ(back.height, 5);
  EXPECT_EQ(back.rgb, img.rgb);
  EXPECT_THROW(read_png(work_dir("png") / "missing.png"), std::runtime_error);
  // Averaging 2 x 2 blocks (the figures' supersampling).
  Image big;
  big.width = 4;
  big.height = 2;
  big.rgb = {0, 0, 0, 255, 255, 255, 10, 10, 10, 10, 10, 10, 255, 255, 255, 0, 0, 0, 20, 20, 20, 20, 20, 20};
  const Image small = downsample(big, 2);
  ASSERT_EQ(small.width, 2);
  ASSERT_EQ(small.height, 1);
  EXPECT_EQ(small.rgb, (std::vector<std::uint8_t>{128, 128, 128, 15, 15, 15}));
}

Image noise_image(int width, int height, unsigned seed) {
  Image img;
  img.width = width;
  img.height = height;
  img.rgb.resize(static_cast<std::size_t>(width) * height * 3);
  std::mt19937 rng(seed);
  for (std::uint8_t& c : img.rgb) c = static_cast<std::uint8_t>(rng());
  return img;
}

TEST(Png, AWrittenImageLeavesNoOtherFileBesideIt) {
  const fs::path dir = work_dir("png_alone");
  viewer_io::write_png(noise_image(16, 8, 1), dir / "frame_00000.png");
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"frame_00000.png"});
}

TEST(Png, AMissingDirectoryIsNamedAndNotCreated) {
  const fs::path dir = work_dir("png_missing") / "no_such_dir";
  try {
    viewer_io::write_png(noise_image(4, 4, 2), dir / "shot.png");
    FAIL() << "wrote into a missing directory";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("directory '" + dir.string() + "' does not exist"));
  }
  EXPECT_FALSE(fs::exists(dir));
}

// A write that fails part way (here a file size limit, as a full disk would)
// leaves the earlier file under the name as it was: the new one was written
// under a temporary name. (VTK's PNG writer deletes what it wrote when it runs
// out of space, which, written in place, would have deleted the earlier frame.)
TEST(Png, AWriteThatFailsPartWayLeavesTheEarlierFileAsItWas) {
  const fs::path dir = work_dir("png_full");
  const fs::path file = dir / "frame_00000.png";
  const Image before = noise_image(8, 8, 3);
  viewer_io::write_png(before, file);
  const Image big = noise_image(200, 200, 4);  // noise: about 120 kB of PNG
  rlimit saved{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &saved), 0);
  auto* const old_handler = std::signal(SIGXFSZ, SIG_IGN);  // writes then fail with EFBIG
  rlimit small = saved;
  small.rlim_cur = 16 * 1024;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  bool threw = false;
  try {
    viewer_io::write_png(big, file);
  } catch (const std::runtime_error&) {
    threw = true;
  }
  setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_TRUE(threw);
  ASSERT_TRUE(fs::exists(file));
  EXPECT_EQ(read_png(file).rgb, before.rgb);
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1u) << "a temporary file was left";
}

TEST(Png, ANameEndingInPngInAnyCaseIsAPng) {
  EXPECT_TRUE(names_a_png("a/b.png"));
  EXPECT_TRUE(names_a_png("B.PNG"));
  EXPECT_FALSE(names_a_png("b.jpg"));
  EXPECT_FALSE(names_a_png("png"));
}

// ---- The scene ----------------------------------------------------------------

TEST(Scene, ShowsBothSpeciesInProportion) {
  OffscreenWindow window(480, 360);
  Scene scene;
  window.window()->AddRenderer(scene.renderer());
  scene.set_camera(CameraPreset::front);
  // A quarter of species A: about a third as many A pixels as B pixels.
  scene.update(random_snapshot(1500, 0.25, 30.0, 0.0), binary_info(), SceneOptions{});
  scene.set_caption("test");
  const Image img = window.capture();
  EXPECT_EQ(scene.drawn_particles(), 1500u);
  const double a = static_cast<double>(test::count_pixels(img, test::is_species_a, 0, 0.25, 1, 1));
  const double b = static_cast<double>(test::count_pixels(img, test::is_species_b, 0, 0.25, 1, 1));
  ASSERT_GT(b, 1000);
  EXPECT_GT(a / b, 0.2);
  EXPECT_LT(a / b, 0.5);
}

TEST(Scene, DrawsThePlateAtItsHeight) {
  OffscreenWindow window(400, 400);
  Scene scene;
  window.window()->AddRenderer(scene.renderer());
  scene.set_camera(CameraPreset::front);
  double rows[2];
  int k = 0;
  for (double plate : {2.0, -2.0}) {
    SceneInfo info = binary_info();
    info.plate_amplitude = 2.0;
    scene.update(random_snapshot(300, 0.5, 30.0, plate), info, SceneOptions{});
    const Image img = window.capture();
    rows[k++] = test::mean_row(img, test::is_plate, 0.3, 0.7);
  }
  ASSERT_GT(rows[0], 0);
  ASSERT_GT(rows[1], 0);
  // 4 sigma lower in a 30 sigma box drawn about 300 pixels high: ~40 pixels.
  EXPECT_GT(rows[1] - rows[0], 20.0);
}

TEST(Scene, HidesASpeciesAndCutsASlab) {
  OffscreenWindow window(320, 240);
  Scene scene;
  window.window()->AddRenderer(scene.renderer());
  SceneOptions o;
  o.species_visible = {false, true};
  scene.update(random_snapshot(1000, 0.5, 30.0, 0.0), binary_info(), o);
  Image img = window.capture();
  EXPECT_LT(test::count_pixels(img, test::is_species_a, 0, 0.25, 1, 1), 20u);
  EXPECT_GT(test::count_pixels(img, test::is_species_b, 0, 0.25, 1, 1), 500u);
  SceneOptions slab;
  slab.slab = true;
  slab.slab_axis = 1;
  slab.slab_center = 0.5;
  slab.slab_width = 0.2;
  scene.update(random_snapshot(1000, 0.5, 30.0, 0.0), binary_info(), slab);
  EXPECT_GT(scene.drawn_particles(), 100u);
  EXPECT_LT(scene.drawn_particles(), 320u);
}

TEST(Scene, ColoursBySpeedWithAFixedRange) {
  OffscreenWindow window(320, 240);
  Scene scene;
  window.window()->AddRenderer(scene.renderer());
  scene.set_camera(CameraPreset::reset);
  const Snapshot s = random_snapshot(2000, 0.5, 30.0, 0.0);
  const auto range = auto_color_range(s, binary_info(), ColorMode::speed);
  EXPECT_EQ(range[0], 0.0);
  EXPECT_GT(range[1], 0.5);
  EXPECT_LT(range[1], std::sqrt(3.0) + 1e-9);
  SceneOptions o;
  o.color = ColorMode::speed;
  o.color_min = range[0];
  o.color_max = range[1];
  scene.update(s, binary_info(), o);
  scene.orbit(30.0);
  const Image img = window.capture();
  // Viridis: dark purple for slow, yellow for fast particles (and the colour bar).
  EXPECT_GT(test::count_pixels(img, test::near_color({68, 1, 84}, 45)), 50u);
  EXPECT_GT(test::count_pixels(img, test::near_color({253, 231, 37}, 60)), 50u);
}

// Spin: |omega| on the colour map. Species A spins fast, B not at all: A's
// spheres are yellow, B's dark purple, whatever their speeds; a snapshot of
// smooth spheres (no angular velocities) is all 0.
TEST(Scene, ColoursBySpinOfRoughSpheres) {
  OffscreenWindow window(320, 240);
  Scene scene;
  window.window()->AddRenderer(scene.renderer());
  scene.set_camera(CameraPreset::reset);
  Snapshot s = random_snapshot(2000, 0.5, 30.0, 0.0);
  for (std::uint8_t a : s.species) s.angular_velocity.insert(s.angular_velocity.end(), {0.0, a == 0 ? 6.0 : 0.0, 0.0});
  EXPECT_EQ(auto_color_range(s, binary_info(), ColorMode::spin), (std::array<double, 2>{0.0, 6.0}));
  SceneOptions o;
  o.color = ColorMode::spin;
  scene.update(s, binary_info(), o);
  const Image img = window.capture();
  EXPECT_GT(test::count_pixels(img, test::near_color({68, 1, 84}, 45)), 200u);
  EXPECT_GT(test::count_pixels(img, test::near_color({253, 231, 37}, 60)), 200u);
  Snapshot smooth = s;
  smooth.angular_velocity.clear();
  EXPECT_EQ(auto_color_range(smooth, binary_info(), ColorMode::spin), (std::array<double, 2>{0.0, 1.0}));
}

// One list of colour modes for the panel and both command lines.
TEST(Scene, ColourModesByTheirCommandLineNames) {
  EXPECT_EQ(color_mode_list(), "species, speed, height, energy or spin");
  for (const ColorModeName& m : color_modes()) {
    EXPECT_EQ(color_mode_named(m.name), m.mode);
    EXPECT_STREQ(color_mode_name(m.mode), m.name);
  }
  EXPECT_EQ(color_mode_named("kinetic-energy"), ColorMode::kinetic_energy);
  EXPECT_EQ(color_mode_named("rainbow"), std::nullopt);
  EXPECT_TRUE(needs_rotation(ColorMode::spin));
  EXPECT_FALSE(needs_rotation(ColorMode::speed));
}

// The orbit is a turntable: the camera goes round the vertical axis through
// the box's centre at a fixed height, without rolling, and comes back after a
// full turn. (vtkCamera::Azimuth, used before, turned about the tilted
// view-up, so the three-quarter view tumbled and ended below the plate.)
TEST(Scene, OrbitTurnsAboutTheVerticalWithoutRolling) {
  OffscreenWindow window(320, 240);
  Scene scene;
  window.window()->AddRenderer(scene.renderer());
  scene.set_camera(CameraPreset::reset);
  scene.update(random_snapshot(500, 0.5, 30.0, 0.0), binary_info(), SceneOptions{});
  window.capture();  // the camera is fitted at the first render
  vtkCamera* cam = scene.renderer()->GetActiveCamera();
  std::array<double, 3> start{}, up{};
  cam->GetPosition(start.data());
  cam->GetViewUp(up.data());
  const double radius = std::hypot(start[0] - 15.0, start[1] - 15.0);
  ASSERT_GT(up[2], 0.5);
  for (int step = 0; step < 36; ++step) {
    scene.orbit(10.0);
    double p[3], u[3];
    cam->GetPosition(p);
    cam->GetViewUp(u);
    EXPECT_NEAR(p[2], start[2], 1e-9 * radius) << "step " << step;
    EXPECT_NEAR(std::hypot(p[0] - 15.0, p[1] - 15.0), radius, 1e-9 * radius) << "step " << step;
    EXPECT_NEAR(u[2], up[2], 1e-12) << "the view rolled at step " << step;
    if (step == 8) {
      // a quarter turn: (x, y) - centre rotated by +90 degrees
      EXPECT_NEAR(p[0] - 15.0, -(start[1] - 15.0), 1e-9 * radius);
      EXPECT_NEAR(p[1] - 15.0, start[0] - 15.0, 1e-9 * radius);
    }
  }
  double end[3];
  cam->GetPosition(end);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(end[k], start[k], 1e-9 * radius);
}

TEST(Scene, DrawsHalfAMillionParticles) {
  OffscreenWindow window(640, 360);
  Scene scene;
  window.window()->AddRenderer(scene.renderer());
  scene.set_camera(CameraPreset::front);
  const Snapshot s = random_snapshot(500000, 0.5, 290.0, 0.0);
  const auto t0 = std::chrono::steady_clock::now();
  scene.update(s, binary_info(), SceneOptions{});
  const Image img = window.capture();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(scene.drawn_particles(), 500000u);
  EXPECT_GT(test::count_pixels(img, test::is_species_a) + test::count_pixels(img, test::is_species_b), 20000u);
  EXPECT_LT(seconds, 60.0);
  std::printf("500000 particles, 640 x 360: %.2f s for the first frame\n", seconds);
}

// ---- Sphere impostors ----------------------------------------------------------

// Spheres of radius 0.5 at random in a cube of side L, coloured by position
// (so that a missing or misplaced disc shows), as SphereImpostorMapper reads them.
vtkSmartPointer<vtkPolyData> impostor_input(std::size_t n, double L, unsigned seed = 5) {
  auto data = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToFloat();
  vtkNew<vtkUnsignedCharArray> colors;
  colors->SetNumberOfComponents(3);
  vtkNew<vtkFloatArray> radius;
  radius->SetName("radius");
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, L);
  for (std::size_t i = 0; i < n; ++i) {
    const double p[3] = {u(rng), u(rng), u(rng)};
    points->InsertNextPoint(p);
    const unsigned char c[3] = {static_cast<unsigned char>(40 + 200 * p[0] / L),
                                static_cast<unsigned char>(40 + 200 * p[1] / L), 90};
    colors->InsertNextTypedTuple(c);
    radius->InsertNextValue(0.5f);
  }
  vtkNew<vtkCellArray> verts;  // VTK renders no polydata without cells
  for (vtkIdType i = 0; i < static_cast<vtkIdType>(n); ++i) verts->InsertNextCell(1, &i);
  data->SetPoints(points);
  data->SetVerts(verts);
  data->GetPointData()->SetScalars(colors);
  data->GetPointData()->AddArray(radius);
  return data;
}

struct ImpostorView {
  OffscreenWindow window;
  vtkNew<vtkRenderer> renderer;
  vtkNew<viewer::SphereImpostorMapper> mapper;
  vtkNew<vtkActor> actor;
  ImpostorView(int w, int h, vtkPolyData* input, int multisamples = 0) : window(w, h) {
    window.set_multisamples(multisamples);
    mapper->SetInputData(input);
    actor->SetMapper(mapper);
    renderer->AddActor(actor);
    renderer->SetBackground(1.0, 1.0, 1.0);
    window.window()->AddRenderer(renderer);
  }
  Image draw(std::optional<viewer::SphereImpostorMapper::Primitive> primitive) {
    mapper->force_primitive(primitive);
    return window.capture();
  }
};

// The fraction of pixels whose colours differ by more than `tol` in a channel.
double fraction_differing(const Image& a, const Image& b, int tol, int x0 = 0, int x1 = -1) {
  if (x1 < 0) x1 = a.width;
  std::size_t differ = 0, all = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = x0; x < x1; ++x, ++all)
      for (int c = 0; c < 3; ++c)
        if (std::abs(int(a.at(x, y)[c]) - int(b.at(x, y)[c])) > tol) {
          ++differ;
          break;
        }
  return static_cast<double>(differ) / static_cast<double>(all);
}

// A point sprite and a triangle put the same disc on the same pixels, shaded
// alike, in perspective and in parallel projection, and at the image's
// edges, where a sphere whose centre is outside the view is still partly
// drawn. (Into a multisampled framebuffer llvmpipe draws a point's samples
// about 0.4 pixel off the triangle's: the mapper draws triangles there.)
TEST(SphereImpostors, PointsAndTrianglesDrawTheSameDiscs) {
  using Primitive = viewer::SphereImpostorMapper::Primitive;
  const auto input = impostor_input(3000, 40.0);
  ImpostorView view(480, 360, input);
  for (const bool parallel : {false, true}) {
    vtkCamera* camera = view.renderer->GetActiveCamera();
    camera->SetParallelProjection(parallel);
    view.renderer->ResetCamera();
    camera->Azimuth(25.0);
    camera->Elevation(20.0);
    camera->Zoom(1.6);  // discs cut by every edge of the image
    view.renderer->ResetCameraClippingRange();
    const Image points = view.draw(Primitive::point);
    EXPECT_EQ(view.mapper->drawn_primitive(), Primitive::point);
    const Image triangles = view.draw(Primitive::triangle);
    EXPECT_EQ(view.mapper->drawn_primitive(), Primitive::triangle);
    const double drawn = 1.0 - static_cast<double>(test::count_pixels(points, test::is_white)) /
                                   (points.width * points.height);
    ASSERT_GT(drawn, 0.5) << "parallel " << parallel;
    EXPECT_LT(fraction_differing(points, triangles, 24), 0.01) << "parallel " << parallel;
    EXPECT_LT(fraction_differing(points, triangles, 24, 0, 6), 0.02) << "left edge, parallel " << parallel;
    EXPECT_LT(fraction_differing(points, triangles, 24, points.width - 6), 0.02)
        << "right edge, parallel " << parallel;
  }
}

// A disc wider than the largest point the implementation draws (255 pixels
// for llvmpipe) is drawn as a triangle, at its full size; a small one as a point.
TEST(SphereImpostors, ADiscTooLargeForAPointIsDrawnAsATriangle) {
  using Primitive = viewer::SphereImpostorMapper::Primitive;
  const auto input = impostor_input(1, 1.0);
  ImpostorView view(600, 600, input);
  vtkCamera* camera = view.renderer->GetActiveCamera();
  camera->SetParallelProjection(true);
  double centre[3];
  input->GetPoint(0, centre);
  camera->SetFocalPoint(centre);
  camera->SetPosition(centre[0], centre[1] - 10.0, centre[2]);
  camera->SetViewUp(0.0, 0.0, 1.0);
  view.renderer->ResetCameraClippingRange(-1.0, 2.0, -1.0, 2.0, -1.0, 2.0);  // the sphere, not only its centre
  for (const double parallel_scale : {5.0, 0.8}) {
    camera->SetParallelScale(parallel_scale);  // the image's half height in world units
    const Image img = view.draw(std::nullopt);
    const double expected = 600.0 / parallel_scale * 0.5;  // the disc's diameter in pixels
    EXPECT_EQ(view.mapper->drawn_primitive(), expected > 200.0 ? Primitive::triangle : Primitive::point);
    int width = 0;
    for (int x = 0; x < img.width; ++x) width += !test::is_white(img.at(x, img.height / 2));
    EXPECT_NEAR(width, expected, 3.0) << "parallel scale " << parallel_scale;
  }
}

// The mean brightness (0 to 1) of the drawn pixels next to a white one: the
// discs' rims.
double rim_brightness(const Image& img) {
  double sum = 0.0;
  std::size_t n = 0;
  for (int y = 1; y + 1 < img.height; ++y)
    for (int x = 1; x + 1 < img.width; ++x) {
      if (test::is_white(img.at(x, y))) continue;
      if (!test::is_white(img.at(x - 1, y)) && !test::is_white(img.at(x + 1, y)) && !test::is_white(img.at(x, y - 1)) &&
          !test::is_white(img.at(x, y + 1)))
        continue;
      const std::uint8_t* p = img.at(x, y);
      sum += (p[0] + p[1] + p[2]) / (3.0 * 255.0);
      ++n;
    }
  return n ? sum / static_cast<double>(n) : 0.0;
}

// With multisampling the discs' rims are antialiased: each rim pixel takes
// the share of its samples inside the disc, so the rim is a blend of disc and
// background, lighter than the shaded rim drawn without it; and the discs
// are triangles there.
TEST(SphereImpostors, MultisamplingSmoothsTheDiscsRims) {
  using Primitive = viewer::SphereImpostorMapper::Primitive;
  const auto input = impostor_input(60, 40.0);
  double rim[2];
  for (const int multisamples : {0, 4}) {
    ImpostorView view(400, 400, input, multisamples);
    view.renderer->GetActiveCamera()->SetParallelProjection(true);
    view.renderer->ResetCamera();
    const Image img = view.draw(std::nullopt);
    EXPECT_EQ(view.mapper->drawn_primitive(), multisamples ? Primitive::triangle : Primitive::point);
    rim[multisamples ? 1 : 0] = rim_brightness(img);
  }
  std::printf("rim brightness: %.3f without multisampling, %.3f with 4 samples\n", rim[0], rim[1]);
  EXPECT_GT(rim[1], rim[0] + 0.1);
}

// ---- Rich labels ----------------------------------------------------------------

TEST(RichText, SubscriptsSuperscriptsAndGreekWords) {
  using rich::parse;
  const auto t_a = parse("T_A");
  ASSERT_EQ(t_a.size(), 2u);
  EXPECT_EQ(t_a[0].text, "T");
  EXPECT_EQ(t_a[1].text, "A");
  EXPECT_LT(t_a[1].size, 1.0);
  EXPECT_LT(t_a[1].shift, 0.0);
  const auto e = parse("E_{AA}(0)");
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[1].text, "AA");
  EXPECT_EQ(e[2].text, "(0)");
  EXPECT_DOUBLE_EQ(e[2].shift, 0.0);
  const auto s3 = parse("n sigma^3");
  ASSERT_EQ(s3.size(), 2u);
  EXPECT_GT(s3[1].shift, 0.0);
  EXPECT_EQ(s3[1].text, "3");
  if (style::have_unicode_font()) {
    EXPECT_EQ(parse("tau_w")[0].text, "\xcf\x84");
    EXPECT_EQ(parse("E(tau)")[0].text, "E(\xcf\x84)");
    EXPECT_EQ(parse("10^{-3}")[1].text, "\xe2\x88\x92" "3");  // the minus sign
    EXPECT_EQ(parse("x_tau")[1].text, "\xcf\x84");            // a Greek word as one subscript
  }
  EXPECT_EQ(parse("status, taus")[0].text, "status, taus");  // whole words only
  EXPECT_EQ(parse("Garz\xc3\xb3-Dufty")[0].text, "Garz\xc3\xb3-Dufty");  // a hyphen, not a minus
  // Names drawn as they are written.
  for (const char* name : {"tau", "big_one", "a^b{c}", "x\\y"}) {
    const auto runs = parse(rich::escape(name));
    ASSERT_EQ(runs.size(), 1u) << name;
    EXPECT_EQ(runs[0].text, name);
  }
  EXPECT_EQ(rich::plain("T_{A} / T_{B}"), "T_A / T_B");
  EXPECT_EQ(rich::plain(rich::escape("a_b")), "a_b");
}

// Draws one label at a fixed baseline (for the glyph tests).
class LabelItem : public vtkContextItem {
 public:
  static LabelItem* New();
  vtkTypeMacro(LabelItem, vtkContextItem)
  bool Paint(vtkContext2D* painter) override {
    rich::draw(painter, layout, where, style::kBlack);
    return true;
  }
  rich::Layout layout;
  rich::Placement where;
};
vtkStandardNewMacro(LabelItem);

struct Ink {
  int x0 = 1 << 30, x1 = -1, top = 1 << 30, bottom = -1;  // rows from the top of the image
  int height() const { return bottom - top + 1; }
};
// The dark pixels in columns [x0, x1) of the image.
Ink ink(const Image& img, int x0, int x1) {
  Ink k;
  for (int y = 0; y < img.height; ++y)
    for (int x = std::max(0, x0); x < std::min(img.width, x1); ++x)
      if (img.at(x, y)[0] < 128) {
        k.x0 = std::min(k.x0, x);
        k.x1 = std::max(k.x1, x);
        k.top = std::min(k.top, y);
        k.bottom = std::max(k.bottom, y);
      }
  return k;
}

Image draw_label(const std::string& markup, int font_px, bool vertical = false) {
  OffscreenWindow window(400, 300);
  window.set_multisamples(0);
  vtkNew<vtkRenderer> ren;
  ren->SetBackground(1, 1, 1);
  vtkNew<vtkContextActor> actor;
  vtkNew<LabelItem> item;
  item->layout = rich::layout(markup, font_px);
  item->where = {100, 100, rich::HAlign::left, rich::VAlign::baseline, vertical};
  actor->GetScene()->AddItem(item);
  ren->AddActor(actor);
  window.window()->AddRenderer(ren);
  return window.capture();
}

// The subscript's ink sits lower than the letter's and is smaller; a
// superscript's reaches above it. Columns come from the layout's runs.
TEST(RichText, ASubscriptIsDrawnLowerAndSmallerAndASuperscriptHigher) {
  const rich::Layout l = rich::layout("T_A", 40);
  ASSERT_EQ(l.runs.size(), 2u);
  const Image img = draw_label("T_A", 40);
  const int split = 100 + static_cast<int>(l.runs[1].x);
  const Ink t = ink(img, 90, split), a = ink(img, split, 200);
  ASSERT_GT(t.height(), 10);
  ASSERT_GT(a.height(), 5);
  EXPECT_GT(a.bottom, t.bottom + 4);            // below the baseline (rows grow downwards)
  EXPECT_LT(a.height(), 0.8 * t.height());       // a smaller capital
  EXPECT_GT(a.top, t.top + 0.3 * t.height());    // its top well under the T's
  EXPECT_GE(a.x0, t.x1 - 1);                     // after the T, not on it
  const Image sup = draw_label("T^3", 40);
  const rich::Layout ls = rich::layout("T^3", 40);
  const int sx = 100 + static_cast<int>(ls.runs[1].x);
  const Ink base = ink(sup, 90, sx), three = ink(sup, sx, 200);
  EXPECT_LT(three.top, base.top - 4);
  EXPECT_LT(three.bottom, base.bottom - 0.3 * base.height());
  // Turned for a y axis: the subscript is to the right of the letter (lower in the turned text).
  const Image turned = draw_label("T_A", 40, true);
  int right_of_t = -1, left_col = 1 << 30;
  for (int y = 0; y < turned.height; ++y)
    for (int x = 0; x < turned.width; ++x)
      if (turned.at(x, y)[0] < 128) {
        right_of_t = std::max(right_of_t, x);
        left_col = std::min(left_col, x);
      }
  EXPECT_GT(right_of_t, 100 + 4);  // the subscript passes the baseline (x = 100) to the right
  EXPECT_LT(left_col, 100 - 20);   // the T's cap height to the left
}

// ---- Plots ---------------------------------------------------------------------

Figure two_curve_figure(bool log_y) {
  Panel p;
  p.title = "test";
  p.x_label = "tau";
  p.y_label = "y";
  p.log_y = log_y;
  Curve a{"sine", {}, {}, {}, style::series(0)};
  Curve b{"line", {}, {}, {}, style::series(1), LineStyle::dashed};
  for (int i = 0; i <= 200; ++i) {
    const double x = i * 0.05;
    a.x.push_back(x);
    a.y.push_back(2.0 + std::sin(x));
    a.error.push_back(0.1);
    b.x.push_back(x);
    b.y.push_back(0.5 + 0.2 * x);
  }
  p.curves = {a, b};
  return Figure{"test", 1, {p}};
}

// A log axis spanning less than a factor of two gets several labels: the
// 1-2-3-5-7 ticks left only "0.2" between 0.17 and 0.29 (fig6's T(z)).
TEST(Plot, ANarrowLogAxisHasSeveralTickLabels) {
  Panel p;
  p.log_y = true;
  p.y_min = 0.17;
  p.y_max = 0.29;
  Curve c{"c", {0.0, 1.0}, {0.18, 0.28}, {}, style::series(0)};
  p.curves = {c};
  vtkNew<PanelChart> chart;
  fill_chart(chart, p, 1.0);
  vtkDoubleArray* ticks = chart->GetAxis(vtkAxis::LEFT)->GetTickPositions();
  ASSERT_NE(ticks, nullptr);
  EXPECT_GE(ticks->GetNumberOfTuples(), 3);
  for (vtkIdType k = 0; k < ticks->GetNumberOfTuples(); ++k) {
    const double v = std::pow(10.0, ticks->GetValue(k));
    EXPECT_GE(v, 0.17 * (1 - 1e-9));
    EXPECT_LE(v, 0.29 * (1 + 1e-9));
  }
}

TEST(Plot, CurvesAreDrawnInsideThePlotArea) {
  for (bool log_y : {false, true}) {
    OffscreenWindow window(800, 600);
    FigureView view;
    view.show(window.window(), two_curve_figure(log_y), figure_scale(2.0));
    const Image img = window.capture();
    // The legend's swatches are a few hundred pixels; a curve across the plot is thousands.
    EXPECT_GT(test::count_pixels(img, test::near_color(style::series(0), 30), 0.1, 0.1, 0.95, 0.9), 1500u) << log_y;
    EXPECT_GT(test::count_pixels(img, test::near_color(style::series(1), 30), 0.1, 0.1, 0.95, 0.9), 600u) << log_y;
    EXPECT_EQ(view.panels(), 1u);
  }
}

TEST(Plot, ALineOfOnePointIsShownAsAMarkerWithoutVtkWarnings) {
  vtkNew<RecordingOutput> out;
  vtkOutputWindow::SetInstance(out);
  std::size_t marker_pixels = 0;
  {
    Figure f = two_curve_figure(false);
    f.panels[0].curves[1] = Curve{"", {5.0}, {1.5}, {}, style::series(1)};  // not in the legend
    OffscreenWindow window(800, 600);
    FigureView view;
    view.show(window.window(), f, figure_scale(2.0));
    const Image img = window.capture();
    marker_pixels = test::count_pixels(img, test::near_color(style::series(1), 30), 0.1, 0.1, 0.95, 0.9);
  }
  vtkOutputWindow::SetInstance(nullptr);
  EXPECT_GT(marker_pixels, 50u);  // a visible dot
  EXPECT_TRUE(out->messages.empty()) << joined(out->messages);
}

TEST(Plot, MultiPanelFigureHasOneChartPerPanel) {
  Figure f = two_curve_figure(false);
  f.columns = 2;
  f.panels.push_back(f.panels[0]);
  f.panels.push_back(f.panels[0]);
  EXPECT_EQ(f.rows(), 2);
  // A single column stacks the panels (160 pt at least each); the page width keeps two columns.
  EXPECT_EQ(columns_at_width(f, kSingleColumnPt), 1);
  const auto single = print_size_pt(f, kSingleColumnPt);
  EXPECT_EQ(single[0], 246);
  EXPECT_EQ(single[1], 554);  // three panels of 246 x 184.5
  EXPECT_EQ(columns_at_width(f, kDoubleColumnPt), 2);
  const auto pt = print_size_pt(f, kDoubleColumnPt);
  EXPECT_EQ(pt[0], 510);
  EXPECT_EQ(pt[1], 383);  // two rows of 255 x 191.25
  OffscreenWindow window(pt[0], pt[1]);
  FigureView view;
  view.show(window.window(), f, figure_scale(1.0));
  EXPECT_EQ(view.panels(), 3u);
  const Image img = window.capture();
  // The empty fourth cell (bottom right) stays white.
  EXPECT_EQ(test::count_pixels(img, [](const std::uint8_t* p) { return !test::is_white(p); }, 0.55, 0.55, 1, 1), 0u);
  EXPECT_GT(test::count_pixels(img, test::near_color(style::series(0), 30), 0.55, 0.55, 1, 1) +
                test::count_pixels(img, test::near_color(style::series(0), 30), 0, 0.55, 0.45, 1),
            100u);
}

// GL2PS's graphics states made valid: a state it selects but never wrote is
// defined (empty: the group is opaque), an opacity it wrote as a bare `ca`
// operator becomes a state holding it, a state it did write is kept.
TEST(Plot, FinishingAPdfMakesItsGraphicsStatesValid) {
  const std::string raw = one_page_pdf("/GS0 gs\n0 0 1 rg 0 0 50 50 re f\n/GS7 gs\n0.25 ca\n0 0 10 10 re f\n",
                                       "/GS0 5 0 R");
  ASSERT_EQ(graphics_state_errors(raw), (std::vector<std::string>{"/GS7 undefined", "ca operator"}));
  const std::string finished = finish_gl2ps_pdf(raw);
  ASSERT_NE(finished, raw);
  EXPECT_EQ(graphics_state_errors(finished), std::vector<std::string>{});
  QPDF reader;
  reader.processMemoryFile("finished.pdf", finished.data(), finished.size());
  QPDFObjectHandle page = reader.getAllPages().at(0);
  QPDFObjectHandle states = page.getKey("/Resources").getKey("/ExtGState");
  EXPECT_DOUBLE_EQ(states.getKey("/GS0").getKey("/ca").getNumericValue(), 0.5);
  EXPECT_DOUBLE_EQ(states.getKey("/GSca_0").getKey("/ca").getNumericValue(), 0.25);
  EXPECT_EQ(states.getKey("/GS7").getKey("/ca").isNull(), true);
}

TEST(Plot, VectorFilesParse) {
  const fs::path dir = work_dir("vector");
  OffscreenWindow window(400, 300);
  FigureView view;
  view.show(window.window(), two_curve_figure(true), figure_scale(1.0));
  window.render();
  window.write_vector(dir / "f.pdf");
  window.write_vector(dir / "f.svg");
  window.write_vector(dir / "f.eps");
  EXPECT_TRUE(test::looks_like_pdf(dir / "f.pdf"));
  const std::string pdf = test::read_text(dir / "f.pdf");
  const PdfStreams streams = pdf_streams(pdf);  // every xref entry points at its object, every stream inflates
  EXPECT_FALSE(streams.decoded.empty());
  EXPECT_EQ(streams.unfiltered, 0u);
  EXPECT_EQ(graphics_state_errors(pdf), std::vector<std::string>{});
  vtkNew<vtkXMLDataParser> parser;
  parser->SetFileName((dir / "f.svg").c_str());
  ASSERT_EQ(parser->Parse(), 1);
  ASSERT_NE(parser->GetRootElement(), nullptr);
  EXPECT_STREQ(parser->GetRootElement()->GetName(), "svg");
  const std::string svg = test::read_text(dir / "f.svg");
  EXPECT_NE(svg.find(">sine<"), std::string::npos);  // legend text stays text in SVG
  EXPECT_EQ(test::read_text(dir / "f.eps").rfind("%!PS-Adobe", 0), 0u);
  EXPECT_THROW(window.write_vector(dir / "f.jpg"), std::runtime_error);
}

// Text holding XML's markup characters (a label "<z - z_b>", "a & b") is
// escaped in the SVG, which stays well-formed and shows the text as written.
TEST(Plot, SvgTextWithMarkupCharactersIsEscaped) {
  const fs::path dir = work_dir("vector_markup");
  OffscreenWindow window(400, 300);
  FigureView view;
  Figure f = two_curve_figure(false);
  f.panels[0].y_label = "<z - z_b> & more";
  f.panels[0].curves[0].label = "a < b";
  view.show(window.window(), f, figure_scale(1.0));
  window.render();
  window.write_vector(dir / "f.svg");
  vtkNew<vtkXMLDataParser> parser;
  parser->SetFileName((dir / "f.svg").c_str());
  ASSERT_EQ(parser->Parse(), 1);
  const std::string svg = test::read_text(dir / "f.svg");
  EXPECT_NE(svg.find(">a &lt; b<"), std::string::npos);
  EXPECT_NE(svg.find("&lt;z"), std::string::npos);
  EXPECT_NE(svg.find("&amp; more"), std::string::npos);
}

// Vector files on a transparent page (no raster under the charts), each
// panel's text in its own panel (GL2PS takes text in window coordinates,
// the charts' painter gives them in the viewport's), Greek kept: as text in
// SVG, as glyph outlines in PDF and EPS.
TEST(Plot, VectorFilesHaveATransparentPageAndEachPanelsTextInItsPanel) {
  const fs::path dir = work_dir("vector_panels");
  Figure f = two_curve_figure(false);
  f.columns = 2;
  f.panels.push_back(f.panels[0]);
  f.panels[0].title = "(a) left";
  f.panels[1].title = "(b) right tau";
  OffscreenWindow window(510, 191);
  FigureView view;
  view.show(window.window(), f, figure_scale(1.0));
  window.render();
  window.write_vector(dir / "f.svg");
  window.write_vector(dir / "f.pdf");
  window.write_vector(dir / "f.eps");
  const std::string svg = test::read_text(dir / "f.svg");
  EXPECT_EQ(svg.find("<image"), std::string::npos);
  const auto text_x = [&](const std::string& text) {
    const std::size_t at = svg.find(">" + text + "<");
    if (at == std::string::npos) return -1.0;
    const std::size_t x = svg.rfind(" x=\"", at);
    return std::stod(svg.substr(x + 4));
  };
  EXPECT_GT(text_x("(a) left"), 0.0);
  EXPECT_LT(text_x("(a) left"), 255.0);
  EXPECT_GT(text_x("(b) right \xcf\x84"), 255.0);  // in the right-hand panel, Greek as text
  const std::string pdf = test::read_text(dir / "f.pdf");
  EXPECT_EQ(pdf.find("/Subtype /Image"), std::string::npos);
  EXPECT_EQ(pdf.find("/Subtype/Image"), std::string::npos);
  std::size_t outlines = 0;
  for (const std::string& stream : pdf_streams(pdf).decoded)
    for (std::size_t at = stream.find("f\nQ"); at != std::string::npos; at = stream.find("f\nQ", at + 1)) ++outlines;
  EXPECT_GT(outlines, 20u);  // one filled outline per run of text
  const std::string eps = test::read_text(dir / "f.eps");
  EXPECT_EQ(eps.rfind("%!PS-Adobe", 0), 0u);
  EXPECT_EQ(eps.find(" image"), std::string::npos);
  EXPECT_EQ(eps.find("colorimage"), std::string::npos);
  EXPECT_NE(eps.find("fill\ngrestore"), std::string::npos);
}

TEST(Plot, PdfStreamsAreDeflatedWithoutChangingTheDrawing) {
  const fs::path dir = work_dir("deflate");
  OffscreenWindow window(680, 540);
  Figure f = two_curve_figure(false);
  f.columns = 2;
  f.panels.push_back(f.panels[0]);
  FigureView view;
  view.show(window.window(), f, figure_scale(1.0));
  window.render();
  // GL2PS's own output, raw.
  ASSERT_TRUE(write_gl2ps_page(window.window(), dir / "raw.pdf", VectorFormat::pdf, "raw"));
  const std::string raw = test::read_text(dir / "raw.pdf");
  const std::string packed = finish_gl2ps_pdf(raw);
  EXPECT_LT(packed.size() * 4, raw.size());
  const PdfStreams a = pdf_streams(raw), b = pdf_streams(packed);
  EXPECT_GE(a.decoded.size(), 2u);  // the page's content and what else GL2PS writes as streams
  EXPECT_EQ(a.unfiltered, a.decoded.size());
  EXPECT_EQ(b.unfiltered, 0u);
  EXPECT_TRUE(a.decoded == b.decoded);  // the same streams, inflated, byte for byte
  {
    std::ofstream out(dir / "packed.pdf", std::ios::binary);
    out << packed;
  }
  EXPECT_TRUE(test::looks_like_pdf(dir / "packed.pdf"));
  // Not a PDF it understands: returned as it was.
  EXPECT_EQ(finish_gl2ps_pdf("%PDF-1.4\nnonsense"), "%PDF-1.4\nnonsense");
  EXPECT_TRUE(pdf_streams("nonsense").decoded.empty());
}

// Pixels that differ between two images of the same size.
std::vector<bool> changed(const Image& a, const Image& b) {
  std::vector<bool> out(static_cast<std::size_t>(a.width * a.height), false);
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const std::uint8_t *p = a.at(x, y), *q = b.at(x, y);
      out[static_cast<std::size_t>(y * a.width + x)] =
          std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]) > 24;
    }
  return out;
}

struct Covered {
  std::size_t data = 0, legend = 0, both = 0;
  bool legend_inside = false;
  Box legend_box, plot_box;
};
// Renders the panel three times (axes only, with the data, with the legend)
// and counts the pixels each element changes, and those both change.
Covered legend_and_data_pixels(const Panel& panel) {
  OffscreenWindow window(720, 540);
  window.set_multisamples(0);
  FigureView view;
  view.show(window.window(), Figure{"t", 1, {panel}}, figure_scale(1.8));
  PanelChart* chart = view.chart(0);
  chart->set_layers(PanelChart::Layers::axes);
  const Image axes = window.capture();
  chart->set_layers(PanelChart::Layers::data);
  const Image data = window.capture();
  chart->set_layers(PanelChart::Layers::legend);
  const Image legend = window.capture();
  const auto d = changed(axes, data), l = changed(axes, legend);
  Covered c;
  c.legend_inside = chart->legend_inside();
  c.legend_box = chart->legend_box();
  c.plot_box = chart->plot_box();
  for (std::size_t i = 0; i < d.size(); ++i) {
    c.data += d[i];
    c.legend += l[i];
    c.both += d[i] && l[i];
  }
  return c;
}

// Curves through the top right (the legend's own corner) and a point with
// error bars at the top left: the legend goes elsewhere, over no data.
TEST(Plot, TheLegendCoversNoDataPointCurveOrBand) {
  Panel p;
  p.x_label = "tau";
  p.y_label = "T_A / T_B";
  p.legend = LegendCorner::top_right;
  Curve rising{"rising, with a band", {}, {}, {}, style::series(0)};
  Curve flat{"flat", {}, {}, {}, style::series(1), LineStyle::dashed};
  for (int i = 0; i <= 100; ++i) {
    rising.x.push_back(i);
    rising.y.push_back(0.01 * i * i * 0.01);
    rising.error.push_back(0.05);
    flat.x.push_back(i);
    flat.y.push_back(0.5);
  }
  Curve point{"one run", {2.0}, {0.95}, {0.04}, style::kBlack};
  point.markers = true;
  p.curves = {rising, flat, point};
  const Covered c = legend_and_data_pixels(p);
  EXPECT_GT(c.data, 2000u);
  EXPECT_GT(c.legend, 1000u);
  EXPECT_EQ(c.both, 0u);
  EXPECT_TRUE(c.legend_inside);
}

// Data in every corner and across the middle: no free place inside, so the
// legend goes above the plot area, and still covers nothing.
TEST(Plot, ALegendWithNoFreePlaceGoesAboveThePlot) {
  Panel p;
  p.x_label = "x";
  p.y_label = "y";
  for (int k = 0; k < 6; ++k) {
    Curve c{"curve " + std::to_string(k), {}, {}, {}, style::series(k)};
    for (int i = 0; i <= 200; ++i) {
      c.x.push_back(i * 0.05);
      c.y.push_back(k + 0.8 * std::sin(i * 0.05 * (k + 1)));
    }
    p.curves.push_back(c);
  }
  const Covered c = legend_and_data_pixels(p);
  EXPECT_GT(c.legend, 500u);
  EXPECT_EQ(c.both, 0u);
  EXPECT_FALSE(c.legend_inside);
  EXPECT_GE(c.legend_box.y0, c.plot_box.y1);
}

// Titles, axis titles and tick labels keep apart from each other and from
// the plot area (the tick labels sit beyond the ticks).
TEST(Plot, TextsNeitherTouchEachOtherNorThePlotArea) {
  for (bool log_y : {false, true}) {
    Figure f = two_curve_figure(log_y);
    f.panels[0].title = "(b) late-time mean against e";
    f.panels[0].y_label = "T_A / T_B";
    for (double scale : {figure_scale(1.0), figure_scale(200.0 / 72.0), 1.0}) {
      OffscreenWindow window(400, 300);
      FigureView view;
      const auto pt = print_size_pt(f);
      const double k = scale / figure_scale(1.0);
      window.set_size(static_cast<int>(pt[0] * k), static_cast<int>(pt[1] * k));
      view.show(window.window(), f, scale);
      window.render();
      const PanelChart* chart = view.chart(0);
      const std::vector<Box> texts = chart->text_boxes();
      ASSERT_GE(texts.size(), 6u);
      const Box plot = chart->plot_box();
      for (std::size_t i = 0; i < texts.size(); ++i) {
        EXPECT_FALSE(texts[i].overlaps(plot)) << i << " scale " << scale;
        EXPECT_GE(texts[i].x0, 0.0);
        EXPECT_LE(texts[i].x1, window.width());
        EXPECT_GE(texts[i].y0, 0.0);
        EXPECT_LE(texts[i].y1, window.height());
        for (std::size_t j = i + 1; j < texts.size(); ++j) {
          const Box grown{texts[i].x0 - 1, texts[i].y0 - 1, texts[i].x1 + 1, texts[i].y1 + 1};
          EXPECT_FALSE(grown.overlaps(texts[j])) << i << " and " << j << " scale " << scale;
        }
      }
    }
  }
}

// ---- The live charts ------------------------------------------------------------

// M4 by brute force: per column the first, lowest, highest and last point.
std::vector<std::pair<double, double>> m4_by_scan(const std::vector<double>& x, const std::vector<double>& y,
                                                  std::size_t columns) {
  std::vector<std::pair<double, double>> out;
  const double x0 = x.front(), width = (x.back() - x0) / static_cast<double>(columns);
  std::size_t begin = 0;
  for (std::size_t c = 0; c < columns; ++c) {
    std::size_t end = begin;
    while (end < x.size() && (c + 1 == columns || x[end] < x0 + width * static_cast<double>(c + 1))) ++end;
    if (end == begin) continue;
    std::size_t lo = begin, hi = begin;
    for (std::size_t i = begin; i < end; ++i) {
      if (y[i] < y[lo]) lo = i;
      if (y[i] > y[hi]) hi = i;
    }
    std::vector<std::size_t> picks{begin, lo, hi, end - 1};
    std::sort(picks.begin(), picks.end());
    picks.erase(std::unique(picks.begin(), picks.end()), picks.end());
    for (std::size_t i : picks) out.emplace_back(x[i], y[i]);
    begin = end;
  }
  return out;
}

// A million points drawn in 500 columns: at most 2,000 points, the same as
// the M4 of a full scan (every column's first, last, least and greatest).
TEST(Series, AMillionPointsAreDrawnFromTheM4OfEachColumn) {
  Series s;
  std::vector<double> x, y;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int i = 0; i < 1000000; ++i) {
    x.push_back(0.1 * i);
    y.push_back(std::exp(-1e-5 * i) + 0.05 * noise(rng) + (i == 654321 ? 3.0 : 0.0));  // one spike
    s.push_back(x.back(), y.back());
  }
  std::vector<double> dx, dy;
  s.decimate(500, false, 1.0, dx, dy);
  EXPECT_LE(dx.size(), 2000u);
  const auto expected = m4_by_scan(x, y, 500);
  ASSERT_EQ(dx.size(), expected.size());
  for (std::size_t k = 0; k < dx.size(); ++k) {
    ASSERT_EQ(dx[k], expected[k].first) << k;
    ASSERT_EQ(dy[k], expected[k].second) << k;
  }
  EXPECT_EQ(*std::max_element(dy.begin(), dy.end()), y[654321]) << "the spike is drawn";
}

TEST(Series, AChangedValueAndScaleShowAndNanAndNonPositiveLogXAreLeftOut) {
  Series s;
  for (int i = 0; i < 10000; ++i) s.push_back(i, 1.0);
  s.set_y(5000, 7.0);
  s.set_y(6000, std::nan(""));
  std::vector<double> dx, dy;
  s.decimate(100, false, 0.5, dx, dy);
  EXPECT_EQ(*std::max_element(dy.begin(), dy.end()), 3.5);
  EXPECT_EQ(std::find(dx.begin(), dx.end(), 6000.0), dx.end());
  s.set_y(5000, 1.0);  // back: the pyramid forgets the old maximum
  dx.clear();
  dy.clear();
  s.decimate(100, true, 1.0, dx, dy);
  EXPECT_EQ(*std::max_element(dy.begin(), dy.end()), 1.0);
  EXPECT_GT(dx.front(), 0.0) << "x = 0 cannot be drawn on a log axis";
  // Few points: all of them.
  Series few;
  for (int i = 0; i < 30; ++i) few.push_back(i, i);
  dx.clear();
  dy.clear();
  few.decimate(100, false, 1.0, dx, dy);
  EXPECT_EQ(dx.size(), 30u);
}

TEST(Charts, FilledFromOneRunsData) {
  ChartSeries d;
  d.reset({"A", "B"}, {1.0, 5.0}, 0.5);
  for (int k = -4; k <= 100; ++k) {
    const double decay = k < 0 ? 1.0 : std::exp(-0.01 * k);
    d.add_sample(k * 0.5, 1.0 / 0.7, {100.0 * decay, 60.0 * decay * decay});  // species decay apart from the total
  }
  for (std::size_t w = 0; w < 2; ++w)
    for (std::size_t k = 0; k < 20; ++k)
      for (std::size_t a = 0; a < 2; ++a) d.set_vacf(w, k, a, 3.0 * std::exp(-0.3 * static_cast<double>(k * (a + 1))));
  HeightProfiles h;
  h.z = {1, 2, 3, 4};
  h.density = {0.01, 0.01, 0.011, 0.009, 0.012, 0.01, 0.013, 0.011};
  h.temperature = {2, 1.5, 1.8, 1.3, 1.6, 1.1, 1.5, 1.0};
  h.temperature_total = {1.75, 1.55, 1.35, 1.25};
  d.set_profiles(h);

  const Panel e = energy_panel(d, AxisScale::semilog, 400);
  ASSERT_EQ(e.curves.size(), 3u);  // total and two species
  EXPECT_EQ(e.curves[0].x.front(), 0.0);  // from tau = 0 on, not from the start of relaxation
  EXPECT_DOUBLE_EQ(e.curves[0].y.front(), 1.0);  // E(0) at tau = 0
  EXPECT_DOUBLE_EQ(e.curves[2].y.back(), std::exp(-2.0));
  const Panel loglog = energy_panel(d, AxisScale::loglog, 400);
  EXPECT_TRUE(loglog.log_x && loglog.log_y);
  EXPECT_EQ(loglog.curves[0].x.front(), 0.5) << "tau = 0 has no place on a log axis";
  const Panel v = vacf_panel(d, 1, 400);
  ASSERT_EQ(v.curves.size(), 2u);
  EXPECT_DOUBLE_EQ(v.curves[1].y.front(), 1.0) << "normalised by its value at lag 0";
  EXPECT_DOUBLE_EQ(v.curves[1].x.front(), 5.0) << "against tau_w + lag";
  EXPECT_DOUBLE_EQ(v.curves[1].x.back(), 5.0 + 19 * 0.5);
  EXPECT_EQ(temperature_ratio_panel(d, 400).curves.front().x.size(), 105u);

  Charts charts;
  EXPECT_NE(charts.vacf(1), nullptr);
  EXPECT_EQ(charts.vacf(2), nullptr);
  charts.set_energy_scale(AxisScale::semilog);
  charts.update(d, 400);
  OffscreenWindow window(600, 450);
  vtkNew<vtkRenderer> ren;
  ren->SetBackground(1, 1, 1);
  vtkNew<vtkContextActor> actor;
  actor->GetScene()->AddItem(charts.energy());
  ren->AddActor(actor);
  window.window()->AddRenderer(ren);
  const Image img = window.capture();
  EXPECT_GT(test::count_pixels(img, test::near_color(style::species(0), 40), 0.1, 0.1, 0.95, 0.9), 300u);
}

// T_rot/T_tr and the mean heights: one curve per species, drawn from the
// samples that carry them; their charts exist only once the data has them,
// and a hidden chart is left as it was.
TEST(Charts, RotationAndSegregationOnlyWhenTheSamplesCarryThem) {
  ChartSeries d;
  d.reset({"A", "B"}, {}, 0.5);
  Charts charts;
  charts.update(d, 400);
  EXPECT_EQ(charts.rotation(), nullptr) << "smooth spheres: no rotation chart";
  EXPECT_EQ(charts.segregation(), nullptr) << "no heights: no segregation chart";
  for (int k = 0; k < 20000; ++k) {
    const double tau = 0.5 * k;
    d.add_sample(tau, 1.2, {1.0, 1.0});
    if (k >= 100) d.add_rotation(tau, {1.0 - 0.5 * std::exp(-1e-3 * (k - 100)), 0.3});  // steered rough at k = 100
    d.add_heights(tau, {5.0 + 1e-4 * k, 3.0});
  }
  EXPECT_TRUE(d.rotating());
  EXPECT_TRUE(d.has_heights());
  const Panel r = rotation_panel(d, 400);
  ASSERT_EQ(r.curves.size(), 2u);
  EXPECT_EQ(r.curves[0].label, "T_{rot," + rich::escape("A") + "} / T_{" + rich::escape("A") + "}");
  EXPECT_EQ(r.curves[0].x.front(), 50.0) << "from the first sample with rotation";
  EXPECT_DOUBLE_EQ(r.curves[0].y.front(), 0.5);
  EXPECT_EQ(r.curves[1].y.back(), 0.3);
  EXPECT_LE(r.curves[0].x.size(), 1600u) << "19,900 samples drawn from at most 4 points per column";
  const Panel h = segregation_panel(d, 400);
  ASSERT_EQ(h.curves.size(), 2u);
  EXPECT_EQ(h.curves[1].label, rich::escape("B"));
  EXPECT_EQ(h.curves[0].x.front(), 0.0);
  EXPECT_DOUBLE_EQ(h.curves[0].y.back(), 5.0 + 1e-4 * 19999);
  EXPECT_EQ(h.curves[1].y.front(), 3.0);

  charts.update(d, 400);
  ASSERT_NE(charts.rotation(), nullptr);
  ASSERT_NE(charts.segregation(), nullptr);
  OffscreenWindow window(600, 450);
  vtkNew<vtkRenderer> ren;
  ren->SetBackground(1, 1, 1);
  vtkNew<vtkContextActor> actor;
  actor->GetScene()->AddItem(charts.rotation());
  ren->AddActor(actor);
  window.window()->AddRenderer(ren);
  const Image img = window.capture();
  EXPECT_GT(test::count_pixels(img, test::near_color(style::species(1), 40), 0.1, 0.1, 0.95, 0.9), 150u);
  Charts others;
  others.update(d, 400, {others.energy()});
  EXPECT_EQ(others.energy()->GetNumberOfPlots(), 0) << "a hidden chart is not filled";
  ASSERT_NE(others.rotation(), nullptr);
  EXPECT_GT(others.segregation()->GetNumberOfPlots(), 0);
  others.update(d, 400);
  EXPECT_GT(others.energy()->GetNumberOfPlots(), 0);

  d.reset({"A", "B"}, {}, 0.5);  // a new run, of smooth spheres in a periodic box
  d.add_sample(0.0, 1.0, {1.0, 1.0});
  charts.update(d, 400);
  EXPECT_EQ(charts.rotation(), nullptr);
  EXPECT_EQ(charts.segregation(), nullptr);
}

// The newest sample's distribution of a velocity component per species,
// on a log axis beside the Maxwellian pi^(-1/2) exp(-c^2); its chart exists
// once a sample carried one.
TEST(Charts, TheVelocityDistributionAgainstTheMaxwellian) {
  namespace vb = velocity_bins;
  ChartSeries d;
  d.reset({"A", "B"}, {}, 0.5);
  Charts charts;
  charts.update(d, 400);
  EXPECT_EQ(charts.velocity_distribution(), nullptr);
  std::vector<double> f(2 * vb::kComponentBins, 0.0);
  for (std::size_t k = 10; k < 40; ++k) {
    const double c = -vb::kComponentMax + (static_cast<double>(k) + 0.5) * vb::kWidth;
    f[k] = std::exp(-c * c) / std::sqrt(std::numbers::pi);  // A: Maxwellian where |c| < 3
    f[vb::kComponentBins + k] = 2.0 * f[k];
  }
  d.set_velocity_distribution(12.5, f, {0.0, 0.042});
  const Panel p = velocity_distribution_panel(d);
  EXPECT_TRUE(p.log_y);
  EXPECT_NE(p.title.find("12.5"), std::string::npos) << p.title;
  ASSERT_EQ(p.curves.size(), 3u);
  ASSERT_EQ(p.curves[0].x.size(), vb::kComponentBins);
  EXPECT_NEAR(p.curves[0].x[25], 0.1, 1e-12) << "bin centres";
  EXPECT_TRUE(std::isnan(p.curves[0].y[5])) << "an empty bin has no place on the log axis";
  EXPECT_EQ(p.curves[1].y[25], 2.0 * f[25]);
  EXPECT_NE(p.curves[1].label.find("a_{2} = 0.042"), std::string::npos) << p.curves[1].label;
  const Curve& m = p.curves[2];
  EXPECT_EQ(m.label, "Maxwellian");
  EXPECT_NEAR(m.x.front(), -3.0, 1e-12) << "over the populated bins, c_x in [-3, 3]";
  EXPECT_NEAR(m.x.back(), 3.0, 1e-12);
  EXPECT_NEAR(m.y[50], 1.0 / std::sqrt(std::numbers::pi), 1e-12) << "at c_x = 0";
  EXPECT_DOUBLE_EQ(m.y.back(), std::exp(-m.x.back() * m.x.back()) / std::sqrt(std::numbers::pi));
  charts.update(d, 400);
  EXPECT_NE(charts.velocity_distribution(), nullptr);
  d.reset({"A", "B"}, {}, 0.5);
  charts.update(d, 400);
  EXPECT_EQ(charts.velocity_distribution(), nullptr) << "a new run starts without one";
}

}  // namespace
}  // namespace granmix::viewer
