#include "scene.hpp"

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCommand.h>
#include <vtkCoordinate.h>
#include <vtkCellArray.h>
#include <vtkCubeSource.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkLightKit.h>
#include <vtkLookupTable.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkOutlineSource.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkContext2D.h>
#include <vtkContextActor.h>
#include <vtkContextItem.h>
#include <vtkContextScene.h>
#include <vtkObjectFactory.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "rich_text.hpp"
#include "sphere_mapper.hpp"
#include "style.hpp"

namespace granmix::viewer {
namespace {

double to_unit(unsigned char c) { return c / 255.0; }

// Number text without trailing zeros ("0.1", "1", "2.5e-05").
std::string short_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

double mass_of(const SceneInfo& info, std::uint8_t a) {
  return a < info.masses.size() ? info.masses[a] : 1.0;
}

double scalar_of(const Snapshot& s, const SceneInfo& info, ColorMode mode, std::size_t i) {
  const double* v = &s.velocity[3 * i];
  switch (mode) {
    case ColorMode::speed: return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    case ColorMode::height: return s.position[3 * i + 2];
    case ColorMode::kinetic_energy:
      return 0.5 * mass_of(info, s.species[i]) * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    case ColorMode::spin: {
      if (s.angular_velocity.size() != s.velocity.size()) return 0.0;
      const double* w = &s.angular_velocity[3 * i];
      return std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    }
    case ColorMode::species: break;
  }
  return 0.0;
}

std::string color_title(ColorMode mode) {
  using style::greek;
  switch (mode) {
    case ColorMode::speed: return "speed |v|";
    case ColorMode::height: return "height z / " + greek("sigma");
    case ColorMode::kinetic_energy: return "m v\xc2\xb2 / 2";
    case ColorMode::spin: return "spin |" + greek("omega") + "|";
    case ColorMode::species: break;
  }
  return "";
}

// printf format for the colour bar's tick labels (the decimals of the step).
std::string tick_format(double lo, double hi) {
  const auto ticks = style::nice_ticks(lo, hi);
  std::size_t decimals = 0;
  for (const auto& t : ticks) {
    const std::size_t dot = t.second.find('.');
    if (dot != std::string::npos) decimals = std::max(decimals, t.second.size() - dot - 1);
  }
  return "%." + std::to_string(decimals) + "f";
}

// The caption: lines of markup (rich_text.hpp: z_b, e_{AA} as subscripts),
// each laid out at the scene's font size and drawn from the top left.
class CaptionItem : public vtkContextItem {
 public:
  static CaptionItem* New();
  vtkTypeMacro(CaptionItem, vtkContextItem)
  bool Paint(vtkContext2D* painter) override {
    for (std::size_t k = 0; k < lines.size(); ++k)
      rich::draw(painter, lines[k],
                 {x, top - static_cast<double>(k) * line_px, rich::HAlign::left, rich::VAlign::top});
    return true;
  }
  // Lays the lines out at font_px; returns the widest one's width in pixels.
  double lay_out(int font_px) {
    lines.clear();
    double widest = 0.0;
    std::size_t start = 0;
    while (!text.empty() && start <= text.size()) {
      const std::size_t end = std::min(text.find('\n', start), text.size());
      lines.push_back(rich::layout(text.substr(start, end - start), font_px));
      widest = std::max(widest, lines.back().width);
      start = end + 1;
    }
    return widest;
  }
  std::string text;  // '\n' between lines
  std::vector<rich::Layout> lines;
  double x = 0.0, top = 0.0, line_px = 0.0;  // pixels, y up
};
vtkStandardNewMacro(CaptionItem);

// Where the j-th drawn particle goes in the arrays: particle j in the slot
// of its class j mod 16, classes one after another. Any first part of the
// arrays is then every 16th particle, plus every 16th from the next offset,
// ...: an even sample of the particles whatever their order (the engine's
// come in blocks of one species), so that drawing a first part is a level
// of detail.
class InterleavedOrder {
 public:
  explicit InterleavedOrder(std::size_t count) {
    for (std::size_t r = 0, at = 0; r < kClasses; ++r) {
      first_[r] = at;
      at += (count + kClasses - 1 - r) / kClasses;
    }
  }
  std::size_t slot(std::size_t j) const { return first_[j % kClasses] + j / kClasses; }

