// PanelChart: the layout of a panel (margins from the sizes of its texts, a
// legend where it covers no data) and the drawing of its texts and legend.
// The curves, axes, ticks and grid are vtkChartXY's, filled by fill_chart
// (plot.cpp) and placed on the plot area computed here (AXES_TO_RECT).
#include <vtkBrush.h>
#include <vtkContext2D.h>
#include <vtkContextScene.h>
#include <vtkObjectFactory.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkRect.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkViewport.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "plot.hpp"
#include "plot_internal.hpp"
#include "rich_text.hpp"

namespace granmix::viewer {

vtkStandardNewMacro(PanelChart);

PanelChart::PanelChart() : state_(std::make_unique<State>()) {}
PanelChart::~PanelChart() = default;

void PanelChart::set_layers(Layers layers) { state_->layers = layers; }
void PanelChart::set_viewport(vtkViewport* viewport) { state_->viewport = viewport; }
Box PanelChart::plot_box() const { return state_->plot; }
Box PanelChart::legend_box() const { return state_->legend; }
bool PanelChart::legend_inside() const { return state_->legend_inside; }
std::vector<Box> PanelChart::text_boxes() const { return state_->texts; }

namespace {

Box to_box(const std::array<double, 4>& b) { return Box{b[0], b[1], b[2], b[3]}; }

// The panel's texts, laid out at their sizes.
struct Texts {
  rich::Layout title, note, x_label, y_label;
  std::vector<rich::Layout> x_ticks, y_ticks;
  std::vector<rich::Layout> entries;   // legend, in curve order
  std::vector<std::size_t> entry_curve;
};

Texts lay_out(const PanelChart::State& st, int dpi) {
  const PanelStyle& s = st.style;
  const Panel& p = st.panel;
  Texts t;
  t.title = rich::layout(p.title, s.px(s.title_font), dpi);
  t.note = rich::layout(p.note, s.px(s.note_font), dpi);
  t.x_label = rich::layout(p.x_label, s.px(s.label_font), dpi);
  t.y_label = rich::layout(p.y_label, s.px(s.label_font), dpi);
  for (const Tick& k : st.x_ticks) t.x_ticks.push_back(rich::layout(k.label, s.px(s.tick_font), dpi));
  for (const Tick& k : st.y_ticks) t.y_ticks.push_back(rich::layout(k.label, s.px(s.tick_font), dpi));
  if (p.legend != LegendCorner::none)
    for (std::size_t c = 0; c < p.curves.size(); ++c)
      if (!p.curves[c].label.empty() && !st.cleaned[c].x.empty()) {
        t.entries.push_back(rich::layout(p.curves[c].label, s.px(s.legend_font), dpi));
        t.entry_curve.push_back(c);
      }
  return t;
}

// The legend's geometry: entry rows of a sample and a label.
struct LegendGeometry {
  double sample = 0, gap = 0, pad = 0, row = 0, row_gap = 0, spacing = 0;
  double width = 0, height = 0;  // of the box inside the plot area
};

LegendGeometry legend_geometry(const PanelStyle& s, const Texts& t) {
  LegendGeometry g;
  g.sample = 16 * s.pt;
  g.gap = 4 * s.pt;
  g.pad = 3 * s.pt;
  g.row_gap = 1.0 * s.pt;
  g.spacing = 9 * s.pt;  // between entries side by side (above the plot)
  double text_w = 0, text_h = 0;
  for (const rich::Layout& e : t.entries) {
    text_w = std::max(text_w, e.width);
    text_h = std::max(text_h, e.height());
  }
  g.row = std::max(text_h, s.marker * s.pt + 2 * s.pt);
  const auto n = static_cast<double>(t.entries.size());
  g.width = 2 * g.pad + g.sample + g.gap + text_w;
  g.height = 2 * g.pad + n * g.row + std::max(0.0, n - 1) * g.row_gap;
  return g;
}

// Entries side by side in rows across `width` (above the plot): the x of
// each entry from the left and its row.
struct Flow {
  std::vector<double> x;
  std::vector<int> row;
  int rows = 0;
};
Flow flow(const Texts& t, const LegendGeometry& g, double width) {
  Flow f;
  double x = 0;
  int row = 0;
  for (const rich::Layout& e : t.entries) {
    const double w = g.sample + g.gap + e.width;
    if (x > 0 && x + w > width) {
      x = 0;
      ++row;
    }
    f.x.push_back(x);
    f.row.push_back(row);
    x += w + g.spacing;
  }
  f.rows = t.entries.empty() ? 0 : row + 1;
  return f;
}

double flow_height(const Flow& f, const LegendGeometry& g) {
  return f.rows == 0 ? 0.0 : f.rows * g.row + (f.rows - 1) * g.row_gap;
}

// The plot area for a chart of W x H pixels, from its texts' sizes.
Box plot_area(const PanelStyle& s, const Texts& t, double W, double H, double legend_above) {
  const double pad = s.pad * s.pt, tick_gap = (s.tick_length + 1.5) * s.pt;
  double y_tick_w = 0, x_tick_h = 0, y_tick_h = 0;
  for (const rich::Layout& l : t.y_ticks) {
    y_tick_w = std::max(y_tick_w, l.width);
    y_tick_h = std::max(y_tick_h, l.height());
  }
  for (const rich::Layout& l : t.x_ticks) x_tick_h = std::max(x_tick_h, l.height());
  const double right_overhang = t.x_ticks.empty() ? 0.0 : 0.5 * t.x_ticks.back().width;
  Box b;
  b.x0 = pad + (t.y_label.runs.empty() ? 0 : t.y_label.height() + pad) + y_tick_w + tick_gap;
  b.y0 = pad + (t.x_label.runs.empty() ? 0 : t.x_label.height() + pad) + x_tick_h + tick_gap;
  b.x1 = W - pad - std::max(right_overhang, pad);
  double top = pad + 0.5 * y_tick_h;
  if (!t.title.runs.empty()) top += t.title.height() + pad;
  if (!t.note.runs.empty()) top += t.note.height() + pad;
  if (legend_above > 0) top += legend_above + pad;
  b.y1 = H - top;
  if (b.x1 < b.x0 + 10) b.x1 = b.x0 + 10;
  if (b.y1 < b.y0 + 10) b.y1 = b.y0 + 10;
  return b;
}

// Which cells of the plot area the data cover, on a grid of `cell` pixels,
// with a count table for the number of covered cells in any rectangle.
class Coverage {
 public:
  Coverage(const Box& plot, double cell)
      : plot_(plot), cell_(cell),
        w_(std::max(1, static_cast<int>(std::ceil((plot.x1 - plot.x0) / cell)))),
        h_(std::max(1, static_cast<int>(std::ceil((plot.y1 - plot.y0) / cell)))),
        on_(static_cast<std::size_t>(w_ * h_), 0) {}

