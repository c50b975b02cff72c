// The 3-D scene shared by the live viewer and the headless renderer: the
// particles as shaded sphere impostors coloured by species (or by speed,
// height or kinetic energy, with a colour bar), the plate at its current
// height, the box outline, a legend and a caption. Knows nothing of windows
// or contexts: it fills a vtkRenderer that either render context draws.
#pragma once

#include <string>
#include <vector>

#include <vtkSmartPointer.h>

#include "granmix/simulation.hpp"

class vtkRenderer;

namespace granmix::viewer {

enum class ColorMode { species, speed, height, kinetic_energy };
enum class CameraPreset { front, side, top, reset };

struct SceneOptions {
  ColorMode color = ColorMode::species;
  std::vector<bool> species_visible;   // empty: all visible
  bool slab = false;                   // show only a slab of the box
  int slab_axis = 1;                   // 0 x, 1 y, 2 z
  double slab_center = 0.5;            // fraction of the box edge
  double slab_width = 0.1;             // fraction of the box edge
  double sphere_scale = 1.0;           // drawn radius / true radius
};

struct SceneInfo {
  std::vector<std::string> species_names;
  std::vector<double> masses;
  std::vector<double> diameters;
};

class Scene {
 public:
  Scene();
  ~Scene();
  vtkRenderer* renderer() const;
  // Show a snapshot (positions, velocities, species, plate height).
  void update(const Snapshot& snapshot, const SceneInfo& info, const SceneOptions& options);
  void set_caption(const std::string& text);
  void set_camera(CameraPreset preset);
  // Orbit the camera about the box centre (degrees about the vertical axis).
  void orbit(double degrees);

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace granmix::viewer