 private:
  static constexpr std::size_t kClasses = 16;
  std::array<std::size_t, kClasses> first_{};
};

// Which particles are drawn: the species shown, inside the slab if there is one.
class ParticleFilter {
 public:
  ParticleFilter(const Snapshot& s, const SceneOptions& options, const std::array<double, 3>& box)
      : s_(s), options_(options), filtering_(!options.species_visible.empty() || options.slab) {
    const int axis = std::clamp(options.slab_axis, 0, 2);
    axis_ = static_cast<std::size_t>(axis);
    centre_ = options.slab_center * box[axis_];
    half_width_ = 0.5 * options.slab_width * box[axis_];
    count_ = s.species.size();
    if (filtering_) {
      count_ = 0;
      for (std::size_t i = 0; i < s.species.size(); ++i) count_ += passes(i) ? 1 : 0;
    }
  }
  bool operator()(std::size_t i) const { return !filtering_ || passes(i); }
  std::size_t count() const { return count_; }

 private:
  bool passes(std::size_t i) const {
    const std::uint8_t a = s_.species[i];
    const std::vector<bool>& shown = options_.species_visible;
    if (!shown.empty() && a < shown.size() && !shown[a]) return false;
    return !options_.slab || std::abs(s_.position[3 * i + axis_] - centre_) <= half_width_;
  }
  const Snapshot& s_;
  const SceneOptions& options_;
  bool filtering_;
  std::size_t axis_ = 0, count_ = 0;
  double centre_ = 0.0, half_width_ = 0.0;
};

// The colours: by species, or the colour map over [lo, hi] of a quantity
// (the options' fixed range, else the snapshot's own).
struct ColorScale {
  bool by_species = true;
  double lo = 0.0, hi = 1.0;
  style::Rgb color(double value) const { return style::colormap((value - lo) * (hi > lo ? 1.0 / (hi - lo) : 0.0)); }
};

ColorScale color_scale(const Snapshot& s, const SceneInfo& info, const SceneOptions& options) {
  ColorScale scale;
  scale.by_species = options.color == ColorMode::species;
  scale.lo = options.color_min;
  scale.hi = options.color_max;
  if (!scale.by_species && !(scale.hi > scale.lo)) {
    const auto r = auto_color_range(s, info, options.color);
    scale.lo = r[0];
    scale.hi = r[1];
  }
  return scale;
}

}  // namespace

const std::vector<ColorModeName>& color_modes() {
  static const std::vector<ColorModeName> modes{
      {"species", "species", ColorMode::species},
      {"speed", "speed |v|", ColorMode::speed},
      {"height", "height z", ColorMode::height},
      {"energy", "kinetic energy m v^2/2", ColorMode::kinetic_energy},
      {"spin", "spin |omega|", ColorMode::spin},
  };
  return modes;
}

std::optional<ColorMode> color_mode_named(const std::string& name) {
  if (name == "kinetic-energy" || name == "kinetic_energy") return ColorMode::kinetic_energy;
  for (const ColorModeName& m : color_modes())
    if (name == m.name) return m.mode;
  return std::nullopt;
}

std::string color_mode_list() {
  const auto& modes = color_modes();
  std::string text;
  for (std::size_t k = 0; k < modes.size(); ++k)
    text += std::string(k == 0 ? "" : k + 1 == modes.size() ? " or " : ", ") + modes[k].name;
  return text;
}

const char* color_mode_name(ColorMode mode) {
  for (const ColorModeName& m : color_modes())
    if (m.mode == mode) return m.name;
  return "";
}

bool needs_rotation(ColorMode mode) { return mode == ColorMode::spin; }

std::array<unsigned char, 3> species_color(std::size_t a) { return style::species(a); }

std::array<double, 2> auto_color_range(const Snapshot& s, const SceneInfo& info, ColorMode mode) {
  if (mode == ColorMode::height) return {0.0, s.box[2] > 0.0 ? s.box[2] : 1.0};
  if (mode == ColorMode::species) return {0.0, 1.0};
  std::vector<double> values(s.species.size());
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = scalar_of(s, info, mode, i);
  double hi = quantile(std::move(values), 0.99);
  if (!(hi > 0.0)) hi = 1.0;
  return {0.0, hi};
}

struct Scene::Impl {
  vtkNew<vtkRenderer> renderer;

