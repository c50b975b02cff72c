// The description of a run (engine/src/spec.cpp): the paper's default
// mixture, the unlike-pair rule, and validate()'s sentence for every bad
// field, each naming it.
#include "granmix/spec.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace granmix {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

TEST(Spec, DefaultBinarySpecIsThePapersMixture) {
  const Spec s = default_binary_spec();
  EXPECT_TRUE(validate(s).empty());
  ASSERT_EQ(s.system.species.size(), 2u);
  EXPECT_EQ(s.system.species[0].mass, 1.0);
  EXPECT_EQ(s.system.species[1].mass, 0.1);
  EXPECT_EQ(s.system.species[0].fraction, 0.5);
  EXPECT_EQ(s.system.species[1].diameter, 1.0);
  EXPECT_EQ(s.system.restitution, std::vector<double>(4, 0.9));
  EXPECT_EQ(s.system.particles, 2000u);
  EXPECT_EQ(s.system.number_density, 0.02);
  EXPECT_EQ(s.system.boundary, Boundary::vibrated);
  EXPECT_EQ(s.system.base.amplitude, 0.1);
  EXPECT_EQ(s.system.base.frequency, 1.0);
  EXPECT_TRUE(s.system.base.restitution.empty());
  EXPECT_EQ(s.run.relax_time, 10.0);
  EXPECT_EQ(s.run.time, 100.0);
  EXPECT_EQ(s.run.sample_interval, 1.0);
  EXPECT_EQ(s.run.vacf_waiting_times, (std::vector<double>{10.0, 50.0}));
}

TEST(Spec, RestitutionFromLikeUsesTheMeanForUnlikePairs) {
  const auto m = restitution_from_like({0.8, 0.9, 1.0});
  ASSERT_EQ(m.size(), 9u);
  EXPECT_EQ(m[0], 0.8);
  EXPECT_EQ(m[4], 0.9);
  EXPECT_EQ(m[8], 1.0);
  EXPECT_DOUBLE_EQ(m[1], 0.85);
  EXPECT_EQ(m[1], m[3]);
  EXPECT_DOUBLE_EQ(m[2], 0.9);
  EXPECT_DOUBLE_EQ(m[5], 0.95);
  EXPECT_EQ(m[5], m[7]);
}

