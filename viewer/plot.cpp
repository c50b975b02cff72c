#include "plot.hpp"

#include <vtkAxis.h>
#include <vtkBrush.h>
#include <vtkChartXY.h>
#include <vtkContextActor.h>
#include <vtkContextScene.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPlotArea.h>
#include <vtkPlotLine.h>
#include <vtkPlotPoints.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>
#include <vtkSmartPointer.h>
#include <vtkTable.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <limits>

#include "plot_internal.hpp"

namespace granmix::viewer {
namespace {

vtkSmartPointer<vtkDoubleArray> column(const char* name, const std::vector<double>& v) {
  auto a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetName(name);
  a->SetNumberOfValues(static_cast<vtkIdType>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) a->SetValue(static_cast<vtkIdType>(i), v[i]);
  return a;
}

vtkSmartPointer<vtkTable> table(std::initializer_list<std::pair<const char*, const std::vector<double>*>> cols) {
  auto t = vtkSmartPointer<vtkTable>::New();
  for (const auto& [name, v] : cols) t->AddColumn(column(name, *v));
  return t;
}

Cleaned clean(const Curve& c, const Panel& p) {
  Cleaned out;
  out.has_error = !c.error.empty() && c.error.size() == c.y.size();
  const std::size_t n = std::min(c.x.size(), c.y.size());
  for (std::size_t i = 0; i < n; ++i) {
    const double x = c.x[i], y = c.y[i];
    if (!std::isfinite(x) || !std::isfinite(y)) continue;
    if (p.log_x && !(x > 0.0)) continue;
    if (p.log_y && !(y > 0.0)) continue;
    out.x.push_back(x);
    out.y.push_back(y);
    if (out.has_error) {
      const double e = std::isfinite(c.error[i]) ? std::abs(c.error[i]) : 0.0;
      double lo = y - e;
      if (p.log_y && !(lo > 0.0)) lo = y;  // no lower extent below zero on a log axis
      out.lo.push_back(lo);
      out.hi.push_back(y + e);
    }
  }
  return out;
}

void set_pen(vtkPen* pen, const style::Rgb& c, double width, LineStyle ls, unsigned char alpha = 255) {
  pen->SetColor(c[0], c[1], c[2], alpha);
  pen->SetWidth(static_cast<float>(width));
  switch (ls) {
    case LineStyle::solid: pen->SetLineType(vtkPen::SOLID_LINE); break;
    case LineStyle::dashed: pen->SetLineType(vtkPen::DASH_LINE); break;
    case LineStyle::dotted: pen->SetLineType(vtkPen::DOT_LINE); break;
  }
}

std::string number_label(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return style::minus_signs(buf);
}

// A decade's label: 0.01 ... 1000 as numbers, beyond as 10^{k}.
std::string decade_label(int p) {
  if (p >= -2 && p <= 3) return number_label(std::pow(10.0, p));
  return "10^{" + std::to_string(p) + "}";
}

// Ticks of a log axis over [lo, hi]: 1, 2, 5 times the powers of ten, the
// decades labelled (and 2 and 5 too when fewer than two decades are); within
// a decade and a half, 1, 2, 5 (and 3, 7 within one) labelled; narrower than
// that, the linear axis's round ticks.
std::vector<Tick> log_ticks(double lo, double hi) {
  std::vector<Tick> out;
  const bool narrow = hi / lo < 10.0, wide = hi / lo > 30.0;
  int decades = 0;
  for (int p = static_cast<int>(std::floor(std::log10(lo))); p <= static_cast<int>(std::ceil(std::log10(hi))); ++p)
    for (int m = 1; m <= 9; ++m) {
      if (m != 1 && m != 2 && m != 5 && !(narrow && (m == 3 || m == 7))) continue;
      const double v = m * std::pow(10.0, p);
      if (v < lo * (1 - 1e-9) || v > hi * (1 + 1e-9)) continue;
      decades += m == 1 ? 1 : 0;
      out.push_back({std::log10(v), wide && m != 1 ? "" : (m == 1 ? decade_label(p) : number_label(v))});
    }
  if (wide && decades < 2)
    for (Tick& t : out)
      if (t.label.empty()) t.label = number_label(std::pow(10.0, t.at));
  if (out.size() < 3) {
    // A range narrower than 1 to 2 or so (0.17 to 0.29 gets only "0.2"):
    // the linear axis's round ticks, placed on the log scale.
    out.clear();
    for (const auto& [v, text] : style::nice_ticks(lo, hi))
      if (v > 0.0) out.push_back({std::log10(v), text});
  }
  return out;
}

// Our own round ticks on a linear axis: VTK's simple algorithm crowds them,
// its Wilkinson algorithm widens a fixed range.
std::vector<Tick> linear_ticks(double lo, double hi) {
  std::vector<Tick> out;
  for (const auto& [v, text] : style::nice_ticks(lo, hi)) out.push_back({v, text});
  return out;
}

// VTK draws the axis line, the ticks and the grid; PanelChart the labels and the title.
std::vector<Tick> style_axis(vtkAxis* axis, bool log, double lo, double hi, const PanelStyle& st) {
  axis->SetTitle("");
  axis->SetLabelsVisible(false);
  axis->SetTitleVisible(false);
  axis->SetTickLength(static_cast<float>(st.tick_length * st.pt));
  axis->SetLogScale(log);
  axis->GetPen()->SetColor(0, 0, 0, 255);
  axis->GetPen()->SetWidth(static_cast<float>(std::max(1.0, 0.75 * st.pt)));
  axis->SetGridVisible(true);
  axis->GetGridPen()->SetColor(style::kGrid[0], style::kGrid[1], style::kGrid[2], 255);
  axis->GetGridPen()->SetWidth(static_cast<float>(std::max(1.0, 0.5 * st.pt)));
  // Always a fixed range: with VTK's automatic range a log axis turns
  // logarithmic only after the plots have cached their points linearly.
  if (!(std::isfinite(lo) && std::isfinite(hi) && hi > lo)) {
    lo = log ? 0.1 : 0.0;
    hi = log ? 10.0 : 1.0;
  }
  axis->SetBehavior(vtkAxis::FIXED);
  axis->SetUnscaledRange(lo, hi);
  std::vector<Tick> ticks = log ? log_ticks(lo, hi) : linear_ticks(lo, hi);
  vtkNew<vtkDoubleArray> positions;
  for (const Tick& t : ticks) positions->InsertNextValue(t.at);
  axis->SetCustomTickPositions(positions);
  return ticks;
}

// The axis range: the panel's fixed limits where given, else the data's
// (with error bars) padded by 4% (y) or exact (x), on a log axis padded by
// a factor.
std::array<double, 2> data_range(const std::vector<Cleaned>& curves, bool x_axis, bool log, double fixed_lo,
                                 double fixed_hi) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Cleaned& c : curves) {
    const std::vector<double>& v = x_axis ? c.x : c.y;
    for (std::size_t i = 0; i < v.size(); ++i) {
      lo = std::min(lo, x_axis || !c.has_error ? v[i] : c.lo[i]);
      hi = std::max(hi, x_axis || !c.has_error ? v[i] : c.hi[i]);
    }
  }
  if (!(lo <= hi)) {
    lo = log ? 0.1 : 0.0;
    hi = log ? 10.0 : 1.0;
  }
  if (log) {
    lo = std::max(lo, 1e-300);
    if (!x_axis || lo == hi) {
      lo /= 1.15;
      hi *= 1.15;
    }
  } else {
    double pad = x_axis ? 0.0 : 0.04 * (hi - lo);
    if (hi - lo <= 0.0) pad = std::max(std::abs(hi) * 0.05, 1e-12);
    lo -= pad;
    hi += pad;
  }
  if (std::isfinite(fixed_lo) && (!log || fixed_lo > 0.0)) lo = fixed_lo;
  if (std::isfinite(fixed_hi)) hi = fixed_hi;
  if (!(hi > lo)) hi = lo + (log ? lo : 1.0);
  return {lo, hi};
}