  // Particles.
  vtkNew<vtkPolyData> particles;
  vtkNew<vtkPoints> points;
  vtkNew<vtkUnsignedCharArray> colors;
  vtkNew<vtkFloatArray> radius;
  vtkNew<SphereImpostorMapper> sphere_mapper;
  std::size_t verts_for = static_cast<std::size_t>(-1);
  vtkNew<vtkActor> particle_actor;

  // Plate and box.
  vtkNew<vtkCubeSource> plate;
  vtkNew<vtkActor> plate_actor;
  vtkNew<vtkOutlineSource> outline;
  vtkNew<vtkActor> outline_actor;

  // Text.
  vtkNew<vtkContextActor> caption_actor;
  vtkNew<CaptionItem> caption;
  struct LegendEntry {
    vtkSmartPointer<vtkTextActor> mark, text;
  };
  std::vector<LegendEntry> legend;
  bool legend_visible = true;
  vtkNew<vtkLookupTable> lut;
  vtkNew<vtkScalarBarActor> color_bar;
  vtkNew<vtkTextActor> title_probe;  // measures the colour bar's title (never drawn)

  std::array<double, 3> box{1.0, 1.0, 1.0};
  bool have_box = false;
  double floor = -0.8;  // lowest point of the plate's travel (camera framing)
  CameraPreset preset = CameraPreset::reset;
  bool fit_pending = true;
  double top_band = 0.15, right_band = 0.0;  // reserved for text, normalised
  double pending_orbit = 0.0;  // orbit() before the first fit
  std::size_t drawn = 0;

  vtkNew<vtkCallbackCommand> on_start;

  Impl() {
    renderer->SetBackground(1.0, 1.0, 1.0);
    // No FXAA: in an OSMesa context it turns everything but the 2-D text black.
    // Anti-aliasing comes from the render window's multisampling instead.
    renderer->UseFXAAOff();
    {
      vtkNew<vtkLightKit> lights;
      lights->SetKeyLightIntensity(0.85);
      lights->AddLightsToRenderer(renderer);
    }

    particles->SetPoints(points);
    colors->SetName("colors");
    colors->SetNumberOfComponents(3);
    radius->SetName("radius");
    particles->GetPointData()->SetScalars(colors);
    particles->GetPointData()->AddArray(radius);
    sphere_mapper->set_radius_array("radius");
    sphere_mapper->SetInputData(particles);
    sphere_mapper->SetColorModeToDirectScalars();
    sphere_mapper->SetScalarModeToUsePointData();
    sphere_mapper->ScalarVisibilityOn();
    particle_actor->SetMapper(sphere_mapper);
    vtkProperty* pp = particle_actor->GetProperty();
    pp->SetAmbient(0.12);
    pp->SetDiffuse(0.85);
    pp->SetSpecular(0.35);
    pp->SetSpecularPower(40.0);
    renderer->AddActor(particle_actor);

    vtkNew<vtkPolyDataMapper> plate_mapper;
    plate_mapper->SetInputConnection(plate->GetOutputPort());
    plate_actor->SetMapper(plate_mapper);
    vtkProperty* plp = plate_actor->GetProperty();
    plp->SetColor(to_unit(style::kPlate[0]), to_unit(style::kPlate[1]), to_unit(style::kPlate[2]));
    plp->SetAmbient(0.45);
    plp->SetDiffuse(0.55);
    plp->SetSpecular(0.1);
    renderer->AddActor(plate_actor);

    vtkNew<vtkPolyDataMapper> outline_mapper;
    outline_mapper->SetInputConnection(outline->GetOutputPort());
    outline_actor->SetMapper(outline_mapper);
    vtkProperty* op = outline_actor->GetProperty();
    op->SetColor(to_unit(style::kOutline[0]), to_unit(style::kOutline[1]), to_unit(style::kOutline[2]));
    op->SetLighting(false);
    op->SetLineWidth(2.0f);
    renderer->AddActor(outline_actor);

    caption_actor->GetScene()->AddItem(caption);
    renderer->AddActor(caption_actor);

    lut->SetNumberOfTableValues(256);
    for (int i = 0; i < 256; ++i) {
      const style::Rgb c = style::colormap(i / 255.0);
      lut->SetTableValue(i, to_unit(c[0]), to_unit(c[1]), to_unit(c[2]), 1.0);
    }
    lut->SetRange(0.0, 1.0);
    lut->Build();
    color_bar->SetLookupTable(lut);
    color_bar->SetNumberOfLabels(5);
    color_bar->SetOrientationToVertical();
    color_bar->SetUnconstrainedFontSize(true);
    color_bar->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    color_bar->SetPosition(0.90, 0.12);
    color_bar->SetPosition2(0.08, 0.70);
    color_bar->SetVisibility(false);
    renderer->AddActor2D(color_bar);

    on_start->SetClientData(this);
    on_start->SetCallback([](vtkObject*, unsigned long, void* self, void*) { static_cast<Impl*>(self)->layout(); });
    renderer->AddObserver(vtkCommand::StartEvent, on_start);
    apply_box();
  }

