#include "sphere_mapper.hpp"

// GLEW (through VTK) before anything that includes gl.h.
#include <vtk_glew.h>

#include <vtkFloatArray.h>
#include <vtkCamera.h>
#include <vtkMatrix3x3.h>
#include <vtkMatrix4x4.h>
#include <vtkObjectFactory.h>
#include <vtkOpenGLCamera.h>
#include <vtkOpenGLHelper.h>
#include <vtkOpenGLVertexBufferObject.h>
#include <vtkOpenGLVertexArrayObject.h>
#include <vtkOpenGLVertexBufferObjectGroup.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkRenderer.h>
#include <vtkShader.h>
#include <vtkShaderProgram.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>

namespace granmix::viewer {
namespace {

// Two ways to draw a sphere's disc, chosen per frame (see choose_primitive):
//  - a point sprite: one vertex a sphere, gl_PointSize the disc's diameter
//    in pixels, gl_PointCoord the position in the disc. Least work per
//    sphere for llvmpipe (one vertex shaded, one small square set up and
//    binned), but a point is at most the implementation's largest size.
//  - a triangle: three vertices a sphere, all at its centre; gl_VertexID % 3
//    picks the corner of the equilateral triangle round the unit circle,
//    (0, 2), (-sqrt 3, -1), (sqrt 3, -1), scaled by the radius in the plane
//    through the centre facing the camera. Any size.
// Either way the disc lies in the plane through the centre facing the
// camera and takes the depth of the sphere's nearest point. Matrices: the
// camera's world-to-view and view-to-clip, as VTK hands them to OpenGL (the
// buffer holds world coordinates, neither shifted nor scaled).
const char* kPointVertexShader = R"glsl(
//VTK::System::Dec
in vec4 vertexMC;
in vec4 scalarColor;
in float radiusMC;
uniform mat4 impostorWCVC;
uniform mat4 impostorVCDC;
uniform float impostorViewportHeight;
out vec4 colorVS;
void main() {
  vec4 center = impostorWCVC * vertexMC;
  gl_Position = impostorVCDC * center;
  vec4 front = impostorVCDC * vec4(center.xyz + vec3(0.0, 0.0, radiusMC), 1.0);
  gl_Position.z = front.z / front.w * gl_Position.w;
  // the disc's diameter in clip units over w, times half the viewport's pixels
  gl_PointSize = radiusMC * impostorVCDC[1][1] / gl_Position.w * impostorViewportHeight;
  colorVS = scalarColor;
}
)glsl";

const char* kTriangleVertexShader = R"glsl(
//VTK::System::Dec
in vec4 vertexMC;
in vec4 scalarColor;
in float radiusMC;
uniform mat4 impostorWCVC;
uniform mat4 impostorVCDC;
out vec4 colorVS;
out vec2 cornerVS;
void main() {
  int k = gl_VertexID % 3;
  vec2 corner = k == 0 ? vec2(0.0, 2.0) : vec2(k == 1 ? -1.7320508 : 1.7320508, -1.0);
  vec4 center = impostorWCVC * vertexMC;
  gl_Position = impostorVCDC * vec4(center.xy + radiusMC * corner, center.z, 1.0);
  vec4 front = impostorVCDC * vec4(center.xyz + vec3(0.0, 0.0, radiusMC), 1.0);
  gl_Position.z = front.z / front.w * gl_Position.w;
  colorVS = scalarColor;
  cornerVS = corner;
}
)glsl";