// Error bars with caps: one segment per pair of points.
void add_error_bars(vtkChartXY* chart, const Curve& c, const Cleaned& d, double width,
                    std::vector<vtkPlot*>& plots) {
  std::vector<double> bx, by;
  const double span = d.x.size() > 1 ? (*std::max_element(d.x.begin(), d.x.end()) -
                                        *std::min_element(d.x.begin(), d.x.end()))
                                     : 1.0;
  const double cap = 0.008 * (span > 0.0 ? span : 1.0);
  for (std::size_t i = 0; i < d.x.size(); ++i) {
    if (!(d.hi[i] > d.lo[i])) continue;
    const double x = d.x[i];
    for (const auto& [x0, y0, x1, y1] :
         {std::array<double, 4>{x, d.lo[i], x, d.hi[i]}, std::array<double, 4>{x - cap, d.lo[i], x + cap, d.lo[i]},
          std::array<double, 4>{x - cap, d.hi[i], x + cap, d.hi[i]}}) {
      bx.push_back(x0);
      by.push_back(y0);
      bx.push_back(x1);
      by.push_back(y1);
    }
  }
  if (bx.empty()) return;
  auto* bars = vtkPlotLine::SafeDownCast(chart->AddPlot(vtkChart::LINE));
  bars->SetInputData(table({{"x", &bx}, {"bar", &by}}), "x", "bar");
  bars->SetPolyLine(false);
  set_pen(bars->GetPen(), c.color, width, LineStyle::solid);
  bars->SetMarkerStyle(vtkPlotPoints::NONE);
  bars->SetSelectable(false);
  plots.push_back(bars);
}

}  // namespace

