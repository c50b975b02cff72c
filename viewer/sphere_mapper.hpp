// Spheres for Mesa's software rasteriser: each sphere one point sprite (or,
// when a disc could be wider than the largest point, one triangle that
// circumscribes it), facing the camera, in which the fragment shader draws
// the disc shaded as a sphere (a key light and a headlight, Blinn-Phong).
// Where a GPU does not care, llvmpipe pays per vertex, per primitive, per
// value it interpolates and per shaded fragment, so this mapper keeps all
// four low: one vertex a sphere (three for a triangle), packed straight from
// the input into one buffer that is refilled in place; only the colour (and
// a triangle's corner) interpolated, the line of sight taken from the
// pixel's position; two fixed lights in the shader (VTK's light kit would
// loop over five); and no depth written by the shader, which leaves the
// rasteriser free to test depth before shading.
//
// The depth of a sphere's disc is that of the sphere's nearest point,
// the same over the whole disc: two spheres that cross in space would
// meet along a straight edge instead of a curve. granmix's spheres never
// overlap, and one sphere in front of another is drawn in front.
//
// Input: a vtkPolyData whose points are the centres (float), point scalars
// the colours (unsigned char RGB, drawn as they are), and a point array of
// radii (float, world units) named by set_radius_array. Cells are ignored:
// every point is a sphere.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <vtkNew.h>
#include <vtkOpenGLBufferObject.h>
#include <vtkOpenGLPolyDataMapper.h>

namespace granmix::viewer {

class SphereImpostorMapper : public vtkOpenGLPolyDataMapper {
 public:
  static SphereImpostorMapper* New();
  vtkTypeMacro(SphereImpostorMapper, vtkOpenGLPolyDataMapper)

  // How each sphere's disc is rasterised (see sphere_mapper.cpp).
  enum class Primitive { point, triangle };

  void set_radius_array(const std::string& name) { radius_array_ = name; }
  // Draws every sphere as this primitive, whatever the view (tests compare
  // the two); std::nullopt, the default, picks per frame.
  void force_primitive(std::optional<Primitive> primitive) {
    forced_ = primitive;
    Modified();
  }
  // The primitive of the last draw.
  Primitive drawn_primitive() const { return drawn_primitive_; }
  // Draws only the first `spheres` of the input's points (0: all of them):
  // a level of detail that costs no update.
  void set_max_spheres(std::size_t spheres) { max_spheres_ = spheres; }
  void ReleaseGraphicsResources(vtkWindow* window) override;

 protected:
  SphereImpostorMapper();
  ~SphereImpostorMapper() override = default;
  void ReplaceShaderValues(std::map<vtkShader::Type, vtkShader*> shaders, vtkRenderer* ren,
                           vtkActor* act) override;
  void SetCameraShaderParameters(vtkOpenGLHelper& cellBO, vtkRenderer* ren, vtkActor* act) override;
  void SetMapperShaderParameters(vtkOpenGLHelper& cellBO, vtkRenderer* ren, vtkActor* act) override;
  void BuildBufferObjects(vtkRenderer* ren, vtkActor* act) override;
  bool GetNeedToRebuildBufferObjects(vtkRenderer* ren, vtkActor* act) override;
  bool GetNeedToRebuildShaders(vtkOpenGLHelper& cellBO, vtkRenderer* ren, vtkActor* act) override;
  void RenderPieceDraw(vtkRenderer* ren, vtkActor* act) override;

 private:
  SphereImpostorMapper(const SphereImpostorMapper&) = delete;
  void operator=(const SphereImpostorMapper&) = delete;
  // What the buffer holds per vertex (20 bytes).
  struct Vertex {
    float center[3];
    float radius;
    unsigned char rgba[4];
  };
  Primitive choose_primitive(vtkRenderer* ren);

  std::string radius_array_ = "radius";
  std::optional<Primitive> forced_;
  float max_point_size_ = -1.0f;  // the implementation's, read at the first draw
  Primitive primitive_ = Primitive::point;         // chosen for this frame
  Primitive buffer_primitive_ = Primitive::point;  // the buffer is packed for
  Primitive shader_primitive_ = Primitive::point;  // the shaders were made for
  Primitive drawn_primitive_ = Primitive::point;
  std::size_t max_spheres_ = 0;
  std::vector<Vertex> vertices_;  // kept between updates: refilled in place
  vtkNew<vtkOpenGLBufferObject> buffer_;
  std::size_t buffer_bytes_ = 0;  // allocated in the buffer
  vtkTimeStamp buffer_time_;
};

}  // namespace granmix::viewer