  // A disc of radius r around (x, y) (pixels), as the square that holds it.
  void disc(double x, double y, double r) { fill(x - r, y - r, x + r, y + r); }
  void segment(double xa, double ya, double xb, double yb, double r) {
    const double len = std::hypot(xb - xa, yb - ya);
    const int n = std::max(1, static_cast<int>(std::ceil(len / (0.5 * cell_))));
    if (n > 100000) return;  // a segment far outside the plot (clipped points)
    for (int k = 0; k <= n; ++k) disc(xa + (xb - xa) * k / n, ya + (yb - ya) * k / n, r);
  }
  // The area between two curves sampled at xa and xb.
  void band(double xa, double loa, double hia, double xb, double lob, double hib, double r) {
    const int n = std::max(1, static_cast<int>(std::ceil(std::abs(xb - xa) / (0.5 * cell_))));
    if (n > 100000) return;
    for (int k = 0; k <= n; ++k) {
      const double f = static_cast<double>(k) / n;
      const double x = xa + (xb - xa) * f, lo = loa + (lob - loa) * f, hi = hia + (hib - hia) * f;
      fill(x - r, std::min(lo, hi) - r, x + r, std::max(lo, hi) + r);
    }
  }
  void finish() {
    sum_.assign(static_cast<std::size_t>((w_ + 1) * (h_ + 1)), 0);
    for (int j = 0; j < h_; ++j)
      for (int i = 0; i < w_; ++i)
        at(i + 1, j + 1) = on_[static_cast<std::size_t>(j * w_ + i)] + at(i, j + 1) + at(i + 1, j) - at(i, j);
  }
  // Covered cells that the box touches.
  int covered(const Box& b) const {
    const int i0 = std::max(0, col(b.x0)), i1 = std::min(w_ - 1, col(b.x1));
    const int j0 = std::max(0, row(b.y0)), j1 = std::min(h_ - 1, row(b.y1));
    if (i1 < i0 || j1 < j0) return 0;
    return cat(i1 + 1, j1 + 1) - cat(i0, j1 + 1) - cat(i1 + 1, j0) + cat(i0, j0);
  }