// Every field validate() checks, each with a message naming it.
TEST(Spec, ValidateNamesEveryBadField) {
  auto problems = [](auto mutate) {
    Spec s = default_binary_spec();
    mutate(s);
    std::string all;
    for (const auto& p : validate(s)) all += p + "\n";
    return all;
  };
  EXPECT_THAT(problems([](Spec& s) { s.system.particles = 0; }),
              HasSubstr("system.particles must be at least 1 (got 0)"));
  EXPECT_THAT(problems([](Spec& s) { s.system.number_density = 0; }),
              HasSubstr("system.number_density must be a finite positive number"));
  EXPECT_THAT(problems([](Spec& s) { s.system.box_aspect[2] = -1; }), HasSubstr("system.box_aspect[2]"));
  EXPECT_THAT(problems([](Spec& s) {
                s.system.boundary = Boundary::periodic;
                s.system.gravity = 1;
              }),
              HasSubstr("system.gravity applies only"));
  EXPECT_THAT(problems([](Spec& s) { s.system.cell_size = 0.5; }), HasSubstr("system.cell_size"));
  // A hand-chosen edge of one diameter for spheres of 0.01 in a box of 37:
  // 5e10 cells, far beyond what the grid can hold.
  EXPECT_THAT(problems([](Spec& s) {
                s.system.particles = 1000;
                for (SpeciesSpec& a : s.system.species) a.diameter = 0.01;
                s.system.cell_size = 1.0;
              }),
              HasSubstr("system.cell_size = 1 diameters asks for 5e+10 cells for 1000 particles"));
  EXPECT_THAT(problems([](Spec& s) { s.system.species[1].mass = -1; }),
              HasSubstr("species[1].mass must be positive"));
  EXPECT_THAT(problems([](Spec& s) { s.system.species[0].diameter = 0; }),
              HasSubstr("species[0].diameter must be positive"));
  EXPECT_THAT(problems([](Spec& s) { s.system.species[1].fraction = 0.4; }),
              HasSubstr("species fractions must sum to 1 (got 0.9)"));
  EXPECT_THAT(problems([](Spec& s) { s.system.species[1].name = "A"; }), HasSubstr("species[1].name"));
  EXPECT_THAT(problems([](Spec& s) { s.system.species.clear(); }), HasSubstr("at least one species"));
  EXPECT_THAT(problems([](Spec& s) { s.system.restitution[1] = 1.2; }),
              AllOf(HasSubstr("collisions.restitution[0][1] must be in (0, 1] (got 1.2)"),
                    HasSubstr("symmetric")));
  EXPECT_THAT(problems([](Spec& s) { s.system.restitution[0] = 0.0; }),
              HasSubstr("collisions.restitution[0][0] must be in (0, 1] (got 0)"));
  EXPECT_THAT(problems([](Spec& s) { s.system.restitution.resize(3); }),
              HasSubstr("collisions.restitution must be a 2 x 2 matrix"));
  EXPECT_THAT(problems([](Spec& s) { s.system.tc = -1; }), HasSubstr("collisions.tc"));
  EXPECT_THAT(problems([](Spec& s) { s.system.base.amplitude = -0.1; }), HasSubstr("base.amplitude"));
  EXPECT_THAT(problems([](Spec& s) { s.system.base.frequency = 0; }), HasSubstr("base.frequency"));
  EXPECT_THAT(problems([](Spec& s) { s.system.base.restitution = {0.9, 1.5}; }),
              HasSubstr("base.restitution[1] must be in [0, 1]"));
  EXPECT_THAT(problems([](Spec& s) { s.system.base.restitution = {0.9}; }),
              HasSubstr("base.restitution must have one value per species"));
  EXPECT_THAT(problems([](Spec& s) { s.system.lid_restitution = 0; }), HasSubstr("lid.restitution"));
  EXPECT_THAT(problems([](Spec& s) { s.run.initial_temperature = 0; }),
              HasSubstr("run.initial_temperature"));
  EXPECT_THAT(problems([](Spec& s) { s.run.relax_time = -1; }), HasSubstr("run.relax_time"));
  EXPECT_THAT(problems([](Spec& s) { s.run.time = 0; }), HasSubstr("run.time must be positive"));
  EXPECT_THAT(problems([](Spec& s) { s.run.sample_interval = 0; }), HasSubstr("run.sample_interval"));
  EXPECT_THAT(problems([](Spec& s) { s.run.sample_interval = 1e-9; }),
              HasSubstr("run.sample_interval"));  // 10^11 samples: would exhaust memory
  EXPECT_THAT(problems([](Spec& s) { s.run.snapshot_interval = -1; }),
              HasSubstr("run.snapshot_interval"));
  EXPECT_THAT(problems([](Spec& s) { s.run.vacf_waiting_times = {10, 1200}; }),
              HasSubstr("vacf.waiting_times: 1200 is beyond run.time = 100"));
  EXPECT_THAT(problems([](Spec& s) { s.run.vacf_origins = 0; }), HasSubstr("vacf.origins"));
  EXPECT_THAT(problems([](Spec& s) { s.run.vacf_origin_spacing = 0; }), HasSubstr("vacf.origin_spacing"));
  EXPECT_THAT(problems([](Spec& s) {
                s.run.vacf_origins = 11;
                s.run.vacf_waiting_times = {95};
              }),
              HasSubstr("vacf.waiting_times: the last time origin for 95"));
  EXPECT_THAT(problems([](Spec& s) { s.run.profile_bins = 0; }), HasSubstr("profiles.bins"));
  EXPECT_THAT(problems([](Spec& s) { s.system.number_density = 1e-310; }),
              HasSubstr("system.number_density must be at least 1e-9"));
  EXPECT_THAT(problems([](Spec& s) { s.run.sample_interval = 150; }),
              HasSubstr("run.sample_interval = 150 is longer than run.time = 100"));
  EXPECT_THAT(problems([](Spec& s) { s.run.vacf_waiting_times = {10.5}; }),
              HasSubstr("vacf.waiting_times: 10.5 is not a multiple of run.sample_interval = 1"));
  EXPECT_THAT(problems([](Spec& s) {
                s.run.vacf_origins = 3;
                s.run.vacf_origin_spacing = 0.3;
              }),
              HasSubstr("vacf.origin_spacing = 0.3 is not a multiple of run.sample_interval = 1"));
  EXPECT_THAT(problems([](Spec& s) { s.system.box_aspect = {1e-12, 1, 1}; }),
              HasSubstr("system.box_aspect[0] (x) must be in [1e-4, 1e4] (got 1e-12)"));
  EXPECT_THAT(problems([](Spec& s) { s.system.box_aspect = {1e-3, 1, 1}; }),
              HasSubstr("the box is too small: its x edge"));
  EXPECT_THAT(problems([](Spec& s) { s.system.box_aspect = {1000, 1000, 1}; }),
              HasSubstr("the box is too low"));
  EXPECT_THAT(problems([](Spec& s) { s.system.base.amplitude = 1e6; }), HasSubstr("the box is too low"));
  EXPECT_THAT(problems([](Spec& s) { s.system.species[1].mass = 1e-40; }),
              HasSubstr("species masses may differ by at most a factor of 1e6"));
  EXPECT_THAT(problems([](Spec& s) { s.system.restitution[2] = std::nan(""); }),
              HasSubstr("collisions.restitution[1][0]"));
}

