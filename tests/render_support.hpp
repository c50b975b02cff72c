// Helpers for the headless-rendering tests: reading what an image shows.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "offscreen_window.hpp"

namespace granmix::test {

// No test may need an X server: drop DISPLAY before anything runs (ctest
// also runs these with DISPLAY unset).
inline const bool kDisplayDropped = [] {
  unsetenv("DISPLAY");
  unsetenv("WAYLAND_DISPLAY");
  return true;
}();

struct Hsv {
  double h = 0, s = 0, v = 0;  // h in degrees, s and v in [0, 1]
};

inline Hsv hsv(const std::uint8_t* p) {
  const double r = p[0] / 255.0, g = p[1] / 255.0, b = p[2] / 255.0;
  const double mx = std::max({r, g, b}), mn = std::min({r, g, b}), d = mx - mn;
  Hsv out;
  out.v = mx;
  out.s = mx > 0 ? d / mx : 0;
  if (d <= 0) return out;
  if (mx == r) out.h = 60.0 * std::fmod((g - b) / d, 6.0);
  else if (mx == g) out.h = 60.0 * ((b - r) / d + 2.0);
  else out.h = 60.0 * ((r - g) / d + 4.0);
  if (out.h < 0) out.h += 360.0;
  return out;
}

// Species colours (viewer/style.cpp): A blue (hue 202), B vermilion (hue 26),
// shaded and lit, so judged by hue.
inline bool is_species_a(const std::uint8_t* p) {
  const Hsv c = hsv(p);
  return c.s > 0.35 && c.v > 0.15 && c.h > 185 && c.h < 225;
}
inline bool is_species_b(const std::uint8_t* p) {
  const Hsv c = hsv(p);
  return c.s > 0.35 && c.v > 0.15 && c.h > 12 && c.h < 42;
}
// The plate: a light neutral grey (not the white background, not the dark outline or text).
inline bool is_plate(const std::uint8_t* p) {
  const Hsv c = hsv(p);
  return c.s < 0.10 && c.v > 0.40 && c.v < 0.92;
}
inline bool is_white(const std::uint8_t* p) { return p[0] > 245 && p[1] > 245 && p[2] > 245; }

// Pixels in the rectangle [x0, x1) x [y0, y1) (fractions of the image; y from the top) for which pred holds.
template <class Pred>
std::size_t count_pixels(const viewer::Image& img, Pred pred, double x0 = 0, double y0 = 0, double x1 = 1,
                         double y1 = 1) {
  std::size_t n = 0;
  const int X0 = static_cast<int>(x0 * img.width), X1 = static_cast<int>(x1 * img.width);
  const int Y0 = static_cast<int>(y0 * img.height), Y1 = static_cast<int>(y1 * img.height);
  for (int y = Y0; y < Y1; ++y)
    for (int x = X0; x < X1; ++x) n += pred(img.at(x, y)) ? 1 : 0;
  return n;
}

// Mean row (from the top) of pixels for which pred holds, in a column band; -1 when none.
template <class Pred>
double mean_row(const viewer::Image& img, Pred pred, double x0, double x1) {
  double sum = 0;
  std::size_t n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = static_cast<int>(x0 * img.width); x < static_cast<int>(x1 * img.width); ++x)
      if (pred(img.at(x, y))) {
        sum += y;
        ++n;
      }
  return n ? sum / static_cast<double>(n) : -1.0;
}

// The top row of the lowest horizontal band of rows in which pred holds for
// at least `coverage` of the pixels of the column band [x0, x1); -1 when
// there is none. Finds the plate: a surface across the box, at its bottom.
template <class Pred>
int top_of_lowest_band(const viewer::Image& img, Pred pred, double x0, double x1, double coverage) {
  const int X0 = static_cast<int>(x0 * img.width), X1 = static_cast<int>(x1 * img.width);
  auto covered = [&](int y) {
    int n = 0;
    for (int x = X0; x < X1; ++x) n += pred(img.at(x, y)) ? 1 : 0;
    return n >= coverage * (X1 - X0);
  };
  int y = img.height - 1;
  while (y >= 0 && !covered(y)) --y;
  if (y < 0) return -1;
  while (y > 0 && covered(y - 1)) --y;
  return y;
}

// Pixels within `tol` (per channel) of an RGB colour.
inline auto near_color(std::array<unsigned char, 3> c, int tol = 40) {
  return [c, tol](const std::uint8_t* p) {
    return std::abs(p[0] - c[0]) <= tol && std::abs(p[1] - c[1]) <= tol && std::abs(p[2] - c[2]) <= tol;
  };
}

inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A PDF that a reader can open: the header, a cross-reference table and the end marker.
inline bool looks_like_pdf(const std::filesystem::path& file) {
  const std::string s = read_text(file);
  if (s.rfind("%PDF-", 0) != 0) return false;
  const std::size_t eof = s.rfind("%%EOF");
  return eof != std::string::npos && eof + 16 >= s.size() && s.find("startxref") != std::string::npos &&
         s.find("xref") != std::string::npos;
}

}  // namespace granmix::test