 private:
  // Marks the cells that the rectangle [x0, x1] x [y0, y1] (pixels) touches.
  void fill(double x0, double y0, double x1, double y1) {
    for (int j = std::max(0, row(y0)); j <= std::min(h_ - 1, row(y1)); ++j)
      for (int i = std::max(0, col(x0)); i <= std::min(w_ - 1, col(x1)); ++i) on_[static_cast<std::size_t>(j * w_ + i)] = 1;
  }
  int col(double x) const { return static_cast<int>(std::floor((x - plot_.x0) / cell_)); }
  int row(double y) const { return static_cast<int>(std::floor((y - plot_.y0) / cell_)); }
  int& at(int i, int j) { return sum_[static_cast<std::size_t>(j * (w_ + 1) + i)]; }
  int cat(int i, int j) const { return sum_[static_cast<std::size_t>(j * (w_ + 1) + i)]; }
  Box plot_;
  double cell_;
  int w_, h_;
  std::vector<unsigned char> on_;
  std::vector<int> sum_;
};

// From axis units to the chart's pixels.
struct Mapping {
  Box plot;
  std::array<double, 2> xr, yr;
  bool log_x, log_y;
  double x(double v) const {
    const double u = log_x ? std::log10(v) : v;
    return plot.x0 + (u - xr[0]) / (xr[1] - xr[0]) * (plot.x1 - plot.x0);
  }
  double y(double v) const {
    const double u = log_y ? std::log10(v) : v;
    return plot.y0 + (u - yr[0]) / (yr[1] - yr[0]) * (plot.y1 - plot.y0);
  }
};

// Everything the data draw, widened by the clearance kept around a legend.
Coverage data_coverage(const PanelChart::State& st, const Mapping& m) {
  const PanelStyle& s = st.style;
  Coverage cov(m.plot, std::max(1.0, s.pt));
  const double clear = s.clearance * s.pt;
  for (std::size_t k = 0; k < st.cleaned.size(); ++k) {
    const Cleaned& d = st.cleaned[k];
    const Curve& c = st.panel.curves[k];
    const std::size_t n = d.x.size();
    const bool markers = c.markers || n < 2;
    if (d.has_error && !markers)
      for (std::size_t i = 0; i + 1 < n; ++i)
        cov.band(m.x(d.x[i]), m.y(d.lo[i]), m.y(d.hi[i]), m.x(d.x[i + 1]), m.y(d.lo[i + 1]), m.y(d.hi[i + 1]), clear);
    if (markers) {
      const double r = 0.5 * s.marker * s.pt * c.width + clear;
      for (std::size_t i = 0; i < n; ++i) {
        cov.disc(m.x(d.x[i]), m.y(d.y[i]), r);
        if (d.has_error) cov.segment(m.x(d.x[i]), m.y(d.lo[i]), m.x(d.x[i]), m.y(d.hi[i]), r * 0.6);
      }
    } else {
      const double r = 0.5 * s.line_width * s.pt * c.width + clear;
      for (std::size_t i = 0; i + 1 < n; ++i) cov.segment(m.x(d.x[i]), m.y(d.y[i]), m.x(d.x[i + 1]), m.y(d.y[i + 1]), r);
    }
  }
  cov.finish();
  return cov;
}

// The free place for a w x h legend nearest a corner of the plot area (the
// panel's own corner first), or an empty box when every place covers data.
Box free_place(const Coverage& cov, const Box& plot, double w, double h, double inset, LegendCorner preferred,
               double step) {
  const double x_lo = plot.x0 + inset, x_hi = plot.x1 - inset - w;
  const double y_lo = plot.y0 + inset, y_hi = plot.y1 - inset - h;
  if (x_hi < x_lo || y_hi < y_lo) return {};
  // Corners in the order tried: top right, top left, bottom right, bottom left.
  const std::array<std::array<double, 2>, 4> corners{
      {{x_hi, y_hi}, {x_lo, y_hi}, {x_hi, y_lo}, {x_lo, y_lo}}};
  const std::array<LegendCorner, 4> names{LegendCorner::top_right, LegendCorner::top_left,
                                          LegendCorner::bottom_right, LegendCorner::bottom_left};
  const double diag = std::hypot(plot.x1 - plot.x0, plot.y1 - plot.y0);
  double best = std::numeric_limits<double>::infinity();
  Box found;
  const auto consider = [&](double x, double y) {
    const Box b{x, y, x + w, y + h};
    if (cov.covered(b) != 0) return;
    double score = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < corners.size(); ++k) {
      // The panel's corner first, then the others in order; then nearness.
      const double order = names[k] == preferred ? 0.0 : 0.01 * static_cast<double>(k + 1);
      score = std::min(score, std::hypot(x - corners[k][0], y - corners[k][1]) / diag + order);
    }
    if (score < best) {
      best = score;
      found = b;
    }
  };
  for (double y = y_lo; y <= y_hi + 1e-9; y += step)
    for (double x = x_lo; x <= x_hi + 1e-9; x += step) consider(x, y);
  for (const auto& [x, y] : corners) consider(x, y);  // exactly in the corners too
  return found;
}

void draw_sample(vtkContext2D* painter, const Curve& c, const Cleaned& d, const PanelStyle& s, double x0, double x1,
                 double y) {
  const auto [r, g, b] = c.color;
  const bool markers = c.markers || d.x.size() < 2;
  vtkPen* pen = painter->GetPen();
  vtkBrush* brush = painter->GetBrush();
  if (d.has_error && !markers) {  // the band behind the line
    brush->SetColor(r, g, b, 60);
    pen->SetLineType(vtkPen::NO_PEN);
    painter->DrawRect(static_cast<float>(x0), static_cast<float>(y - 2.5 * s.pt), static_cast<float>(x1 - x0),
                      static_cast<float>(5 * s.pt));
  }
  pen->SetColor(r, g, b, 255);
  pen->SetLineType(vtkPen::SOLID_LINE);
  if (markers) {
    const double rad = 0.5 * s.marker * s.pt * c.width, xm = 0.5 * (x0 + x1);
    pen->SetWidth(static_cast<float>(std::max(1.0, 0.7 * s.line_width * s.pt)));
    if (d.has_error) painter->DrawLine(static_cast<float>(xm), static_cast<float>(y - 2 * rad), static_cast<float>(xm),
                                       static_cast<float>(y + 2 * rad));
    brush->SetColor(r, g, b, 255);
    painter->DrawEllipse(static_cast<float>(xm), static_cast<float>(y), static_cast<float>(rad), static_cast<float>(rad));
    return;
  }
  pen->SetWidth(static_cast<float>(s.line_width * s.pt * c.width));
  if (c.line == LineStyle::dashed) pen->SetLineType(vtkPen::DASH_LINE);
  if (c.line == LineStyle::dotted) pen->SetLineType(vtkPen::DOT_LINE);
  painter->DrawLine(static_cast<float>(x0), static_cast<float>(y), static_cast<float>(x1), static_cast<float>(y));
  pen->SetLineType(vtkPen::SOLID_LINE);
}

// Where the legend goes: inside the plot area where it covers no data,
// else above it, across the whole width of the chart in rows (an entry
// wider than that gets a smaller font, to 6 pt). Sets st.legend and
// st.legend_inside, and returns the plot area that leaves room for it.
Box place_legend(PanelChart::State& st, Texts& t, const LegendGeometry& lg, double W, double H, int dpi, Flow& above) {
  const PanelStyle& s = st.style;
  const double pad = s.pad * s.pt;
  Box plot = plot_area(s, t, W, H, 0.0);
  st.legend = {};
  st.legend_inside = true;
  if (t.entries.empty()) return plot;
  const Mapping m{plot, st.x_range, st.y_range, st.panel.log_x, st.panel.log_y};
  st.legend = free_place(data_coverage(st, m), plot, lg.width, lg.height, pad, st.panel.legend, 2 * s.pt);
  if (!st.legend.empty()) return plot;
  st.legend_inside = false;
  double widest = 0;
  for (const rich::Layout& e : t.entries) widest = std::max(widest, lg.sample + lg.gap + e.width);
  if (widest > W - 2 * pad) {
    const int px = std::max(s.px(6.0), static_cast<int>(s.px(s.legend_font) * (W - 2 * pad) / widest));
    for (std::size_t e = 0; e < t.entries.size(); ++e)
      t.entries[e] = rich::layout(st.panel.curves[t.entry_curve[e]].label, px, dpi);
  }
  above = flow(t, lg, W - 2 * pad);
  plot = plot_area(s, t, W, H, flow_height(above, lg));
  st.legend = Box{pad, plot.y1 + pad, W - pad, plot.y1 + pad + flow_height(above, lg)};
  return plot;
}

// Draws a text and returns its box (TextDrawer: rich::draw at the chart's
// origin in the window).
using TextDrawer = std::function<Box(const rich::Layout&, const rich::Placement&)>;

// The tick labels (an x label that would touch the one before it is left
// out), the axis titles, the title and the note; their boxes in st.texts.
void draw_texts(PanelChart::State& st, const Texts& t, const Box& plot, double H, const TextDrawer& text) {
  const PanelStyle& s = st.style;
  const double pad = s.pad * s.pt;
  st.texts.clear();
  const Mapping m{plot, st.x_range, st.y_range, false, false};  // ticks are in axis units already
  const double tick_gap = (s.tick_length + 1.5) * s.pt;
  double last_x1 = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < t.x_ticks.size(); ++k) {
    if (t.x_ticks[k].runs.empty()) continue;
    const rich::Placement where{m.x(st.x_ticks[k].at), plot.y0 - tick_gap, rich::HAlign::center, rich::VAlign::top};
    const Box b = to_box(rich::box(t.x_ticks[k], where));
    if (b.x0 < last_x1 + pad) continue;  // would touch the label before it
    last_x1 = b.x1;
    st.texts.push_back(text(t.x_ticks[k], where));
  }
  for (std::size_t k = 0; k < t.y_ticks.size(); ++k) {
    if (t.y_ticks[k].runs.empty()) continue;
    const rich::Placement where{plot.x0 - tick_gap, m.y(st.y_ticks[k].at), rich::HAlign::right, rich::VAlign::middle};
    st.texts.push_back(text(t.y_ticks[k], where));
  }
  const double mid_x = 0.5 * (plot.x0 + plot.x1), mid_y = 0.5 * (plot.y0 + plot.y1);
  if (!t.x_label.runs.empty())
    st.texts.push_back(text(t.x_label, {mid_x, pad, rich::HAlign::center, rich::VAlign::bottom}));
  if (!t.y_label.runs.empty())
    st.texts.push_back(text(t.y_label, {pad, mid_y, rich::HAlign::center, rich::VAlign::top, true}));
  double top = H - pad;
  if (!t.title.runs.empty()) {
    const Box b = text(t.title, {mid_x, top, rich::HAlign::center, rich::VAlign::top});
    st.texts.push_back(b);
    top = b.y0 - pad;
  }
  if (!t.note.runs.empty())
    st.texts.push_back(text(t.note, {mid_x, top, rich::HAlign::center, rich::VAlign::top}));
}