TEST(Spec, PackingAtOrAboveClosePackingRejected) {
  Spec s = default_binary_spec();
  // phi = n pi / 6 for unit spheres: close packing at n = sqrt(2).
  s.system.number_density = std::numbers::sqrt2 * 1.0001;
  std::string all;
  for (const auto& p : validate(s)) all += p;
  EXPECT_THAT(all, AllOf(HasSubstr("system.number_density"), HasSubstr("close packing")));
  s.system.number_density = 1.0;  // phi = 0.52: placement is the engine's problem
  EXPECT_TRUE(validate(s).empty());
}

// A steered matrix is checked by the same sentences as the config's.
TEST(Spec, ASteeredRestitutionMatrixIsCheckedLikeTheConfigs) {
  EXPECT_TRUE(validate_restitution({0.9, 0.8, 0.8, 0.7}, 2).empty());
  auto all = [](const std::vector<std::string>& problems) {
    std::string text;
    for (const auto& p : problems) text += p + "\n";
    return text;
  };
  EXPECT_THAT(all(validate_restitution({0.9, 0.8, 0.7, 0.7}, 2)),
              HasSubstr("collisions.restitution must be symmetric: [0][1] = 0.8 but [1][0] = 0.7"));
  EXPECT_THAT(all(validate_restitution({1.2, 1.2, 1.2, 1.2}, 2)),
              HasSubstr("collisions.restitution must be in (0, 1] (got 1.2)"));
  EXPECT_THAT(all(validate_restitution({0.9, 0.9, 0.9}, 2)), HasSubstr("must be a 2 x 2 matrix"));
  Spec s = default_binary_spec();
  s.system.restitution = {0.9, 0.8, 0.7, 0.7};
  EXPECT_EQ(validate(s), validate_restitution(s.system.restitution, 2));
}

TEST(Spec, OnlyTheMovingPlatesSurfaceRisesAboveZero) {
  EXPECT_EQ(plate_surface_top(PlateModel::moving, 0.25), 0.25);
  EXPECT_EQ(plate_surface_top(PlateModel::velocity_kick, 0.25), 0.0);
}

}  // namespace
}  // namespace granmix
