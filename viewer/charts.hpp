// The plots shared by the live viewer and `granmix figures`: E(tau)/E(0) per
// species and total (linear, semi-log or log-log), T_A/T_B against tau, the
// normalised VACF per species for each waiting time, the height profiles
// n(z) and T(z). VTK charts (vtkChartXY) in a vtkContextScene, so either
// render context draws them and GL2PS exports them as vector files.
#pragma once

#include <string>
#include <vector>

#include "granmix/observables.hpp"

class vtkContextScene;
class vtkChartXY;

namespace granmix::viewer {

enum class AxisScale { linear, semilog, loglog };

struct ChartData {
  std::vector<std::string> species_names;
  std::vector<Sample> samples;
  VacfResult vacf;
  HeightProfiles profiles;
};

// One chart per quantity; each can be added to a context scene.
class Charts {
 public:
  Charts();
  ~Charts();
  void update(const ChartData& data);
  void set_energy_scale(AxisScale scale);
  vtkChartXY* energy() const;
  vtkChartXY* temperature_ratio() const;
  vtkChartXY* vacf(std::size_t species) const;
  vtkChartXY* profiles() const;

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace granmix::viewer