// The legend's frame (inside the plot area only) and its entries.
void draw_legend(vtkContext2D* painter, const PanelChart::State& st, const Texts& t, const LegendGeometry& lg,
                 const Flow& above, const TextDrawer& text) {
  const PanelStyle& s = st.style;
  const Box& b = st.legend;
  if (st.legend_inside) {
    painter->GetBrush()->SetColor(255, 255, 255, 235);
    painter->GetPen()->SetColor(190, 190, 190, 255);
    painter->GetPen()->SetWidth(static_cast<float>(std::max(1.0, 0.5 * s.pt)));
    painter->GetPen()->SetLineType(vtkPen::SOLID_LINE);
    painter->DrawRect(static_cast<float>(b.x0), static_cast<float>(b.y0), static_cast<float>(b.x1 - b.x0),
                      static_cast<float>(b.y1 - b.y0));
  }
  for (std::size_t e = 0; e < t.entries.size(); ++e) {
    double x = 0, y_top = 0;
    if (st.legend_inside) {
      x = b.x0 + lg.pad;
      y_top = b.y1 - lg.pad - static_cast<double>(e) * (lg.row + lg.row_gap);
    } else {
      x = b.x0 + above.x[e];
      y_top = b.y1 - above.row[e] * (lg.row + lg.row_gap);
    }
    const double y_mid = y_top - 0.5 * lg.row;
    const std::size_t c = t.entry_curve[e];
    draw_sample(painter, st.panel.curves[c], st.cleaned[c], s, x, x + lg.sample, y_mid);
    text(t.entries[e], {x + lg.sample + lg.gap, y_mid, rich::HAlign::left, rich::VAlign::middle});
  }
}

}  // namespace