  // A text actor's width as a fraction of the view's width w (an estimate
  // from the font size when the text cannot be measured).
  double text_width(vtkTextActor* text, int w, int font) const {
    double bbox[4] = {0, 0, 0, 0};
    text->GetBoundingBox(renderer, bbox);
    const char* input = text->GetInput();
    const double chars = input ? static_cast<double>(std::strlen(input)) : 0.0;
    return bbox[1] > bbox[0] ? (bbox[1] - bbox[0]) / w : 0.6 * font * chars / w;
  }

  // Called at the start of every render: text sizes from the viewport height,
  // the caption band at the top (caption lines, then the species legend,
  // wrapped onto more lines when it is wider than the view), the colour bar
  // far enough from the right edge for its title, the camera fit of a preset
  // below and left of them, clipping range.
  void layout() {
    const int* size = renderer->GetSize();
    const int w = std::max(1, size[0]), h = std::max(1, size[1]);
    int font = std::clamp(static_cast<int>(std::lround(h * 0.028)), 11, 64);
    const double mx = 0.018 * h / w, my = 0.018;  // margins, normalised
    // A caption wider than a narrow view: smaller text (for the legend too).
    const double caption_w = caption->lay_out(font) / w, room = 1.0 - 2.0 * mx;
    if (caption_w > room) {
      font = std::max(8, static_cast<int>(font * room / caption_w));
      caption->lay_out(font);
    }
    const double line = 1.4 * font / h;
    caption->x = mx * w;
    caption->top = (1.0 - my) * h;
    caption->line_px = line * h;
    const auto caption_lines = static_cast<double>(caption->lines.size());
    double x = mx;
    double y = 1.0 - my - caption_lines * line - (caption_lines > 0 ? 0.25 * line : 0.0);
    double legend_lines = legend_visible && !legend.empty() ? 1.0 : 0.0;
    for (std::size_t a = 0; a < legend.size(); ++a) {
      LegendEntry& e = legend[a];
      style::apply_font(e.mark->GetTextProperty(), font);
      const style::Rgb c = style::species(a);
      e.mark->GetTextProperty()->SetColor(to_unit(c[0]), to_unit(c[1]), to_unit(c[2]));
      e.mark->GetTextProperty()->SetVerticalJustificationToTop();
      style::apply_font(e.text->GetTextProperty(), font);
      e.text->GetTextProperty()->SetVerticalJustificationToTop();
      const double text_w = text_width(e.text, w, font);
      const double mark_w = 1.25 * font / w;
      if (a > 0 && x + mark_w + text_w > 1.0 - mx) {  // the next line
        x = mx;
        y -= line;
        if (legend_visible) legend_lines += 1.0;
      }
      e.mark->SetPosition(x, y);
      x += mark_w;
      e.text->SetPosition(x, y);
      x += text_w + 2.0 * font / w;
      e.mark->SetVisibility(legend_visible);
      e.text->SetVisibility(legend_visible);
    }
    top_band = my + (caption_lines + legend_lines) * line + (caption_lines + legend_lines > 0 ? 0.6 * line : 0.0);
    style::apply_font(color_bar->GetTitleTextProperty(), font);
    // Numbers only, in VTK's own Arial: the bar's label actors do not take a font file.
    style::apply_font(color_bar->GetLabelTextProperty(), static_cast<int>(font * 0.85));
    color_bar->GetLabelTextProperty()->SetFontFamilyToArial();
    color_bar->SetBarRatio(0.3);
    // The title is centred over the bar's frame: keep all of it inside the view.
    constexpr double kBarWidth = 0.10;
    style::apply_font(title_probe->GetTextProperty(), font);
    title_probe->SetInput(color_bar->GetTitle() ? color_bar->GetTitle() : "");
    const double title_w = text_width(title_probe, w, font);
    const double bar_x = std::min(0.885, 1.0 - mx - 0.5 * std::max(title_w, kBarWidth) - 0.5 * kBarWidth);
    color_bar->SetPosition(bar_x, 0.10);
    color_bar->SetPosition2(kBarWidth, std::max(0.3, 0.88 - top_band));
    right_band = color_bar->GetVisibility() ? 1.0 - bar_x + 0.045 : 0.0;
    if (fit_pending) {
      fit_camera(static_cast<double>(w) / h);
      fit_pending = false;
      if (pending_orbit != 0.0) {
        turn_about_vertical(pending_orbit);
        pending_orbit = 0.0;
      }
    }
    renderer->ResetCameraClippingRange();
  }