// Inside the disc (|corner| <= 1) the unit normal is (x, y, sqrt(1 - r^2)).
// Lighting in view coordinates: ambient, a key light from the upper left in
// front, a weaker headlight along the line of sight through the pixel, and
// the key light's Blinn-Phong highlight (exponent 40, by squarings). The
// line of sight comes from the pixel's position (impostorPixelToView maps
// window coordinates to the view-space direction at depth -1), so nothing
// but the colour and the corner is interpolated: llvmpipe stores every
// interpolated value of every primitive it bins.
//
// The disc's edge: without multisampling a pixel is in or out (its centre
// inside the disc or not). With it, a pixel's samples would all pass or all
// fail the same test, since the shader runs once per pixel, and the edge
// would stay as jagged as without: the shader's alpha is instead the part
// of the pixel inside the disc, from the distance to the rim in pixels
// (fwidth of the corner's radius), and alpha-to-coverage turns it into
// that share of the pixel's samples.
const char* kFragmentShader = R"glsl(
//VTK::System::Dec
//VTK::Output::Dec
in vec4 colorVS;
//VTK::Corner::Dec
uniform vec4 impostorPixelToView;
uniform int impostorParallel;
uniform int impostorCoverage;
const vec3 key = vec3(-0.4319, 0.5279, 0.7311);
void main() {
  //VTK::Corner::Impl
  float r2 = dot(corner, corner);
  float coverage = 1.0;
  if (impostorCoverage != 0) {
    float r = sqrt(r2);
    coverage = clamp((1.0 - r) / max(fwidth(r), 1e-6) + 0.5, 0.0, 1.0);
    if (coverage <= 0.0) discard;
  } else if (r2 > 1.0) {
    discard;
  }
  vec3 n = vec3(corner, sqrt(max(1.0 - r2, 0.0)));
  n = normalize(n);
  vec3 view = impostorParallel != 0 ? vec3(0.0, 0.0, 1.0)
      : normalize(vec3(-(gl_FragCoord.xy * impostorPixelToView.xy + impostorPixelToView.zw), 1.0));
  vec3 halfway = normalize(key + view);
  float diffuse = 0.68 * max(dot(n, key), 0.0) + 0.30 * max(dot(n, view), 0.0);
  float s = max(dot(n, halfway), 0.0);
  float s8 = s * s;
  s8 *= s8;
  s8 *= s8;
  float s32 = s8 * s8;
  s32 *= s32;
  gl_FragData[0] = vec4(min(colorVS.rgb * (0.14 + diffuse) + vec3(0.30 * s32 * s8), vec3(1.0)), coverage);
}
)glsl";

std::string fragment_shader(SphereImpostorMapper::Primitive primitive) {
  std::string source = kFragmentShader;
  const bool point = primitive == SphereImpostorMapper::Primitive::point;
  vtkShaderProgram::Substitute(source, "//VTK::Corner::Dec", point ? "" : "in vec2 cornerVS;");
  vtkShaderProgram::Substitute(source, "//VTK::Corner::Impl",
                               point ? "vec2 corner = vec2(2.0 * gl_PointCoord.x - 1.0, 1.0 - 2.0 * gl_PointCoord.y);"
                                     : "vec2 corner = cornerVS;");
  return source;
}

// Whether the framebuffer being drawn has several samples a pixel.
bool multisampled() {
  GLint samples = 0;
  glGetIntegerv(GL_SAMPLES, &samples);
  return samples > 1;
}

}  // namespace

vtkStandardNewMacro(SphereImpostorMapper);

SphereImpostorMapper::SphereImpostorMapper() {
  SetVBOShiftScaleMethod(vtkOpenGLVertexBufferObject::DISABLE_SHIFT_SCALE);
}

void SphereImpostorMapper::ReplaceShaderValues(std::map<vtkShader::Type, vtkShader*> shaders, vtkRenderer* ren,
                                               vtkActor* act) {
  shaders[vtkShader::Vertex]->SetSource(primitive_ == Primitive::point ? kPointVertexShader : kTriangleVertexShader);
  shaders[vtkShader::Fragment]->SetSource(fragment_shader(primitive_).c_str());
  shaders[vtkShader::Geometry]->SetSource("");
  shader_primitive_ = primitive_;
  Superclass::ReplaceShaderValues(shaders, ren, act);
}

bool SphereImpostorMapper::GetNeedToRebuildShaders(vtkOpenGLHelper& cellBO, vtkRenderer* ren, vtkActor* act) {
  return shader_primitive_ != primitive_ || Superclass::GetNeedToRebuildShaders(cellBO, ren, act);
}

