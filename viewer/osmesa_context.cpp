// OSMesa context, and the GLX entry points VTK needs when there is no X.
//
// Why this file defines GLX functions
// -----------------------------------
// VTK's OpenGL2 backend loads every OpenGL function above 1.1 through GLEW.
// Debian builds GLEW for GLX, so glewInit() resolves each function with
// glXGetProcAddressARB() and then checks GLX itself (glxewInit):
// glXGetCurrentDisplay() must return a display, and glXQueryVersion(),
// glXGetClientString() and glXQueryExtensionsString() are called on it.
// libGL's own glXGetProcAddressARB knows nothing of an OSMesa context (VTK
// then calls null pointers and crashes), and with no display glewInit fails,
// which VTK reports as "GLEW could not be initialized" on every frame.
//
// So this program defines those five GLX functions itself:
//   * glXGetProcAddressARB (and glXGetProcAddress) answer with
//     OSMesaGetProcAddress, the functions of the current OSMesa context;
//   * glXGetCurrentDisplay returns a dummy non-null "display", and the three
//     query functions on it answer GLX 1.4 with no extensions.
// They take effect only when the dynamic linker finds them before libGL's:
//   1. the executable must export them (CMake: the link options on the
//      granmix_offscreen target, --export-dynamic-symbol for each name);
//   2. libOSMesa must come before libGL/libOpenGL on the link line, so that
//      VTK's direct calls to OpenGL 1.1 functions (glGetString, glViewport,
//      glReadPixels, ...) also reach OSMesa, not glvnd's dispatch, which has
//      no current context. granmix_offscreen links OSMesa first.
// OsmesaContext's constructor checks both and throws with this explanation
// instead of crashing. The GLX answers are meant for a process that never
// talks to an X server: only link this into such programs (granmix, tests),
// never into the live GLFW viewer.
#include "osmesa_context.hpp"

#include <GL/osmesa.h>
#include <dlfcn.h>

#include <cstring>
#include <stdexcept>

// ---- The GLX shim -----------------------------------------------------------

extern "C" {

using GlxProc = void (*)();

// A stand-in for an X Display; GLEW only compares it with null.
static int g_fake_display = 0;

__attribute__((visibility("default"))) void* glXGetCurrentDisplay() { return &g_fake_display; }

__attribute__((visibility("default"))) int glXQueryVersion(void* /*display*/, int* major, int* minor) {
  if (major) *major = 1;
  if (minor) *minor = 4;
  return 1;  // True
}

__attribute__((visibility("default"))) const char* glXGetClientString(void* /*display*/, int /*name*/) {
  return "";
}

__attribute__((visibility("default"))) const char* glXQueryExtensionsString(void* /*display*/, int /*screen*/) {
  return "";
}

__attribute__((visibility("default"))) GlxProc glXGetProcAddressARB(const unsigned char* name) {
  const char* n = reinterpret_cast<const char*>(name);
  if (n == nullptr) return nullptr;
  if (std::strcmp(n, "glXGetCurrentDisplay") == 0) return reinterpret_cast<GlxProc>(&glXGetCurrentDisplay);
  if (std::strcmp(n, "glXQueryVersion") == 0) return reinterpret_cast<GlxProc>(&glXQueryVersion);
  if (std::strcmp(n, "glXGetClientString") == 0) return reinterpret_cast<GlxProc>(&glXGetClientString);
  if (std::strcmp(n, "glXQueryExtensionsString") == 0)
    return reinterpret_cast<GlxProc>(&glXQueryExtensionsString);
  // Any other GLX function: not available (GLEW then reports the extension
  // as missing, which is the truth without X).
  if (std::strncmp(n, "glX", 3) == 0) return nullptr;
  return reinterpret_cast<GlxProc>(OSMesaGetProcAddress(n));
}

__attribute__((visibility("default"))) GlxProc glXGetProcAddress(const unsigned char* name) {
  return glXGetProcAddressARB(name);
}

}  // extern "C"

namespace granmix::viewer {

bool glx_shim_active() {
  // What a shared library (GLEW) gets for the name: the first definition in
  // the global scope, the executable's when it exports ours.
  void* seen = dlsym(RTLD_DEFAULT, "glXGetProcAddressARB");
  void* ours = reinterpret_cast<void*>(&glXGetProcAddressARB);
  void* display = dlsym(RTLD_DEFAULT, "glXGetCurrentDisplay");
  return seen == ours && display == reinterpret_cast<void*>(&glXGetCurrentDisplay);
}

namespace {

OSMesaContext as_context(void* p) { return static_cast<OSMesaContext>(p); }

std::string gl_string(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s ? reinterpret_cast<const char*>(s) : std::string();
}

}  // namespace

OsmesaContext::OsmesaContext(int width, int height) {
  if (!glx_shim_active()) {
    throw std::runtime_error(
        "headless OpenGL: this program does not export glXGetProcAddressARB and the other GLX "
        "functions of viewer/osmesa_context.cpp, so VTK's GLEW would use libGL's and crash; "
        "link it with the granmix_offscreen target (see viewer/CMakeLists.txt)");
  }
  // A core profile: VTK 9 needs OpenGL 3.2; Mesa's compatibility profile
  // stops at 3.1.
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 8,
                         OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                         OSMESA_CONTEXT_MINOR_VERSION, 2, 0};
  context_ = OSMesaCreateContextAttribs(attribs, nullptr);
  if (context_ == nullptr)
    throw std::runtime_error("headless OpenGL: OSMesaCreateContextAttribs failed (no OpenGL 3.2 core profile)");
  try {
    resize(width, height);
  } catch (...) {
    OSMesaDestroyContext(as_context(context_));
    throw;
  }
  // A direct call, resolved like VTK's: if it does not reach libOSMesa, the
  // link order is wrong (libGL first) and VTK would draw nothing.
  if (glGetString(GL_VERSION) == nullptr) {
    OSMesaDestroyContext(as_context(context_));
    throw std::runtime_error(
        "headless OpenGL: glGetString does not reach libOSMesa (libGL or libOpenGL comes first on "
        "the link line); link libOSMesa first (see viewer/osmesa_context.cpp)");
  }
}

OsmesaContext::~OsmesaContext() {
  if (context_ != nullptr) {
    if (OSMesaGetCurrentContext() == as_context(context_)) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(as_context(context_));
  }
}

void OsmesaContext::resize(int width, int height) {
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
    throw std::runtime_error("headless OpenGL: image size " + std::to_string(width) + " x " +
                             std::to_string(height) + " is out of range (1 ... 16384)");
  if (width == width_ && height == height_ && !buffer_.empty()) return make_current();
  buffer_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4, 0);
  width_ = width;
  height_ = height;
  make_current();
}

void OsmesaContext::make_current() {
  if (!OSMesaMakeCurrent(as_context(context_), buffer_.data(), GL_UNSIGNED_BYTE, width_, height_))
    throw std::runtime_error("headless OpenGL: OSMesaMakeCurrent failed");
}

std::string OsmesaContext::renderer() const { return gl_string(GL_RENDERER); }
std::string OsmesaContext::version() const { return gl_string(GL_VERSION); }

}  // namespace granmix::viewer
