#include "granmix/parameters.hpp"

namespace granmix {

RunParameters initial_parameters(const SystemSpec& sys) {
  RunParameters p;
  p.restitution = sys.restitution;
  p.plate_restitution = plate_restitution(sys.base, sys.restitution);
  p.tangential_restitution = tangential_matrix(sys);
  p.plate_amplitude = sys.base.amplitude;
  p.plate_frequency = sys.base.frequency;
  return p;
}

std::vector<double> plate_restitution(const PlateSpec& base, const std::vector<double>& matrix) {
  if (!base.restitution.empty()) return base.restitution;
  std::size_t n = 0;
  while (n * n < matrix.size()) ++n;
  std::vector<double> like(n);
  for (std::size_t a = 0; a < n; ++a) like[a] = matrix[a * n + a];
  return like;
}

Spec with_parameters(Spec spec, const RunParameters& parameters) {
  spec.system.restitution = parameters.restitution;
  spec.system.tangential_restitution = parameters.tangential_restitution;
  spec.system.base.amplitude = parameters.plate_amplitude;
  spec.system.base.frequency = parameters.plate_frequency;
  return spec;
}

}  // namespace granmix
