// Plots as plain data (Panel, Figure) and their drawing with VTK's charts
// (a PanelChart, a vtkChartXY, in a vtkContextActor, one renderer per
// panel). Shared by the live charts (charts.hpp) and `granmix figures`;
// knows nothing of windows or contexts, so either render context draws them
// and GL2PS exports them as vector files.
//
// VTK draws the plot area (curves, bands, axes, ticks, grid); PanelChart
// draws every text itself (rich_text.hpp: T_A, tau_w as real subscripts and
// Greek) and lays the panel out: padding between titles, tick labels and
// axes, and a legend where it covers no data point, curve or band (else
// above the plot area).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <vtkChartXY.h>

#include "style.hpp"

class vtkContext2D;
class vtkRenderWindow;
class vtkRenderer;
class vtkViewport;

namespace granmix::viewer {

enum class LineStyle { solid, dashed, dotted };

// Every text (labels, titles, legend entries, notes) is markup: rich_text.hpp.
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
  std::string data_name{};  // its name in a figure's table when not its label (an unlabelled fit)
};

// The corner the legend goes to when it is free of data; it moves elsewhere
// in the plot area otherwise, or above it.
enum class LegendCorner { top_right, top_left, bottom_left, bottom_right, none };

struct Panel {
  std::string title;  // above the plot, e.g. "(a) e = 0.80, species A"
  std::string note;   // a smaller line under the title ("mixes systems: ...")
  std::string x_label, y_label;
  bool log_x = false, log_y = false;  // log axes drop points <= 0
  // Fixed axis ranges; NaN: from the data.
  double x_min = NAN, x_max = NAN, y_min = NAN, y_max = NAN;
  std::vector<Curve> curves;
  LegendCorner legend = LegendCorner::top_right;
  // What the curves' `error` is, for a figure's table: "stderr", or e.g.
  // "spread" for a band of one standard deviation over the particles.
  std::string error_name = "stderr";
};

struct Figure {
  std::string name;  // file stem, e.g. "fig1_energy_semilog"
  int columns = 1;
  std::vector<Panel> panels;  // row-major, top row first
  int rows() const { return columns > 0 ? static_cast<int>((panels.size() + columns - 1) / columns) : 0; }
};

// A rectangle in a chart's pixels, y up (VTK's): x0 <= x1, y0 <= y1.
struct Box {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return !(x1 > x0 && y1 > y0); }
  bool overlaps(const Box& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
};

// A vtkChartXY that draws its panel's texts and lays the panel out itself
// (see the top of this file). Filled by fill_chart().
class PanelChart : public vtkChartXY {
 public:
  static PanelChart* New();
  vtkTypeMacro(PanelChart, vtkChartXY)
  bool Paint(vtkContext2D* painter) override;

  // What Paint draws: everything, or (for tests that read back which pixels
  // an element covers) the axes with the data only, the legend only, or neither.
  enum class Layers { all, data, legend, axes };
  void set_layers(Layers layers);
  // The renderer whose viewport the chart fills: a vector capture needs its
  // corner in the window to place text (FigureView sets it).
  void set_viewport(vtkViewport* viewport);
  // Where the last Paint put them, in the chart's pixels.
  Box plot_box() const;
  Box legend_box() const;       // empty without a legend
  bool legend_inside() const;   // in the plot area (else above it)
  std::vector<Box> text_boxes() const;  // titles, axis titles, tick labels, note

  struct State;
 protected:
  PanelChart();
  ~PanelChart() override;

 private:
  PanelChart(const PanelChart&) = delete;
  void operator=(const PanelChart&) = delete;
  friend void fill_chart(PanelChart*, const Panel&, double);
  std::unique_ptr<State> state_;
};

// Fills `chart` with `panel` (its previous plots are removed). `scale`
// multiplies fonts, line widths and markers: 1 suits a panel about 450
// pixels high (figure_scale() gives it for print).
void fill_chart(PanelChart* chart, const Panel& panel, double scale);

// Journal widths in points (1/72 inch): a column of a two-column journal
// (246 pt, 8.68 cm: APS's PRE and PRL) and the full page width (510 pt).
inline constexpr double kSingleColumnPt = 246.0;
inline constexpr double kDoubleColumnPt = 510.0;
// The columns of panels a figure gets at `width_pt`: its own, fewer when a
// panel would be narrower than 160 pt (two panels in a single column stack).
int columns_at_width(const Figure& figure, double width_pt);
// The size of a figure on paper at `width_pt` (with columns_at_width's
// columns), in points: panels 3/4 as high as wide. Draw it at k pixels per
// point for a PNG (k = dpi / 72) and at 1 for a vector file; fonts and
// lines follow k.
std::array<int, 2> print_size_pt(const Figure& figure, double width_pt = kSingleColumnPt);
// fill_chart's scale for a figure drawn at `pixels_per_point`: tick labels
// and legends of 8 pt, axis and panel titles of 9 pt, 1.4 pt lines.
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
  PanelChart* chart(std::size_t panel) const;
  vtkRenderer* renderer(std::size_t panel) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace granmix::viewer