  // A turntable turn: the camera's position, focal point and view-up rotate
  // rigidly about the vertical line through the box's centre, so the plate
  // stays below and the view never rolls. (vtkCamera::Azimuth turns about the
  // view-up, which is tilted off z whenever the camera looks down on the box:
  // repeated turns then tumble the view.)
  void turn_about_vertical(double degrees) {
    vtkCamera* cam = renderer->GetActiveCamera();
    const double a = degrees * M_PI / 180.0, c = std::cos(a), s = std::sin(a);
    const double cx = 0.5 * box[0], cy = 0.5 * box[1];
    const auto turn_point = [&](const double* from, double* to) {
      const double dx = from[0] - cx, dy = from[1] - cy;
      to[0] = cx + c * dx - s * dy;
      to[1] = cy + s * dx + c * dy;
      to[2] = from[2];
    };
    double position[3], focal[3];
    turn_point(cam->GetPosition(), position);
    turn_point(cam->GetFocalPoint(), focal);
    const double* u = cam->GetViewUp();
    const double up[3] = {c * u[0] - s * u[1], s * u[0] + c * u[1], u[2]};
    cam->SetPosition(position);
    cam->SetFocalPoint(focal);
    cam->SetViewUp(up);
  }

  void apply_box() {
    outline->SetBounds(0.0, box[0], 0.0, box[1], 0.0, box[2]);
  }

  // Frames the box (from the lowest point of the plate to the lid) in the
  // part of the viewport below the caption band and left of the colour bar:
  // sets the view direction, then scales and shifts until the projected
  // corners fill that area.
  void fit_camera(double aspect) {
    vtkCamera* cam = renderer->GetActiveCamera();
    const double zlo = std::min(0.0, floor);
    const double lo[3] = {0.0, 0.0, zlo}, hi[3] = {box[0], box[1], box[2]};
    const double c[3] = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
    const double diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                  (hi[2] - lo[2]) * (hi[2] - lo[2]));
    // Direction from the focal point to the camera, and the view up.
    double d[3] = {0, -1, 0}, up[3] = {0, 0, 1};
    bool parallel = true;
    switch (preset) {
      case CameraPreset::front: break;
      case CameraPreset::side: d[0] = 1; d[1] = 0; break;
      case CameraPreset::top: d[1] = 0; d[2] = 1; up[1] = 1; up[2] = 0; break;
      case CameraPreset::reset: {
        // A three-quarter view from the front left, a little above.
        parallel = false;
        const double az = -35.0 * M_PI / 180.0, el = 22.0 * M_PI / 180.0;
        d[0] = std::cos(el) * std::sin(az);
        d[1] = -std::cos(el) * std::cos(az);
        d[2] = std::sin(el);
        break;
      }
    }
    cam->SetParallelProjection(parallel);
    cam->SetViewAngle(30.0);
    double dist = 2.0 * diag;
    double f[3] = {c[0], c[1], c[2]};
    cam->SetParallelScale(0.5 * diag);
    // The free area in normalised device coordinates ([-1, 1] both ways).
    const double bottom = 0.035, side = 0.03;
    const double avail_h = std::max(0.2, 1.0 - top_band - bottom), avail_w = std::max(0.2, 1.0 - right_band - 2 * side);
    const double want_cx = 2.0 * (side + 0.5 * avail_w) - 1.0, want_cy = 2.0 * (bottom + 0.5 * avail_h) - 1.0;
    for (int iter = 0; iter < 4; ++iter) {
      cam->SetFocalPoint(f);
      cam->SetPosition(f[0] + d[0] * dist, f[1] + d[1] * dist, f[2] + d[2] * dist);
      cam->SetViewUp(up);
      cam->OrthogonalizeViewUp();
      cam->SetClippingRange(0.01 * dist, 4.0 * dist + diag);
      vtkMatrix4x4* m = cam->GetCompositeProjectionTransformMatrix(aspect, -1.0, 1.0);
      double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
      for (int k = 0; k < 8; ++k) {
        const double p[4] = {(k & 1) ? hi[0] : lo[0], (k & 2) ? hi[1] : lo[1], (k & 4) ? hi[2] : lo[2], 1.0};
        double q[4];
        m->MultiplyPoint(p, q);
        if (q[3] <= 0.0) continue;
        x0 = std::min(x0, q[0] / q[3]);
        x1 = std::max(x1, q[0] / q[3]);
        y0 = std::min(y0, q[1] / q[3]);
        y1 = std::max(y1, q[1] / q[3]);
      }
      if (!(x1 > x0 && y1 > y0)) break;
      // Scale: the projected size goes as the parallel scale, or about as 1/distance.
      const double s = std::max((x1 - x0) / (2.0 * avail_w), (y1 - y0) / (2.0 * avail_h)) * 1.02;
      // Shift: NDC offsets to world units on the focal plane.
      const double half_h = parallel ? cam->GetParallelScale() : dist * std::tan(0.5 * 30.0 * M_PI / 180.0);
      const double dx = (0.5 * (x0 + x1) - want_cx) * half_h * aspect, dy = (0.5 * (y0 + y1) - want_cy) * half_h;
      double right[3];
      const double* vu = cam->GetViewUp();
      const double* dop = cam->GetDirectionOfProjection();
      right[0] = dop[1] * vu[2] - dop[2] * vu[1];
      right[1] = dop[2] * vu[0] - dop[0] * vu[2];
      right[2] = dop[0] * vu[1] - dop[1] * vu[0];
      for (int k = 0; k < 3; ++k) f[k] += dx * right[k] + dy * vu[k];
      if (parallel) cam->SetParallelScale(cam->GetParallelScale() * s);
      else dist *= s;
    }
    cam->SetFocalPoint(f);
    cam->SetPosition(f[0] + d[0] * dist, f[1] + d[1] * dist, f[2] + d[2] * dist);
    cam->SetViewUp(up);
    cam->OrthogonalizeViewUp();
    renderer->ResetCameraClippingRange();
  }