void fill_chart(PanelChart* chart, const Panel& panel, double scale) {
  chart->ClearPlots();
  PanelChart::State& st = *chart->state_;
  st.panel = panel;
  st.style = PanelStyle{};
  st.style.pt = scale / 0.62;  // figure_scale(k) = 0.62 k at k pixels per point
  st.data_plots.clear();
  chart->SetTitle("");
  chart->SetShowLegend(false);
  st.cleaned.clear();
  for (const Curve& c : panel.curves) st.cleaned.push_back(clean(c, panel));
  const auto xr = data_range(st.cleaned, true, panel.log_x, panel.x_min, panel.x_max);
  const auto yr = data_range(st.cleaned, false, panel.log_y, panel.y_min, panel.y_max);
  st.x_ticks = style_axis(chart->GetAxis(vtkAxis::BOTTOM), panel.log_x, xr[0], xr[1], st.style);
  st.y_ticks = style_axis(chart->GetAxis(vtkAxis::LEFT), panel.log_y, yr[0], yr[1], st.style);
  const auto axis_units = [](const std::array<double, 2>& r, bool log) {
    return log ? std::array<double, 2>{std::log10(r[0]), std::log10(r[1])} : r;
  };
  st.x_range = axis_units(xr, panel.log_x);
  st.y_range = axis_units(yr, panel.log_y);

  const double lw = st.style.line_width * st.style.pt;
  // Bands first, so that every line is drawn over every band.
  for (std::size_t k = 0; k < panel.curves.size(); ++k) {
    const Curve& c = panel.curves[k];
    const Cleaned& d = st.cleaned[k];
    if (c.markers || !d.has_error || d.x.size() < 2) continue;
    auto* area = vtkPlotArea::SafeDownCast(chart->AddPlot(vtkChart::AREA));
    area->SetInputData(table({{"x", &d.x}, {"lo", &d.lo}, {"hi", &d.hi}}));
    area->SetInputArray(0, "x");
    area->SetInputArray(1, "lo");
    area->SetInputArray(2, "hi");
    area->GetBrush()->SetColor(c.color[0], c.color[1], c.color[2], 60);
    area->GetPen()->SetLineType(vtkPen::NO_PEN);
    area->SetSelectable(false);
    st.data_plots.push_back(area);
  }
  for (std::size_t k = 0; k < panel.curves.size(); ++k) {
    const Curve& c = panel.curves[k];
    const Cleaned& d = st.cleaned[k];
    if (d.x.empty()) continue;
    // a line through a single point would draw nothing (and VTK warns about
    // it): the point is shown as a marker instead
    if (c.markers || d.x.size() < 2) {
      if (d.has_error) add_error_bars(chart, c, d, std::max(1.0, 0.7 * lw), st.data_plots);
      auto* pts = vtkPlotPoints::SafeDownCast(chart->AddPlot(vtkChart::POINTS));
      pts->SetInputData(table({{"x", &d.x}, {"y", &d.y}}), "x", "y");
      pts->SetColor(c.color[0], c.color[1], c.color[2], 255);
      pts->SetMarkerStyle(vtkPlotPoints::CIRCLE);
      pts->SetMarkerSize(static_cast<float>(st.style.marker * st.style.pt * c.width));
      pts->SetWidth(static_cast<float>(lw * c.width));
      st.data_plots.push_back(pts);
    } else {
      auto* line = vtkPlotLine::SafeDownCast(chart->AddPlot(vtkChart::LINE));
      line->SetInputData(table({{"x", &d.x}, {"y", &d.y}}), "x", "y");
      set_pen(line->GetPen(), c.color, lw * c.width, c.line);
      line->SetMarkerStyle(vtkPlotPoints::NONE);
      st.data_plots.push_back(line);
    }
  }
  for (vtkPlot* p : st.data_plots) p->SetLegendVisibility(false);
  // VTK draws no axes (nor grid) while no plot is visible: an undrawn line
  // across the range keeps them for a panel without data, or with its data
  // hidden (PanelChart::Layers).
  const std::vector<double> frame_x{xr[0], xr[1]}, frame_y{yr[0], yr[1]};
  auto* frame = vtkPlotLine::SafeDownCast(chart->AddPlot(vtkChart::LINE));
  frame->SetInputData(table({{"x", &frame_x}, {"y", &frame_y}}), "x", "y");
  frame->GetPen()->SetLineType(vtkPen::NO_PEN);
  frame->SetMarkerStyle(vtkPlotPoints::NONE);
  frame->SetLegendVisibility(false);
  frame->SetSelectable(false);
  chart->RecalculateBounds();
}

