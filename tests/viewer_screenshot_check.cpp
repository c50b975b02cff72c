// Checks a screenshot of granmix-viewer's scripted mode:
//   viewer_screenshot_check SHOT.png VIEWER_STDOUT.txt [PLOT ...]
// VIEWER_STDOUT.txt is what `granmix-viewer ... --frames N --screenshot SHOT.png`
// printed: "tau_start", "tau", "scene_rect x y w h" and one
// "plot_area NAME x y w h" per plot (window pixels, top-left origin).
// It checks that
//   * the simulated time advanced (tau > tau_start + 1);
//   * both species' colours are in the scene (shaded spheres: the hue of the
//     species colour, saturated);
//   * the plate is visible: rows of the scene where a long run of pixels has the
//     plate's light neutral grey (the camera looks at the box from the front);
//   * every plot (the energy, T_A/T_B, VACF, T(z), segregation and velocity
//     distribution plots, and the PLOTs named after the files) has data
//     drawn inside its axes: curve pixels (saturated colour, or black for the black curves) in the plot
//     area, well beyond what the grid and a legend would give.
// Prints what it measured; exit status 0 when everything holds, 1 otherwise.
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "style.hpp"

namespace {

struct Image {
  int w = 0, h = 0;
  std::vector<unsigned char> rgb;  // top row first
  const unsigned char* at(int x, int y) const { return &rgb[(static_cast<std::size_t>(y) * w + x) * 3]; }
};

bool read_png(const std::string& file, Image& out) {
  vtkNew<vtkPNGReader> reader;
  if (!reader->CanReadFile(file.c_str())) return false;
  reader->SetFileName(file.c_str());
  reader->Update();
  vtkImageData* img = reader->GetOutput();
  int dims[3];
  img->GetDimensions(dims);
  const int comps = img->GetNumberOfScalarComponents();
  if (dims[0] < 1 || dims[1] < 1 || comps < 3) return false;
  out.w = dims[0];
  out.h = dims[1];
  out.rgb.resize(static_cast<std::size_t>(out.w) * out.h * 3);
  const auto* src = static_cast<const unsigned char*>(img->GetScalarPointer());
  for (int y = 0; y < out.h; ++y) {  // VTK: bottom row first
    for (int x = 0; x < out.w; ++x) {
      const unsigned char* s = src + (static_cast<std::size_t>(y) * out.w + x) * comps;
      unsigned char* d = &out.rgb[(static_cast<std::size_t>(out.h - 1 - y) * out.w + x) * 3];
      d[0] = s[0];
      d[1] = s[1];
      d[2] = s[2];
    }
  }
  return true;
}

struct Hsv {
  double h, s, v;  // degrees, 0-1, 0-1
};

Hsv hsv(const unsigned char* p) {
  const double r = p[0] / 255.0, g = p[1] / 255.0, b = p[2] / 255.0;
  const double mx = std::max({r, g, b}), mn = std::min({r, g, b}), d = mx - mn;
  double h = 0.0;
  if (d > 1e-9) {
    if (mx == r) h = 60.0 * std::fmod((g - b) / d + 6.0, 6.0);
    else if (mx == g) h = 60.0 * ((b - r) / d + 2.0);
    else h = 60.0 * ((r - g) / d + 4.0);
  }
  return {h, mx > 0.0 ? d / mx : 0.0, mx};
}

double hue_distance(double a, double b) {
  const double d = std::fabs(a - b);
  return std::min(d, 360.0 - d);
}

using Rect = std::array<int, 4>;

Rect clip(Rect r, const Image& img) {
  const int x0 = std::clamp(r[0], 0, img.w), y0 = std::clamp(r[1], 0, img.h);
  const int x1 = std::clamp(r[0] + r[2], 0, img.w), y1 = std::clamp(r[1] + r[3], 0, img.h);
  return {x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0)};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: viewer_screenshot_check SHOT.png VIEWER_STDOUT.txt [PLOT ...]\n");
    return 2;
  }
  Image img;
  if (!read_png(argv[1], img)) {
    std::printf("FAIL cannot read %s\n", argv[1]);
    return 1;
  }
  std::ifstream in(argv[2]);
  if (!in) {
    std::printf("FAIL cannot read %s\n", argv[2]);
    return 1;
  }
  double tau = NAN, tau_start = NAN;
  Rect scene{};
  std::vector<std::pair<std::string, Rect>> plots;
  for (std::string line; std::getline(in, line);) {
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "tau") ls >> tau;
    else if (key == "tau_start") ls >> tau_start;
    else if (key == "scene_rect") ls >> scene[0] >> scene[1] >> scene[2] >> scene[3];
    else if (key == "plot_area") {
      std::string name;
      Rect r{};
      ls >> name >> r[0] >> r[1] >> r[2] >> r[3];
      plots.emplace_back(name, r);
    }
  }
  bool ok = true;
  auto check = [&](bool cond, const std::string& what) {
    std::printf("%s %s\n", cond ? "ok  " : "FAIL", what.c_str());
    ok = ok && cond;
  };
  std::printf("image %d x %d\n", img.w, img.h);

  // Simulated time.
  check(std::isfinite(tau) && std::isfinite(tau_start) && tau > tau_start + 1.0,
        "simulated time advanced: tau " + std::to_string(tau_start) + " -> " + std::to_string(tau));

  // Species colours in the scene.
  // Two pixels in from each edge: the panel's border is not the scene.
  const Rect sc = clip({scene[0] + 2, scene[1] + 2, scene[2] - 4, scene[3] - 4}, img);
  check(sc[2] > 100 && sc[3] > 100, "scene rect " + std::to_string(sc[2]) + " x " + std::to_string(sc[3]));
  for (std::size_t a = 0; a < 2; ++a) {
    const auto c = granmix::viewer::style::species(a);
    const Hsv target = hsv(c.data());
    long count = 0;
    for (int y = sc[1]; y < sc[1] + sc[3]; ++y)
      for (int x = sc[0]; x < sc[0] + sc[2]; ++x) {
        const Hsv p = hsv(img.at(x, y));
        if (p.s > 0.45 && p.v > 0.15 && hue_distance(p.h, target.h) < 14.0) ++count;
      }
    check(count >= 300, "species " + std::to_string(a) + " colour (" + std::to_string(c[0]) + "," +
                            std::to_string(c[1]) + "," + std::to_string(c[2]) + "): " + std::to_string(count) +
                            " pixels in the scene");
  }

  // The plate: long horizontal runs of its grey.
  {
    const auto pc = granmix::viewer::style::kPlate;
    auto plate_like = [&](const unsigned char* p) {
      const int mx = std::max({p[0], p[1], p[2]}), mn = std::min({p[0], p[1], p[2]});
      return mx - mn <= 24 && mx >= 95 && mx <= 238 && std::abs(p[0] - static_cast<int>(pc[0])) <= 80;
    };
    int rows = 0;
    int longest = 0;
    for (int y = sc[1]; y < sc[1] + sc[3]; ++y) {
      int run = 0, best = 0;
      for (int x = sc[0]; x < sc[0] + sc[2]; ++x) {
        run = plate_like(img.at(x, y)) ? run + 1 : 0;
        best = std::max(best, run);
      }
      longest = std::max(longest, best);
      if (best >= sc[2] / 4) ++rows;
    }
    check(rows >= 3, "plate visible: " + std::to_string(rows) + " rows with a plate-grey run of a quarter of the "
                                                                 "scene width or more (longest run " +
                         std::to_string(longest) + " px)");
  }

  // Plots with data.
  std::vector<std::string> wanted{"energy",      "temperature_ratio",    "vacf_0", "vacf_1", "temperature_profile",
                                  "segregation", "velocity_distribution"};
  for (int k = 3; k < argc; ++k) wanted.emplace_back(argv[k]);
  for (const std::string& name : wanted) {
    const auto it = std::find_if(plots.begin(), plots.end(), [&](const auto& p) { return p.first == name; });
    if (it == plots.end()) {
      check(false, "plot " + name + " on screen");
      continue;
    }
    Rect r = it->second;
    r = {r[0] + 3, r[1] + 3, r[2] - 6, r[3] - 6};  // inside the axes lines
    r = clip(r, img);
    long ink = 0;
    for (int y = r[1]; y < r[1] + r[3]; ++y)
      for (int x = r[0]; x < r[0] + r[2]; ++x) {
        const Hsv p = hsv(img.at(x, y));
        if ((p.s > 0.4 && p.v > 0.2) || p.v < 0.3) ++ink;
      }
    const long area = static_cast<long>(r[2]) * r[3];
    const long need = std::max<long>(250, area / 200);
    check(area > 2000 && ink >= need, "plot " + name + ": " + std::to_string(ink) + " curve pixels in its " +
                                          std::to_string(r[2]) + " x " + std::to_string(r[3]) + " plot area (need " +
                                          std::to_string(need) + ")");
  }
  std::printf("%s\n", ok ? "PASS" : "FAIL");
  return ok ? 0 : 1;
}
