// Where the dense bed's collisions happen (docs/model.md, "Limits"): the bed
// of docs/experiments/dense_bed.toml (built here in code) advanced to tau = 25, then one plate
// period in windows of 1e-4. A grain whose velocity changed in a window
// (beyond gravity's) collided in it; per height bin (2 sigma) the fraction
// of windows with a change, / 1e-4, is a lower bound on its collision rate.
// Also the pair collisions in each twentieth of the period.
//   g++ -std=c++20 -O2 -Iengine/include docs/experiments/collide_by_height.cpp \
//       build/engine/libgranmix_engine.a -o /tmp/collide_by_height
//   /tmp/collide_by_height [tc]        (1 min of CPU at tc = 1e-5)
#include <cmath>
#include <cstdio>
#include <vector>
#include "granmix/simulation.hpp"
using namespace granmix;
int main(int argc, char** argv) {
  Spec spec = default_binary_spec();
  auto& s = spec.system;
  s.particles = 3000; s.number_density = 0.375; s.box_aspect = {1, 1, 8}; s.gravity = 1.0;
  s.species.resize(1); s.species[0].name = "A"; s.species[0].mass = 1; s.species[0].diameter = 1; s.species[0].fraction = 1;
  s.restitution = {0.8}; s.base.restitution.clear();
  s.base.amplitude = 0.5; s.base.frequency = 0.39; s.base.model = PlateModel::moving;
  if (argc > 1) s.tc = std::atof(argv[1]);
  spec.run.seed = 1; spec.run.initial_temperature = 1.0; spec.run.relax_time = 10; spec.run.time = 60;
  spec.run.sample_interval = 1.0; spec.run.vacf_waiting_times.clear();
  Simulation sim(spec);
  sim.advance_to(25.0);
  const int kBins = 16; const double kBin = 2.0, kWin = 1e-4; const int kWindows = 25641;  // one plate period, 1 / 0.39
  std::vector<double> hits(kBins, 0), occupancy(kBins, 0);
  Snapshot a = sim.snapshot(), b;
  const auto e0 = sim.counters();
  std::vector<unsigned long long> by_phase(20, 0);
  unsigned long long last = sim.counters().pair_collisions;
  const double t_start = sim.tau();
  for (int w = 0; w < kWindows; ++w) {
    sim.advance_to(t_start + (w + 1) * kWin);
    by_phase[std::min(19, w * 20 / kWindows)] += sim.counters().pair_collisions - last;
    last = sim.counters().pair_collisions;
    sim.snapshot(b);
    for (std::size_t i = 0; i < b.species.size(); ++i) {
      const int k = std::min(kBins - 1, static_cast<int>((a.position[3 * i + 2] - a.plate_height) / kBin));
      occupancy[k] += 1;
      // free flight under gravity changes only v_z by -g dt
      const double dvx = b.velocity[3 * i] - a.velocity[3 * i], dvy = b.velocity[3 * i + 1] - a.velocity[3 * i + 1];
      const double dvz = b.velocity[3 * i + 2] - a.velocity[3 * i + 2] + 1.0 * (b.tau - a.tau);
      if (std::abs(dvx) + std::abs(dvy) + std::abs(dvz) > 1e-9) hits[k] += 1;
    }
    std::swap(a, b);
  }
  const auto& e1 = sim.counters();
  std::printf("tc %g: %llu pair collisions, %llu TC, %llu plate in %g time units\n", s.tc,
              (unsigned long long)(e1.pair_collisions - e0.pair_collisions),
              (unsigned long long)(e1.tc_activations - e0.tc_activations),
              (unsigned long long)(e1.plate_contacts - e0.plate_contacts), kWindows * kWin);
  std::printf("pair collisions in each twentieth of the period from tau = %g (plate phase %.3f of a cycle):\n", t_start,
              std::fmod(t_start * 0.39, 1.0));
  for (int k = 0; k < 20; ++k) std::printf(" %llu", by_phase[k]);
  std::printf("\n");
  for (int k = 0; k < kBins; ++k)
    if (occupancy[k] > 0)
      std::printf("z %4.1f-%4.1f  grains %6.0f  windows with a collision %.3f  rate >= %.0f per grain\n", k * kBin,
                  (k + 1) * kBin, occupancy[k] / kWindows, hits[k] / occupancy[k], hits[k] / occupancy[k] / kWin);
}
