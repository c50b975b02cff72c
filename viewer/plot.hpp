// Plots as plain data (Panel, Figure) and their drawing with VTK's charts
// (vtkChartXY in a vtkContextActor, one renderer per panel). Shared by the
// live charts (charts.hpp) and `granmix figures`; knows nothing of windows
// or contexts, so either render context draws them and GL2PS exports them
// as vector files.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "style.hpp"

class vtkChartXY;
class vtkRenderWindow;
class vtkRenderer;

namespace granmix::viewer {

enum class LineStyle { solid, dashed, dotted };

struct Curve {
  std::string label;          // legend entry; empty: not in the legend
  std::vector<double> x, y;   // NaN points are left out
  // Empty, or one standard error per point: a shaded band around a line, or
  // error bars on markers.
  std::vector<double> error;
  style::Rgb color{0, 0, 0};
  LineStyle line = LineStyle::solid;
  bool markers = false;  // circles (with error bars) instead of a line
  double width = 1.0;    // line width relative to the panel's standard
};

enum class LegendCorner { top_right, top_left, bottom_left, bottom_right, none };

struct Panel {
  std::string title;  // above the plot, e.g. "(a) e = 0.80, species A"
  std::string x_label, y_label;
  bool log_x = false, log_y = false;  // log axes drop points <= 0
  // Fixed axis ranges; NaN: from the data.
  double x_min = NAN, x_max = NAN, y_min = NAN, y_max = NAN;
  std::vector<Curve> curves;
  LegendCorner legend = LegendCorner::top_right;
};

struct Figure {
  std::string name;  // file stem, e.g. "fig1_energy_semilog"
  int columns = 1;
  std::vector<Panel> panels;  // row-major, top row first
  int rows() const { return columns > 0 ? static_cast<int>((panels.size() + columns - 1) / columns) : 0; }
};

// Fills `chart` with `panel` (its previous plots are removed). `scale`
// multiplies fonts, line widths and markers: 1 suits a panel about 450
// pixels high.
void fill_chart(vtkChartXY* chart, const Panel& panel, double scale);

// The size of a figure on paper, in points (1/72 inch): 400 x 300 for one
// panel, 340 x 270 per panel on a grid. Draw it at k pixels per point for a
// PNG (k = dpi / 72) and at 1 for a vector file; fonts and lines follow k.
std::array<int, 2> print_size_pt(const Figure& figure);
// fill_chart's scale for a figure drawn at `pixels_per_point`: tick labels
// of about 9 pt, axis titles of 10.5 pt, 1.4 pt lines.
double figure_scale(double pixels_per_point);

// A Figure drawn into a render window: one renderer per panel on a grid of
// viewports, each holding a chart. show() replaces what the window showed.
class FigureView {
 public:
  FigureView();
  ~FigureView();
  FigureView(const FigureView&) = delete;
  FigureView& operator=(const FigureView&) = delete;
  // Removes every renderer the window had; `scale` as in fill_chart.
  void show(vtkRenderWindow* window, const Figure& figure, double scale);
  std::size_t panels() const;
  vtkChartXY* chart(std::size_t panel) const;
  vtkRenderer* renderer(std::size_t panel) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace granmix::viewer
