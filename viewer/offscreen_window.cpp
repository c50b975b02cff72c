#include "offscreen_window.hpp"

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkRendererCollection.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include <GL/osmesa.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string_view>

#include "gl2ps_page.hpp"
#include "osmesa_context.hpp"
#include "pdf_compress.hpp"

namespace granmix::viewer {
namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

}  // namespace

struct OffscreenWindow::Impl {
  OsmesaContext context;
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkCallbackCommand> on_make_current;
  vtkNew<vtkCallbackCommand> on_is_current;

  Impl(int width, int height) : context(width, height) {
    // The context is ours, current, and ready; VTK only draws into it.
    window->SetOwnContext(false);
    window->SetIsCurrent(true);
    window->SetReadyForRendering(true);
    window->SetMapped(true);
    window->SetOffScreenRendering(true);
    window->SetMultiSamples(4);
    window->SetSize(width, height);
    on_make_current->SetClientData(&context);
    on_make_current->SetCallback(
        [](vtkObject*, unsigned long, void* ctx, void*) { static_cast<OsmesaContext*>(ctx)->make_current(); });
    window->AddObserver(vtkCommand::WindowMakeCurrentEvent, on_make_current);
    on_is_current->SetCallback([](vtkObject*, unsigned long, void*, void* call_data) {
      if (call_data) *static_cast<bool*>(call_data) = OSMesaGetCurrentContext() != nullptr;
    });
    window->AddObserver(vtkCommand::WindowIsCurrentEvent, on_is_current);
  }
};

OffscreenWindow::OffscreenWindow(int width, int height) : impl_(std::make_unique<Impl>(width, height)) {}

OffscreenWindow::~OffscreenWindow() {
  // Release VTK's OpenGL resources while the context still exists.
  impl_->context.make_current();
  impl_->window->Finalize();
}

vtkRenderWindow* OffscreenWindow::window() const { return impl_->window; }
int OffscreenWindow::width() const { return impl_->context.width(); }
int OffscreenWindow::height() const { return impl_->context.height(); }

void OffscreenWindow::set_size(int width, int height) {
  impl_->context.resize(width, height);
  impl_->window->SetSize(width, height);
}

void OffscreenWindow::set_multisamples(int samples) { impl_->window->SetMultiSamples(std::max(0, samples)); }

void OffscreenWindow::render() {
  impl_->context.make_current();
  impl_->window->Render();
}

Image OffscreenWindow::capture() {
  render();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(impl_->window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->ShouldRerenderOff();
  grab->Update();
  return from_image_data(grab->GetOutput());
}


namespace {
// Does a GL2PS file end as its format requires? A full disk leaves a file
// cut short, which must not pass for a figure.
bool looks_complete(const std::string& ext, const std::string& text) {
  const std::size_t end = text.find_last_not_of(" \t\r\n");
  if (end == std::string::npos) return false;
  const std::string_view tail = std::string_view(text).substr(0, end + 1);
  return tail.ends_with(ext == ".svg" ? "</svg>" : "%%EOF");  // %%EOF: PDF, EPS, PS
}

// Removes a file on scope exit unless released (a temporary that failed).
struct RemoveUnlessKept {
  fs::path path;
  ~RemoveUnlessKept() {
    std::error_code ec;
    if (!path.empty()) fs::remove(path, ec);
  }
};
}  // namespace

// Written under a temporary name in the same directory, checked, then renamed:
// an interrupted or failed export never leaves a file that looks finished.
void OffscreenWindow::write_vector(const fs::path& file) {
  const std::string ext = lower(file.extension().string());
  const fs::path temp = file.parent_path() / (".partial-" + std::to_string(::getpid()) + "-" + file.filename().string());
  RemoveUnlessKept cleanup{temp};
  VectorFormat format = VectorFormat::pdf;
  if (ext == ".pdf") format = VectorFormat::pdf;
  else if (ext == ".svg") format = VectorFormat::svg;
  else if (ext == ".eps") format = VectorFormat::eps;
  else if (ext == ".ps") format = VectorFormat::ps;
  else throw std::runtime_error("cannot write '" + file.string() + "': vector formats are .pdf, .svg, .eps and .ps");
  impl_->context.make_current();
  // A transparent page (no raster background), text placed in its panel,
  // as text in SVG and as glyph outlines in PDF and PostScript (gl2ps_page.hpp).
  if (!write_gl2ps_page(impl_->window, temp, format, file.stem().string().c_str()))
    throw std::runtime_error("cannot write '" + file.string() + "' (GL2PS export failed or the disk is full)");
  std::string text;
  {
    std::ifstream in(temp, std::ios::binary);
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  if (!looks_complete(ext, text))
    throw std::runtime_error("cannot write '" + file.string() + "' (GL2PS export failed or the disk is full)");
  // Debian's GL2PS writes raw PDF streams (deflated here, about ten times
  // smaller) and SVG text unescaped.
  const std::string finished = ext == ".pdf"   ? finish_gl2ps_pdf(text)
                               : ext == ".svg" ? escape_gl2ps_svg_text(text)
                                               : text;
  if (finished != text) {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out.write(finished.data(), static_cast<std::streamsize>(finished.size()));
    out.close();
    if (!out) throw std::runtime_error("cannot write '" + file.string() + "' (the disk may be full)");
  }
  fs::rename(temp, file);
  cleanup.path.clear();
  render();
}

std::string OffscreenWindow::gl_info() const {
  return "OSMesa " + impl_->context.renderer() + ", OpenGL " + impl_->context.version();
}

}  // namespace granmix::viewer