// Points while every disc fits in the largest point size; triangles when
// one might not: the largest radius at the smallest depth of the centres'
// bounding box (its corner nearest the camera along the line of sight),
// with a margin, against the implementation's limit. Triangles, too, into a
// multisampled framebuffer: there llvmpipe puts a point sprite's samples
// some 0.4 pixel off its triangle's (SphereImpostors tests).
SphereImpostorMapper::Primitive SphereImpostorMapper::choose_primitive(vtkRenderer* ren) {
  if (forced_) return *forced_;
  if (multisampled()) return Primitive::triangle;
  if (max_point_size_ < 0.0f) {
    GLfloat range[2] = {1.0f, 1.0f};
    glGetFloatv(GL_ALIASED_POINT_SIZE_RANGE, range);
    max_point_size_ = range[1];
  }
  vtkPolyData* input = GetInput();
  auto* radius = input ? vtkFloatArray::SafeDownCast(input->GetPointData()->GetArray(radius_array_.c_str())) : nullptr;
  if (!input || !radius || input->GetNumberOfPoints() == 0) return Primitive::point;
  const double r_max = radius->GetRange()[1];
  int width = 0, height = 0, x0 = 0, y0 = 0;
  ren->GetTiledSizeAndOrigin(&width, &height, &x0, &y0);
  vtkCamera* camera = ren->GetActiveCamera();
  double scale = 0.0;  // pixels per world length at the nearest depth
  if (camera->GetParallelProjection()) {
    scale = height / (2.0 * camera->GetParallelScale());
  } else {
    double bounds[6];
    input->GetBounds(bounds);
    vtkMatrix4x4* view = camera->GetViewTransformMatrix();
    double depth = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 8; ++k) {
      const double p[3] = {bounds[k & 1], bounds[2 + ((k >> 1) & 1)], bounds[4 + ((k >> 2) & 1)]};
      const double z = view->GetElement(2, 0) * p[0] + view->GetElement(2, 1) * p[1] + view->GetElement(2, 2) * p[2] +
                       view->GetElement(2, 3);
      depth = std::min(depth, -z);
    }
    const double half_angle = 0.5 * camera->GetViewAngle() * std::acos(-1.0) / 180.0;
    if (!(depth > 0.0)) return Primitive::triangle;
    scale = height / (2.0 * std::tan(half_angle) * depth);
  }
  return 2.0 * r_max * scale * 1.25 < max_point_size_ ? Primitive::point : Primitive::triangle;
}

bool SphereImpostorMapper::GetNeedToRebuildBufferObjects(vtkRenderer* ren, vtkActor* act) {
  primitive_ = choose_primitive(ren);
  return primitive_ != buffer_primitive_ || Superclass::GetNeedToRebuildBufferObjects(ren, act);
}

void SphereImpostorMapper::SetCameraShaderParameters(vtkOpenGLHelper& cellBO, vtkRenderer* ren, vtkActor* act) {
  Superclass::SetCameraShaderParameters(cellBO, ren, act);
  auto* camera = static_cast<vtkOpenGLCamera*>(ren->GetActiveCamera());
  vtkMatrix4x4 *wcvc = nullptr, *vcdc = nullptr, *wcdc = nullptr;
  vtkMatrix3x3* normals = nullptr;
  camera->GetKeyMatrices(ren, wcvc, normals, vcdc, wcdc);
  vtkShaderProgram* program = cellBO.Program;
  program->SetUniformMatrix("impostorWCVC", wcvc);
  program->SetUniformMatrix("impostorVCDC", vcdc);
  program->SetUniformi("impostorParallel", camera->GetParallelProjection());
  // Window coordinates to the view-space direction at depth -1: with the
  // projection's x = (ndc_x + P_02) / P_00 there (vcdc is P transposed).
  int width = 0, height = 0, x0 = 0, y0 = 0;
  ren->GetTiledSizeAndOrigin(&width, &height, &x0, &y0);
  const double p00 = vcdc->GetElement(0, 0), p11 = vcdc->GetElement(1, 1);
  const float pixel_to_view[4] = {
      static_cast<float>(2.0 / (width * p00)), static_cast<float>(2.0 / (height * p11)),
      static_cast<float>((-1.0 - 2.0 * x0 / width + vcdc->GetElement(2, 0)) / p00),
      static_cast<float>((-1.0 - 2.0 * y0 / height + vcdc->GetElement(2, 1)) / p11)};
  program->SetUniform4f("impostorPixelToView", pixel_to_view);
  if (primitive_ == Primitive::point) program->SetUniformf("impostorViewportHeight", static_cast<float>(height));
  program->SetUniformi("impostorCoverage", multisampled() ? 1 : 0);
}