  // The box (a new one is framed again) and the plate at its height; the
  // framing reaches the lowest point of the plate's travel.
  void place_box_and_plate(const Snapshot& s, const SceneInfo& info) {
    const bool box_changed = !have_box || s.box != box;
    if (s.box[0] > 0.0 && s.box[1] > 0.0 && s.box[2] > 0.0) box = s.box;
    have_box = true;
    if (box_changed) {
      apply_box();
      fit_pending = true;
    }
    const double thickness = std::max(0.8, 0.02 * std::max(box[0], box[2]));
    const double lowest = info.plate ? -(std::abs(info.plate_amplitude) + thickness) : 0.0;
    if (lowest != floor) {
      floor = lowest;
      fit_pending = true;
    }
    plate->SetBounds(0.0, box[0], 0.0, box[1], s.plate_height - thickness, s.plate_height);
    plate_actor->SetVisibility(info.plate);
  }

  // The particles `keep` lets through, in the interleaved order, with their
  // radii and colours.
  void fill_particles(const Snapshot& s, const SceneInfo& info, const SceneOptions& options,
                      const ParticleFilter& keep, const ColorScale& scale) {
    const std::size_t n = s.species.size(), count = keep.count();
    points->SetDataTypeToFloat();
    points->SetNumberOfPoints(static_cast<vtkIdType>(count));
    colors->SetNumberOfTuples(static_cast<vtkIdType>(count));
    radius->SetNumberOfTuples(static_cast<vtkIdType>(count));
    auto* p = static_cast<float*>(points->GetVoidPointer(0));
    unsigned char* c = colors->GetPointer(0);
    float* r = radius->GetPointer(0);
    const InterleavedOrder order(count);
    std::size_t j = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!keep(i)) continue;
      const std::uint8_t a = s.species[i];
      const std::size_t k = order.slot(j++);
      for (int d = 0; d < 3; ++d) p[3 * k + d] = static_cast<float>(s.position[3 * i + d]);
      const double diameter = a < info.diameters.size() ? info.diameters[a] : 1.0;
      r[k] = static_cast<float>(0.5 * diameter * options.sphere_scale);
      const style::Rgb col = scale.by_species ? style::species(a) : scale.color(scalar_of(s, info, options.color, i));
      std::copy(col.begin(), col.end(), c + 3 * k);
    }
    if (verts_for != count) set_vertex_cells(count);
    points->Modified();
    colors->Modified();
    radius->Modified();
    particles->Modified();
    drawn = count;
  }

  // One vertex cell per point: the mapper draws every point, but VTK renders
  // no polydata without cells.
  void set_vertex_cells(std::size_t count) {
    vtkNew<vtkIdTypeArray> offsets, connectivity;
    offsets->SetNumberOfValues(static_cast<vtkIdType>(count + 1));
    connectivity->SetNumberOfValues(static_cast<vtkIdType>(count));
    for (vtkIdType k = 0; k < static_cast<vtkIdType>(count); ++k) {
      offsets->SetValue(k, k);
      connectivity->SetValue(k, k);
    }
    offsets->SetValue(static_cast<vtkIdType>(count), static_cast<vtkIdType>(count));
    vtkNew<vtkCellArray> verts;
    verts->SetData(offsets, connectivity);
    particles->SetVerts(verts);
    verts_for = count;
  }

  // The species legend, or the colour bar of the quantity drawn.
  void show_color_key(const SceneInfo& info, const SceneOptions& options, const ColorScale& scale) {
    set_legend(info);
    legend_visible = scale.by_species;
    color_bar->SetVisibility(!scale.by_species);
    if (scale.by_species) return;
    lut->SetRange(scale.lo, scale.hi);
    color_bar->SetTitle(color_title(options.color).c_str());
    vtkNew<vtkDoubleArray> ticks;
    for (const auto& t : style::nice_ticks(scale.lo, scale.hi)) ticks->InsertNextValue(t.first);
    color_bar->SetUseCustomLabels(true);
    color_bar->SetCustomLabels(ticks);
    color_bar->SetLabelFormat(tick_format(scale.lo, scale.hi).c_str());
  }

  void set_legend(const SceneInfo& info) {
    const std::size_t S = info.species_names.size();
    if (legend.size() != S) {
      for (LegendEntry& e : legend) {
        renderer->RemoveActor2D(e.mark);
        renderer->RemoveActor2D(e.text);
      }
      legend.clear();
      for (std::size_t a = 0; a < S; ++a) {
        LegendEntry e{vtkSmartPointer<vtkTextActor>::New(), vtkSmartPointer<vtkTextActor>::New()};
        for (vtkTextActor* t : {e.mark.Get(), e.text.Get()}) {
          t->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
          renderer->AddActor2D(t);
        }
        e.mark->SetInput(style::greek("bullet").c_str());
        legend.push_back(e);
      }
    }
    for (std::size_t a = 0; a < S; ++a) {
      std::string text = info.species_names[a];
      if (a < info.masses.size()) text += "   m = " + short_number(info.masses[a]);
      if (a < info.diameters.size()) text += ", " + style::greek("sigma") + " = " + short_number(info.diameters[a]);
      legend[a].text->SetInput(text.c_str());
    }
  }
};