bool PanelChart::Paint(vtkContext2D* painter) {
  State& st = *state_;
  vtkContextScene* scene = GetScene();
  const double W = scene ? scene->GetSceneWidth() : Geometry[0];
  const double H = scene ? scene->GetSceneHeight() : Geometry[1];
  int dpi = 72;
  if (scene && scene->GetRenderer() && scene->GetRenderer()->GetRenderWindow())
    dpi = scene->GetRenderer()->GetRenderWindow()->GetDPI();
  Texts t = lay_out(st, dpi);
  const LegendGeometry lg = legend_geometry(st.style, t);
  Flow above;
  const Box plot = place_legend(st, t, lg, W, H, dpi, above);
  st.plot = plot;
  SetLayoutStrategy(vtkChart::AXES_TO_RECT);
  SetSize(vtkRectf(static_cast<float>(plot.x0), static_cast<float>(plot.y0), static_cast<float>(plot.x1 - plot.x0),
                   static_cast<float>(plot.y1 - plot.y0)));
  const bool data = st.layers == Layers::all || st.layers == Layers::data;
  const bool legend = st.layers == Layers::all || st.layers == Layers::legend;
  for (vtkPlot* p : st.data_plots) p->SetVisible(data);
  const bool painted = vtkChartXY::Paint(painter);
  std::array<double, 2> origin{0.0, 0.0};
  if (st.viewport) origin = {static_cast<double>(st.viewport->GetOrigin()[0]), static_cast<double>(st.viewport->GetOrigin()[1])};
  const TextDrawer text = [&](const rich::Layout& l, const rich::Placement& where) {
    return to_box(rich::draw(painter, l, where, style::kText, origin));
  };
  draw_texts(st, t, plot, H, text);
  if (legend && !t.entries.empty()) draw_legend(painter, st, t, lg, above, text);
  return painted;
}

}  // namespace granmix::viewer