// The buffer's attributes are bound whenever the buffer or the shader is
// newer than the binding (the base class binds only those of its own buffers).
void SphereImpostorMapper::SetMapperShaderParameters(vtkOpenGLHelper& cellBO, vtkRenderer* ren, vtkActor* act) {
  if (buffer_time_ > cellBO.AttributeUpdateTime || cellBO.ShaderSourceTime > cellBO.AttributeUpdateTime) {
    cellBO.VAO->Bind();
    const auto stride = sizeof(Vertex);
    cellBO.VAO->AddAttributeArray(cellBO.Program, buffer_, "vertexMC", offsetof(Vertex, center), stride, VTK_FLOAT,
                                  3, false);
    cellBO.VAO->AddAttributeArray(cellBO.Program, buffer_, "radiusMC", offsetof(Vertex, radius), stride, VTK_FLOAT,
                                  1, false);
    cellBO.VAO->AddAttributeArray(cellBO.Program, buffer_, "scalarColor", offsetof(Vertex, rgba), stride,
                                  VTK_UNSIGNED_CHAR, 4, true);
    cellBO.AttributeUpdateTime.Modified();
  }
  Superclass::SetMapperShaderParameters(cellBO, ren, act);
}

// Every input point once (points) or three times (triangles), packed into the kept vertex array and
// copied into the buffer's storage (which is reallocated only when the
// number of spheres changes).
void SphereImpostorMapper::BuildBufferObjects(vtkRenderer*, vtkActor*) {
  vtkPolyData* input = GetInput();
  vtkPoints* points = input ? input->GetPoints() : nullptr;
  auto* colors = input ? vtkUnsignedCharArray::SafeDownCast(input->GetPointData()->GetScalars()) : nullptr;
  auto* radius = input ? vtkFloatArray::SafeDownCast(input->GetPointData()->GetArray(radius_array_.c_str())) : nullptr;
  const vtkIdType n = points ? points->GetNumberOfPoints() : 0;
  const bool usable = n > 0 && points->GetDataType() == VTK_FLOAT && colors && colors->GetNumberOfComponents() == 3 &&
                      radius && colors->GetNumberOfTuples() == n && radius->GetNumberOfTuples() == n;
  const std::size_t copies = primitive_ == Primitive::point ? 1 : 3;
  buffer_primitive_ = primitive_;
  vertices_.resize(usable ? copies * static_cast<std::size_t>(n) : 0);
  if (!usable) return;
  const float* p = static_cast<const float*>(points->GetVoidPointer(0));
  const unsigned char* c = colors->GetPointer(0);
  const float* r = radius->GetPointer(0);
  for (vtkIdType i = 0; i < n; ++i) {
    const Vertex v{{p[3 * i], p[3 * i + 1], p[3 * i + 2]}, r[i], {c[3 * i], c[3 * i + 1], c[3 * i + 2], 255}};
    std::fill_n(&vertices_[copies * static_cast<std::size_t>(i)], copies, v);
  }
  const std::size_t bytes = vertices_.size() * sizeof(Vertex);
  if (bytes == buffer_bytes_) {
    buffer_->Bind();
    glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bytes), vertices_.data());
  } else {
    buffer_->Upload(vertices_, vtkOpenGLBufferObject::ArrayBuffer);
    buffer_bytes_ = bytes;
  }
  buffer_time_.Modified();
}

void SphereImpostorMapper::RenderPieceDraw(vtkRenderer* ren, vtkActor* act) {
  const std::size_t copies = buffer_primitive_ == Primitive::point ? 1 : 3;
  const std::size_t built = vertices_.size() / copies;
  const std::size_t spheres = max_spheres_ > 0 ? std::min(max_spheres_, built) : built;
  if (spheres == 0) return;
  UpdateShaders(Primitives[PrimitivePoints], ren, act);
  const bool coverage = multisampled();
  if (coverage) glEnable(GL_SAMPLE_ALPHA_TO_COVERAGE);
  if (buffer_primitive_ == Primitive::point) {
    glEnable(GL_PROGRAM_POINT_SIZE);
    glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(spheres));
    glDisable(GL_PROGRAM_POINT_SIZE);
  } else {
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(3 * spheres));
  }
  if (coverage) glDisable(GL_SAMPLE_ALPHA_TO_COVERAGE);
  drawn_primitive_ = buffer_primitive_;
}

void SphereImpostorMapper::ReleaseGraphicsResources(vtkWindow* window) {
  buffer_->ReleaseGraphicsResources();
  buffer_bytes_ = 0;
  Superclass::ReleaseGraphicsResources(window);
}

}  // namespace granmix::viewer