struct FigureView::Impl {
  vtkSmartPointer<vtkRenderer> page;
  std::vector<vtkSmartPointer<vtkRenderer>> renderers;
  std::vector<vtkSmartPointer<PanelChart>> charts;
};

FigureView::FigureView() : impl_(std::make_unique<Impl>()) {}
FigureView::~FigureView() = default;

std::size_t FigureView::panels() const { return impl_->charts.size(); }
PanelChart* FigureView::chart(std::size_t k) const { return impl_->charts.at(k); }
vtkRenderer* FigureView::renderer(std::size_t k) const { return impl_->renderers.at(k); }

int columns_at_width(const Figure& figure, double width_pt) {
  constexpr double kNarrowestPanelPt = 160.0;
  const int fits = std::max(1, static_cast<int>(std::floor(width_pt / kNarrowestPanelPt)));
  return std::clamp(std::min(figure.columns, fits), 1, std::max(1, static_cast<int>(figure.panels.size())));
}

std::array<int, 2> print_size_pt(const Figure& figure, double width_pt) {
  const int cols = columns_at_width(figure, width_pt);
  const int rows = std::max(1, static_cast<int>((figure.panels.size() + cols - 1) / cols));
  const double panel_w = width_pt / cols;
  return {static_cast<int>(std::lround(width_pt)), static_cast<int>(std::lround(rows * 0.75 * panel_w))};
}

double figure_scale(double pixels_per_point) { return 0.62 * pixels_per_point; }

void FigureView::show(vtkRenderWindow* window, const Figure& figure, double scale) {
  // RemoveRenderer (not clearing the collection) releases their OpenGL resources.
  std::vector<vtkRenderer*> old;
  vtkRendererCollection* all = window->GetRenderers();
  all->InitTraversal();
  while (vtkRenderer* r = all->GetNextItem()) old.push_back(r);
  for (vtkRenderer* r : old) window->RemoveRenderer(r);
  impl_->renderers.clear();
  impl_->charts.clear();
  const int cols = std::max(1, figure.columns);
  const int rows = std::max(1, figure.rows());
  // A white page under the panels (an empty cell of the grid stays white).
  auto page = vtkSmartPointer<vtkRenderer>::New();
  page->SetBackground(1.0, 1.0, 1.0);
  page->InteractiveOff();
  window->AddRenderer(page);
  impl_->page = page;
  for (std::size_t k = 0; k < figure.panels.size(); ++k) {
    const int r = static_cast<int>(k) / cols, c = static_cast<int>(k) % cols;
    auto renderer = vtkSmartPointer<vtkRenderer>::New();
    renderer->SetBackground(1.0, 1.0, 1.0);
    renderer->SetViewport(static_cast<double>(c) / cols, 1.0 - static_cast<double>(r + 1) / rows,
                          static_cast<double>(c + 1) / cols, 1.0 - static_cast<double>(r) / rows);
    auto chart = vtkSmartPointer<PanelChart>::New();
    fill_chart(chart, figure.panels[k], scale);
    chart->set_viewport(renderer);
    vtkNew<vtkContextActor> actor;
    actor->GetScene()->AddItem(chart);
    renderer->AddActor(actor);
    window->AddRenderer(renderer);
    impl_->renderers.push_back(renderer);
    impl_->charts.push_back(chart);
  }
}

}  // namespace granmix::viewer
