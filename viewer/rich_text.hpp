// Labels with subscripts, superscripts and Greek letters, drawn on VTK's
// 2-D context. Every label the project draws (figures, the live plots,
// render captions) is written in a small markup and laid out here as runs of
// text, each with its own font size and baseline, drawn with
// vtkContext2D::DrawString (VTK 9.1 from Debian has no MathText: that needs
// matplotlib inside VTK's Python module).
//
// The markup, in the manner of TeX:
//   T_A, tau_w        a subscript of one character (or of a Greek word)
//   E_{AA}(0)         a subscript of a group
//   sigma^3, 10^{-3}  superscripts
//   tau, sigma, ...   a whole word naming a Greek letter is the letter
//                     (tau, tau_w, E(tau); not "taus" or "status")
//   \_ \^ \{ \} \\    the character itself; a backslash before a letter
//                     keeps its word from being read as Greek (escape())
//   -3, (-x           a hyphen before a digit, a point or a letter, not
//                     after a letter or digit, is the minus sign
// Without a font that has the Greek letters (DejaVu Sans), Greek words stay
// words and the minus stays a hyphen.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "style.hpp"

class vtkContext2D;
class vtkTextProperty;

namespace granmix::viewer::rich {

// One piece of a label: text with one font size and one baseline.
struct Run {
  std::string text;    // UTF-8
  double size = 1.0;   // relative to the label's font size
  double shift = 0.0;  // baseline above the label's, in units of its font size
};

// The label's runs, in order (adjacent text of one size and baseline is one run).
std::vector<Run> parse(std::string_view markup);
// `literal` (a species name, a file name) as markup that draws it unchanged.
std::string escape(std::string_view literal);
// The label as plain text for a terminal or a CSV header: "T_A / T_B",
// "tau_w" (markup without braces and backslashes, Greek left as words).
std::string plain(std::string_view markup);

// A laid-out label: each run placed along the baseline, in pixels.
struct PlacedRun {
  std::string text;
  int font_px = 0;
  double x = 0.0;        // from the label's start
  double rise = 0.0;     // baseline above the label's baseline
  double descent = 0.0;  // of the run's font, below its own baseline
};
struct Layout {
  std::vector<PlacedRun> runs;
  double width = 0.0;    // advance of the whole label
  double ascent = 0.0;   // above the baseline (font ascent, or a superscript's)
  double descent = 0.0;  // below the baseline, positive
  int font_px = 0;       // the label's font size
  double height() const { return ascent + descent; }
};

// Lays out `markup` at a font size of `font_px` pixels (at `dpi`, the
// render window's; VTK's default is 72, where a point is a pixel).
Layout layout(std::string_view markup, int font_px, int dpi = 72);

enum class HAlign { left, center, right };
// baseline: y is the baseline; bottom/top: the descent's or ascent's line;
// middle: half the height of a capital letter above the baseline (tick labels).
enum class VAlign { baseline, bottom, middle, top };

struct Placement {
  double x = 0.0, y = 0.0;  // the anchor, in the painter's pixels
  HAlign h = HAlign::left;
  VAlign v = VAlign::baseline;
  bool vertical = false;  // turned 90 degrees counter-clockwise (a y axis title)
};

// Draws `layout` in `color` (the painter's text property is changed).
// Returns the box it covers, {x0, y0, x1, y1} in pixels (y up).
// `page_origin`: the viewport's corner in the window, which a vector
// capture (GL2PS) needs for text (its lines and areas are placed by VTK);
// in PDF and PostScript the text is written as glyph outlines.
std::array<double, 4> draw(vtkContext2D* painter, const Layout& layout, const Placement& where,
                           const style::Rgb& color = style::kText, const std::array<double, 2>& page_origin = {0, 0});

// The box draw() would cover, without drawing.
std::array<double, 4> box(const Layout& layout, const Placement& where);

}  // namespace granmix::viewer::rich
