#include "glyph_outlines.hpp"

#include <vtkFloatArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkOpenGLGL2PSHelper.h>
#include <vtkPath.h>
#include <vtkPoints.h>
#include <vtkTextProperty.h>
#include <vtkTextRenderer.h>
#include <vtkUnicodeString.h>

#include <gl2ps.h>

#include <cstdio>
#include <string>

namespace granmix::viewer {
namespace {

// A path's outline in PDF's or PostScript's operators, from (x0, y0):
// lines, and quadratic (conic) segments raised to cubic ones (a quadratic
// from p0 over c to p1 is the cubic p0, p0 + 2/3 (c - p0), p1 + 2/3 (c - p1), p1).
std::string outline_ops(vtkPath* path, double x0, double y0, bool pdf) {
  vtkPoints* points = path->GetPoints();
  vtkIntArray* codes = path->GetCodes();
  std::string out;
  char buf[160];
  double cx = 0, cy = 0;  // the current point
  const vtkIdType n = codes->GetNumberOfTuples();
  const char* move = pdf ? "m" : "moveto";
  const char* line = pdf ? "l" : "lineto";
  const char* curve = pdf ? "c" : "curveto";
  for (vtkIdType i = 0; i < n; ++i) {
    double p[3];
    points->GetPoint(i, p);
    const double x = x0 + p[0], y = y0 + p[1];
    switch (codes->GetValue(i)) {
      case vtkPath::MOVE_TO:
        if (i > 0) out += pdf ? "h\n" : "closepath\n";
        std::snprintf(buf, sizeof buf, "%.2f %.2f %s\n", x, y, move);
        cx = x;
        cy = y;
        break;
      case vtkPath::LINE_TO:
        std::snprintf(buf, sizeof buf, "%.2f %.2f %s\n", x, y, line);
        cx = x;
        cy = y;
        break;
      case vtkPath::CONIC_CURVE: {
        if (i + 1 >= n) return out;
        double q[3];
        points->GetPoint(++i, q);
        const double ex = x0 + q[0], ey = y0 + q[1];
        std::snprintf(buf, sizeof buf, "%.2f %.2f %.2f %.2f %.2f %.2f %s\n", cx + 2.0 / 3.0 * (x - cx),
                      cy + 2.0 / 3.0 * (y - cy), ex + 2.0 / 3.0 * (x - ex), ey + 2.0 / 3.0 * (y - ey), ex, ey, curve);
        cx = ex;
        cy = ey;
        break;
      }
      case vtkPath::CUBIC_CURVE: {
        if (i + 2 >= n) return out;
        double q[3], r[3];
        points->GetPoint(++i, q);
        points->GetPoint(++i, r);
        std::snprintf(buf, sizeof buf, "%.2f %.2f %.2f %.2f %.2f %.2f %s\n", x, y, x0 + q[0], y0 + q[1], x0 + r[0],
                      y0 + r[1], curve);
        cx = x0 + r[0];
        cy = y0 + r[1];
        break;
      }
      default:
        continue;
    }
    out += buf;
  }
  if (n > 0) out += pdf ? "h\n" : "closepath\n";
  return out;
}

}  // namespace

bool glyph_outlines_wanted() {
  vtkOpenGLGL2PSHelper* helper = vtkOpenGLGL2PSHelper::GetInstance();
  if (!helper || helper->GetActiveState() != vtkOpenGLGL2PSHelper::Capture) return false;
  const GLint format = gl2psGetFileFormat();
  return format == GL2PS_PDF || format == GL2PS_PS || format == GL2PS_EPS;
}

void draw_glyph_outlines(vtkTextProperty* tprop, const std::string& utf8, double x, double y, int dpi) {
  vtkTextRenderer* tren = vtkTextRenderer::GetInstance();
  if (!tren || utf8.empty()) return;
  vtkNew<vtkPath> path;
  // The vtkUnicodeString overload: VTK 9.1's UTF-8 one drops non-ASCII glyphs.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
  if (!tren->StringToPath(tprop, vtkUnicodeString::from_utf8(utf8), path, dpi)) return;
#pragma GCC diagnostic pop
  const bool pdf = gl2psGetFileFormat() == GL2PS_PDF;
  double rgb[3];
  tprop->GetColor(rgb);
  char colour[96];
  std::snprintf(colour, sizeof colour, pdf ? "%.3f %.3f %.3f rg\n" : "%.3f %.3f %.3f setrgbcolor\n", rgb[0], rgb[1],
                rgb[2]);
  const std::string ops = (pdf ? "q\n" : "gsave\n") + std::string(colour) + outline_ops(path, x, y, pdf) +
                          (pdf ? "f\nQ\n" : "fill\ngrestore\n");
  GL2PSvertex at{};
  at.xyz[0] = static_cast<float>(x);
  at.xyz[1] = static_cast<float>(y);
  gl2psForceRasterPos(&at);
  gl2psSpecial(gl2psGetFileFormat(), ops.c_str());
}

}  // namespace granmix::viewer