Scene::Scene() : impl_(new Impl) {}
Scene::~Scene() { delete impl_; }

vtkRenderer* Scene::renderer() const { return impl_->renderer; }
std::size_t Scene::drawn_particles() const { return impl_->drawn; }
void Scene::set_level_of_detail(std::size_t max_particles) { impl_->sphere_mapper->set_max_spheres(max_particles); }

void Scene::update(const Snapshot& s, const SceneInfo& info, const SceneOptions& options) {
  Impl& m = *impl_;
  const std::size_t n = s.species.size();
  if (s.position.size() != 3 * n || s.velocity.size() != 3 * n) return;
  m.place_box_and_plate(s, info);
  const ParticleFilter keep(s, options, m.box);
  const ColorScale scale = color_scale(s, info, options);
  m.fill_particles(s, info, options, keep, scale);
  m.show_color_key(info, options, scale);
}

void Scene::set_caption(const std::string& text) { impl_->caption->text = text; }

void Scene::set_camera(CameraPreset preset) {
  impl_->preset = preset;
  impl_->fit_pending = true;
  impl_->pending_orbit = 0.0;
}

void Scene::orbit(double degrees) {
  if (impl_->fit_pending) {
    impl_->pending_orbit += degrees;
    return;
  }
  impl_->turn_about_vertical(degrees);
}

}  // namespace granmix::viewer
