#include "gl2ps_page.hpp"

#include <vtkNew.h>
#include <vtkOpenGLGL2PSHelper.h>
#include <vtkRenderWindow.h>

#include <gl2ps.h>

#include <cstdio>
#include <string>

namespace granmix::viewer {
namespace {

// The helper's state that VTK sets only from its own exporter (protected
// members): reached through pointers to members named in a derived class,
// which the language allows. The capture protocol is the one
// vtkOpenGLGL2PSHelper.h describes: set the instance, draw with the state
// Capture, and every vectorisable prop hands GL2PS its primitives.
struct HelperState : vtkOpenGLGL2PSHelper {
  static constexpr auto active_state = &HelperState::ActiveState;
  static constexpr auto text_as_path = &HelperState::TextAsPath;
  static constexpr auto render_window = &HelperState::RenderWindow;
  static constexpr auto point_size_factor = &HelperState::PointSizeFactor;
  static constexpr auto line_width_factor = &HelperState::LineWidthFactor;
};

GLint gl2ps_format(VectorFormat f) {
  switch (f) {
    case VectorFormat::pdf: return GL2PS_PDF;
    case VectorFormat::svg: return GL2PS_SVG;
    case VectorFormat::eps: return GL2PS_EPS;
    case VectorFormat::ps: return GL2PS_PS;
  }
  return GL2PS_PDF;
}

}  // namespace

bool write_gl2ps_page(vtkRenderWindow* window, const std::filesystem::path& file, VectorFormat format,
                      const char* title) {
  FILE* out = std::fopen(file.c_str(), "wb");
  if (!out) return false;
  vtkNew<vtkOpenGLGL2PSHelper> helper;
  vtkOpenGLGL2PSHelper::SetInstance(helper);
  // Text that VTK draws itself (none in a figure; rich_text draws ours)
  // as outlines where GL2PS's text would lose glyphs.
  helper.Get()->*HelperState::text_as_path = format != VectorFormat::svg;
  helper.Get()->*HelperState::render_window = window;
  helper.Get()->*HelperState::point_size_factor = 1.0f;
  helper.Get()->*HelperState::line_width_factor = 1.0f;
  const int* size = window->GetSize();
  GLint viewport[4] = {0, 0, size[0], size[1]};
  // No GL2PS_DRAW_BACKGROUND and no background image: a transparent page.
  // No sorting: a chart is flat, and the primitives in the order drawn put
  // the legend's box over the grid and its text over the box (a BSP sort of
  // primitives at one depth drew grid lines across the legend).
  const GLint options = GL2PS_SILENT | GL2PS_NO_OPENGL_CONTEXT | GL2PS_NO_BLENDING;
  GLint status = gl2psBeginPage(title, "granmix", viewport, gl2ps_format(format), GL2PS_NO_SORT, options, GL_RGBA, 0,
                                nullptr, 0, 0, 0, 0, out, file.c_str());
  if (status == GL2PS_SUCCESS) {
    helper.Get()->*HelperState::active_state = vtkOpenGLGL2PSHelper::Capture;
    window->Render();
    helper.Get()->*HelperState::active_state = vtkOpenGLGL2PSHelper::Inactive;
    status = gl2psEndPage();
  }
  vtkOpenGLGL2PSHelper::SetInstance(nullptr);
  const bool closed = std::fclose(out) == 0;
  window->Render();  // the window's normal drawing again
  return status == GL2PS_SUCCESS && closed;
}

std::string escape_gl2ps_svg_text(const std::string& svg) {
  std::string out;
  out.reserve(svg.size());
  std::size_t at = 0;
  for (std::size_t open = svg.find("<text", at); open != std::string::npos; open = svg.find("<text", at)) {
    const std::size_t content = svg.find('>', open);
    const std::size_t close = content == std::string::npos ? content : svg.find("</text>", content);
    if (close == std::string::npos) break;
    out.append(svg, at, content + 1 - at);
    for (std::size_t k = content + 1; k < close; ++k) {
      const char c = svg[k];
      if (c == '&') out += "&amp;";
      else if (c == '<') out += "&lt;";
      else if (c == '>') out += "&gt;";
      else out += c;
    }
    at = close;
  }
  out.append(svg, at, std::string::npos);
  return out;
}

}  // namespace granmix::viewer
