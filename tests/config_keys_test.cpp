// The config rows of rough spheres and viscoelastic restitution
// (src/io/config_keys.cpp): the forms each key takes, the resolved TOML
// they are written back as, and the checks that name them.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "config_support.hpp"
#include "granmix/spec.hpp"
#include "io/config.hpp"

namespace granmix::io {
namespace {

using ::testing::HasSubstr;

using test::error_of;
using test::spec_of;

TEST(RoughKeys, LeftOutTheSpheresAreSmooth) {
  const Spec spec = spec_of("");
  EXPECT_TRUE(spec.system.tangential_restitution.empty());
  EXPECT_FALSE(is_rough(spec.system));
  EXPECT_EQ(tangential_matrix(spec.system), (std::vector<double>{-1, -1, -1, -1}));
  EXPECT_EQ(spec.system.species[0].inertia, 0.4);
  EXPECT_EQ(spec.system.restitution_model, RestitutionModel::constant);
}

TEST(RoughKeys, TangentialRestitutionTakesTheFormsOfRestitution) {
  EXPECT_EQ(spec_of("[collisions]\ntangential_restitution = 0.5\n").system.tangential_restitution,
            (std::vector<double>{0.5, 0.5, 0.5, 0.5}));
  EXPECT_EQ(spec_of("[collisions]\ntangential_restitution = [0.2, 0.6]\n").system.tangential_restitution,
            (std::vector<double>{0.2, 0.4, 0.4, 0.6}));
  EXPECT_EQ(spec_of("[collisions]\ntangential_restitution = [[1, 0], [0, -1]]\n").system.tangential_restitution,
            (std::vector<double>{1, 0, 0, -1}));
  EXPECT_EQ(spec_of("", {"collisions.tangential_restitution=1"}).system.tangential_restitution,
            (std::vector<double>{1, 1, 1, 1}));
  EXPECT_TRUE(is_rough(spec_of("[collisions]\ntangential_restitution = 0.5\n").system));
}

TEST(RoughKeys, TheWallsAndTheInertiaAreRead) {
  const Spec spec = spec_of(
      "[[species]]\nmass = 1\ninertia = 0.25\n[[species]]\nmass = 0.1\n"
      "[base]\ntangential_restitution = [0.3, -0.5]\n[lid]\ntangential_restitution = 1\n");
  EXPECT_EQ(spec.system.species[0].inertia, 0.25);
  EXPECT_EQ(spec.system.species[1].inertia, 0.4);
  EXPECT_EQ(spec.system.base.tangential_restitution, (std::vector<double>{0.3, -0.5}));
  EXPECT_EQ(spec.system.lid_tangential_restitution, 1.0);
  EXPECT_TRUE(is_rough(spec.system));
  EXPECT_EQ(spec_of("[base]\ntangential_restitution = 0.1\n").system.base.tangential_restitution,
            (std::vector<double>{0.1, 0.1}));
}

// The resolved TOML reads back as the same spec.
TEST(RoughKeys, TheResolvedConfigReadsBackTheSame) {
  const std::string text =
      "[[species]]\nmass = 1\ninertia = 0.25\n[[species]]\nmass = 0.1\n"
      "[collisions]\ntangential_restitution = [[0.2, 0.1], [0.1, 0.6]]\nrestitution_model = \"viscoelastic\"\n"
      "viscoelastic_delta = 0.05\n[base]\ntangential_restitution = [0.3, -0.5]\n[lid]\ntangential_restitution = 0.7\n";
  const Config first = load_config_string(text, {}, "test.toml");
  const Spec again = spec_of(first.resolved_toml);
  EXPECT_EQ(again.system.tangential_restitution, first.spec.system.tangential_restitution);
  EXPECT_EQ(again.system.base.tangential_restitution, first.spec.system.base.tangential_restitution);
  EXPECT_EQ(again.system.lid_tangential_restitution, 0.7);
  EXPECT_EQ(again.system.species[0].inertia, 0.25);
  EXPECT_EQ(again.system.restitution_model, RestitutionModel::viscoelastic);
  EXPECT_EQ(again.system.viscoelastic_delta, 0.05);
  // the constant coefficients are said to be unused
  EXPECT_THAT(first.resolved_toml, HasSubstr("unused: collisions.restitution_model = \"viscoelastic\""));
}

TEST(RoughKeys, ASmoothConfigIsWrittenWithMinusOne) {
  const std::string resolved = load_config_string("", {}, "test.toml").resolved_toml;
  EXPECT_THAT(resolved, HasSubstr("tangential_restitution = -1"));
  EXPECT_FALSE(is_rough(spec_of(resolved).system));
}

TEST(RoughKeys, BadValuesNameTheKey) {
  EXPECT_THAT(error_of("[collisions]\ntangential_restitution = [0.2, 0.6, 0.1]\n"),
              HasSubstr("collisions.tangential_restitution has 3 like-pair values but there are 2 species"));
  EXPECT_THAT(error_of("[collisions]\ntangential_restitution = [[0.5, 0.1], [0.2, 0.0]]\n"),
              HasSubstr("collisions.tangential_restitution must be symmetric"));
  EXPECT_THAT(error_of("[base]\ntangential_restitution = [0.5, 0.1, 0.2]\n"),
              HasSubstr("base.tangential_restitution must have one value per species (2), got 3"));
  EXPECT_THAT(error_of("[collisions]\nviscoelastic_delta = \"big\"\n"),
              HasSubstr("collisions.viscoelastic_delta must be a number"));
  EXPECT_THAT(error_of("[[species]]\nmass = 1\ninertia = -0.1\n"), HasSubstr("test.toml:3: species[0].inertia"));
}

}  // namespace
}  // namespace granmix::io
