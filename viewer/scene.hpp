// The 3-D scene shared by the live viewer and the headless renderer: the
// particles as shaded sphere impostors coloured by species (or by speed,
// height, kinetic energy or spin, with a colour bar), the plate at its current
// height, the box outline, a legend and a caption. Knows nothing of windows
// or contexts: it fills a vtkRenderer that either render context draws.
//
// Spheres are drawn by SphereImpostorMapper (sphere_mapper.hpp: one
// camera-facing triangle per particle, shaded as a sphere in the fragment
// shader), never a mesh per particle: 5 x 10^5 particles are one vertex
// buffer of three vertices each. Text sizes follow the renderer's height at
// each render, so the same scene reads well in a 640 x 480 preview and in a
// 3840 x 2160 frame.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

#include "granmix/simulation.hpp"

class vtkRenderer;

namespace granmix::viewer {

// spin: |omega|, the magnitude of the angular velocity (rough spheres; a
// snapshot without angular velocities colours every particle as 0).
enum class ColorMode { species, speed, height, kinetic_energy, spin };
enum class CameraPreset { front, side, top, reset };

struct SceneOptions {
  ColorMode color = ColorMode::species;
  std::vector<bool> species_visible;   // empty: all visible
  bool slab = false;                   // show only a slab of the box
  int slab_axis = 1;                   // 0 x, 1 y, 2 z
  double slab_center = 0.5;            // fraction of the box edge
  double slab_width = 0.1;             // fraction of the box edge
  double sphere_scale = 1.0;           // drawn radius / true radius
  // Range of the colour map for speed, height and kinetic energy. When
  // color_max <= color_min the range comes from each snapshot (speed and
  // energy: 0 to the 99th percentile; height: the box). A movie should fix
  // it (from its first frame) so that colours mean the same in every frame.
  double color_min = 0.0;
  double color_max = 0.0;
};

struct SceneInfo {
  std::vector<std::string> species_names;
  std::vector<double> masses;
  std::vector<double> diameters;
  double plate_amplitude = 0.0;  // the camera presets frame the plate's whole travel
  bool plate = true;             // false: a periodic box, no plate drawn
};

// The colour modes by the names the command lines take (--color of
// granmix-viewer and granmix render), in the panel's order.
struct ColorModeName {
  const char* name;   // "species", "speed", "height", "energy", "spin"
  const char* label;  // the panel's text
  ColorMode mode;
};
const std::vector<ColorModeName>& color_modes();
// The mode a --color value names (also "kinetic-energy", "kinetic_energy"),
// or nothing.
std::optional<ColorMode> color_mode_named(const std::string& name);
// "species, speed, height, energy or spin": for help and error messages.
std::string color_mode_list();
const char* color_mode_name(ColorMode mode);
// True for the modes that need angular velocities (rough spheres).
bool needs_rotation(ColorMode mode);

// The colour of species `a` (Okabe-Ito, colour-blind safe: blue, orange,
// bluish green, reddish purple, ...), RGB 0-255. The legend, the figures and
// the tests use the same values.
std::array<unsigned char, 3> species_color(std::size_t a);

// The colour-map range update() would choose for `snapshot` (see
// SceneOptions::color_min), as {min, max}.
std::array<double, 2> auto_color_range(const Snapshot& snapshot, const SceneInfo& info, ColorMode mode);

class Scene {
 public:
  Scene();
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;
  vtkRenderer* renderer() const;
  // Show a snapshot (positions, velocities, species, plate height).
  void update(const Snapshot& snapshot, const SceneInfo& info, const SceneOptions& options);
  void set_caption(const std::string& text);
  // Camera presets frame the box (the last snapshot's, or a unit cube):
  // front looks along +y, side along -x, top down -z (all three with a
  // parallel projection, so heights can be compared across the image);
  // reset is a perspective three-quarter view.
  void set_camera(CameraPreset preset);
  // Orbit the camera about the box centre (degrees about the vertical axis).
  void orbit(double degrees);
  // Particles drawn by the last update() (after hiding and slab).
  std::size_t drawn_particles() const;
  // Draw at most this many of them (0: all) until changed: an even sample of
  // the particles (every k-th of each species), set without an update().
  // The live viewer draws fewer while the camera moves.
  void set_level_of_detail(std::size_t max_particles);

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace granmix::viewer
