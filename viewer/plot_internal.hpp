// What fill_chart (plot.cpp) hands to PanelChart's layout (plot_layout.cpp):
// the panel's points as drawn, its axes' ranges and ticks. Private to the two.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "plot.hpp"

class vtkPlot;
class vtkViewport;

namespace granmix::viewer {

// The points of a curve that can be drawn on the panel's axes.
struct Cleaned {
  std::vector<double> x, y, lo, hi;
  bool has_error = false;
};

struct Tick {
  double at = 0.0;     // in axis units (log10 of the value on a log axis)
  std::string label;   // markup; empty: an unlabelled tick
};

// Sizes in points that the layout turns into pixels (pt pixels per point).
struct PanelStyle {
  double pt = 1.0;  // pixels per point
  double tick_font = 8.0, label_font = 9.0, title_font = 9.0, legend_font = 8.0, note_font = 7.5;
  double line_width = 1.4;   // a curve of width 1
  double marker = 5.6;       // a marker's diameter
  double tick_length = 3.0;
  double pad = 3.0;          // between texts, and around the panel
  double clearance = 1.5;    // kept free between the legend and any data
  int px(double points) const { return static_cast<int>(std::lround(points * pt)); }
};

struct PanelChart::State {
  Panel panel;
  std::vector<Cleaned> cleaned;  // one per panel.curves entry
  PanelStyle style;
  std::array<double, 2> x_range{0, 1}, y_range{0, 1};  // axis units
  std::vector<Tick> x_ticks, y_ticks;
  std::vector<vtkPlot*> data_plots;  // every plot fill_chart added (owned by the chart)
  Layers layers = Layers::all;
  vtkViewport* viewport = nullptr;  // not owned: the renderer that holds the chart
  // The last layout.
  Box plot, legend;
  bool legend_inside = true;
  std::vector<Box> texts;
};

}  // namespace granmix::viewer
