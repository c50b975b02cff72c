// TOML config -> Spec: every bad input gives a clear error naming the key
// (and its line); good input gives the spec it describes.
#include "io/config.hpp"

#include <gmock/gmock.h>
#include <unistd.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "config_support.hpp"
#include "granmix/spec.hpp"

namespace granmix::io {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

using test::error_of;
using test::spec_of;

void expect_same(const Spec& a, const Spec& b) {
  const SystemSpec &x = a.system, &y = b.system;
  EXPECT_EQ(x.particles, y.particles);
  EXPECT_EQ(x.number_density, y.number_density);
  EXPECT_EQ(x.box_aspect, y.box_aspect);
  EXPECT_EQ(x.boundary, y.boundary);
  EXPECT_EQ(x.gravity, y.gravity);
  ASSERT_EQ(x.species.size(), y.species.size());
  for (std::size_t i = 0; i < x.species.size(); ++i) {
    EXPECT_EQ(x.species[i].name, y.species[i].name);
    EXPECT_EQ(x.species[i].mass, y.species[i].mass);
    EXPECT_EQ(x.species[i].diameter, y.species[i].diameter);
    EXPECT_EQ(x.species[i].fraction, y.species[i].fraction);
  }
  EXPECT_EQ(x.restitution, y.restitution);
  EXPECT_EQ(x.tc, y.tc);
  EXPECT_EQ(x.base.amplitude, y.base.amplitude);
  EXPECT_EQ(x.base.frequency, y.base.frequency);
  EXPECT_EQ(x.base.restitution, y.base.restitution);
  EXPECT_EQ(x.base.model, y.base.model);
  EXPECT_EQ(x.lid_restitution, y.lid_restitution);
  EXPECT_EQ(x.cell_size, y.cell_size);
  const RunSpec &r = a.run, &s = b.run;
  EXPECT_EQ(r.seed, s.seed);
  EXPECT_EQ(r.initial_temperature, s.initial_temperature);
  EXPECT_EQ(r.relax_time, s.relax_time);
  EXPECT_EQ(r.time, s.time);
  EXPECT_EQ(r.sample_interval, s.sample_interval);
  EXPECT_EQ(r.snapshot_interval, s.snapshot_interval);
  EXPECT_EQ(r.vacf_waiting_times, s.vacf_waiting_times);
  EXPECT_EQ(r.vacf_origins, s.vacf_origins);
  EXPECT_EQ(r.vacf_origin_spacing, s.vacf_origin_spacing);
  EXPECT_EQ(r.profile_bins, s.profile_bins);
}

// ---- bad input --------------------------------------------------------------

TEST(Config, UnknownKeyNamesKeyAndLine) {
  const std::string msg = error_of("[system]\nparticles = 100\npartcles = 5\n");
  EXPECT_THAT(msg, HasSubstr("test.toml:3:"));
  EXPECT_THAT(msg, HasSubstr("unknown key 'system.partcles'"));
  EXPECT_THAT(msg, HasSubstr("did you mean 'system.particles'?"));
}

TEST(Config, UnknownSectionRejected) {
  const std::string msg = error_of("[sytem]\nparticles = 100\n");
  EXPECT_THAT(msg, AllOf(HasSubstr("test.toml:1:"), HasSubstr("unknown section [sytem]"),
                         HasSubstr("did you mean [system]?")));
}

TEST(Config, KeyInWrongSectionSuggestsItsSection) {
  const std::string msg = error_of("[run]\nwaiting_times = [10]\n");
  EXPECT_THAT(msg, AllOf(HasSubstr("test.toml:2:"), HasSubstr("unknown key 'run.waiting_times'"),
                         HasSubstr("did you mean 'vacf.waiting_times'?")));
  EXPECT_THAT(error_of("seed = 3\n"), HasSubstr("did you mean 'run.seed'?"));
}

TEST(Config, UnknownKeyInSpeciesRejected) {
  const std::string msg = error_of(
      "[[species]]\nname = \"A\"\nfraction = 0.5\n[[species]]\nname = \"B\"\nmas = 0.1\n"
      "fraction = 0.5\n");
  EXPECT_THAT(msg, AllOf(HasSubstr("test.toml:6:"), HasSubstr("unknown key 'mas' in species[1]"),
                         HasSubstr("(did you mean 'mass'?)")));
}

TEST(Config, WrongTypeIsRejected) {
  EXPECT_THAT(error_of("[run]\nseed = \"7\"\n"),
              AllOf(HasSubstr("test.toml:2:"), HasSubstr("run.seed must be an integer, got string")));
  EXPECT_THAT(error_of("[system]\nnumber_density = true\n"),
              HasSubstr("system.number_density must be a number, got boolean"));
  EXPECT_THAT(error_of("[system]\nboundary = 3\n"),
              HasSubstr("system.boundary must be a string, got integer 3"));
  EXPECT_THAT(error_of("[vacf]\nwaiting_times = [10, \"x\"]\n"),
              HasSubstr("vacf.waiting_times[1] must be a number, got string"));
  EXPECT_THAT(error_of("[system]\nbox_aspect = [1, 1]\n"),
              HasSubstr("system.box_aspect must be an array of 3 numbers"));
  EXPECT_THAT(error_of("[run]\nseed = 1.5\n"),
              HasSubstr("run.seed must be an integer, got floating-point 1.5"));
  EXPECT_THAT(error_of("system = 3\n"), HasSubstr("'system' must be a section"));
  EXPECT_THAT(error_of("[species]\nname = \"A\"\n"),
              HasSubstr("species must be an array of tables ([[species]] sections)"));
}

TEST(Config, BadEnumNamesTheChoices) {
  EXPECT_THAT(error_of("[system]\nboundary = \"vibrate\"\n"),
              HasSubstr("system.boundary must be \"vibrated\" or \"periodic\" (got \"vibrate\")"));
  EXPECT_THAT(error_of("[base]\nmodel = \"kick\"\n"),
              HasSubstr("base.model must be \"moving\" or \"velocity-kick\""));
}

TEST(Config, SyntaxErrorNamesLine) {
  const std::string msg = error_of("[system]\nparticles = 100\nnumber_density = \n");
  EXPECT_THAT(msg, AllOf(HasSubstr("test.toml:3:"), HasSubstr("TOML syntax error")));
  EXPECT_THAT(error_of("[run]\nseed = 1\nseed = 2\n"), HasSubstr("TOML syntax error"));
}

TEST(Config, ZeroParticlesRejected) {
  const std::string msg = error_of("[system]\nparticles = 0\n");
  EXPECT_THAT(msg, AllOf(HasSubstr("test.toml:2:"), HasSubstr("system.particles must be at least 1 (got 0)")));
  EXPECT_THAT(error_of("[system]\nparticles = -5\n"),
              HasSubstr("system.particles must be at least 1 (got -5)"));
}

TEST(Config, FractionsNotSummingToOneRejected) {
  const std::string msg = error_of(
      "[[species]]\nmass = 1\nfraction = 0.5\n[[species]]\nmass = 0.1\nfraction = 0.4\n");
  EXPECT_THAT(msg, AllOf(HasSubstr("test.toml:1:"), HasSubstr("species fractions must sum to 1 (got 0.9)")));
}

TEST(Config, SomeFractionsMissingRejected) {
  EXPECT_THAT(error_of("[[species]]\nfraction = 0.5\n[[species]]\nmass = 0.1\n"),
              HasSubstr("species[1].fraction is missing"));
}

TEST(Config, RestitutionAboveOneRejected) {
  EXPECT_THAT(error_of("[collisions]\nrestitution = 1.2\n"),
              AllOf(HasSubstr("test.toml:2:"), HasSubstr("collisions.restitution must be in (0, 1] (got 1.2)")));
  EXPECT_THAT(error_of("[collisions]\nrestitution = [[0.9, 1.2], [1.2, 0.9]]\n"),
              HasSubstr("collisions.restitution[0][1] must be in (0, 1] (got 1.2)"));
  EXPECT_THAT(error_of("[collisions]\nrestitution = [0.9, 1.1]\n"),
              HasSubstr("collisions.restitution[1][1] must be in (0, 1] (got 1.1)"));
}

TEST(Config, RestitutionZeroOrNegativeRejected) {
  EXPECT_THAT(error_of("[collisions]\nrestitution = 0\n"),
              HasSubstr("collisions.restitution must be in (0, 1] (got 0)"));
  EXPECT_THAT(error_of("[lid]\nrestitution = -0.5\n"), HasSubstr("lid.restitution must be in (0, 1]"));
  EXPECT_THAT(error_of("[base]\nrestitution = [0.9, 0]\n"),
              HasSubstr("base.restitution[1] = 0 (completely inelastic) needs a plate that carries the grains it "
                        "stops: system.gravity > 0, base.model = \"moving\" and base.rest_speed > 0"));
  EXPECT_THAT(error_of("[base]\nrestitution = [0.9, -0.1]\n"), HasSubstr("base.restitution[1] must be in [0, 1]"));
}

// Grains carried by the plate: base.rest_speed, derived when left out, and
// the combinations that cannot carry them.
TEST(Config, RestSpeedIsDerivedUnderGravityAndRefusedWhereNoGrainCanRide) {
  const Spec derived = spec_of("[system]\ngravity = 1\n");
  EXPECT_FALSE(derived.system.base.rest_speed.has_value());
  const double omega = 2.0 * M_PI;
  EXPECT_DOUBLE_EQ(rest_speed_of(derived.system), (1.0 + 0.1 * omega * omega) * 1e-5);
  EXPECT_EQ(rest_speed_of(spec_of("").system), 0.0);  // no gravity: none rides
  EXPECT_EQ(rest_speed_of(spec_of("[system]\ngravity = 1\n[base]\nmodel = \"velocity-kick\"\n").system), 0.0);
  EXPECT_EQ(*spec_of("[base]\nrest_speed = 0.01\n").system.base.rest_speed, 0.01);
  EXPECT_THAT(error_of("[base]\nrest_speed = -1\n"),
              HasSubstr("base.rest_speed must be zero (no grain rides the plate) or positive (got -1)"));
  EXPECT_THAT(error_of("[system]\ngravity = 1\n[base]\nmodel = \"velocity-kick\"\nrest_speed = 0.001\n"),
              HasSubstr("base.rest_speed = 0.001 asks the plate to carry grains, which the fixed velocity-kick plane "
                        "cannot"));
  // rough spheres do not ride: none derived, none accepted
  EXPECT_EQ(rest_speed_of(spec_of("[system]\ngravity = 1\n[collisions]\ntangential_restitution = 0.5\n").system), 0.0);
  EXPECT_THAT(error_of("[system]\ngravity = 1\n[lid]\ntangential_restitution = 0\n[base]\nrest_speed = 0.001\n"),
              HasSubstr("base.rest_speed = 0.001 asks the plate to carry grains, which rough spheres cannot ride"));
  // completely inelastic walls need a plate that carries what they stop
  EXPECT_EQ(spec_of("[system]\ngravity = 1\n[base]\nrestitution = 0\n").system.base.restitution,
            (std::vector<double>{0.0, 0.0}));
  EXPECT_THAT(error_of("[system]\ngravity = 1\n[base]\nrestitution = 0\nrest_speed = 0\n"),
              HasSubstr("base.restitution[0] = 0 (completely inelastic) needs a plate that carries"));
  // the resolved config says what it derived
  const Config c = load_config_string("[system]\ngravity = 1\n", {}, "test.toml");
  EXPECT_THAT(c.resolved_toml, HasSubstr("# rest_speed omitted: (g + A omega^2) tc = "));
}

TEST(Config, RestitutionMatrixShapeAndSymmetryChecked) {
  EXPECT_THAT(error_of("[collisions]\nrestitution = [[0.9, 0.8], [0.7, 0.9]]\n"),
              HasSubstr("collisions.restitution must be symmetric"));
  EXPECT_THAT(error_of("[collisions]\nrestitution = [[0.9, 0.8, 0.8], [0.8, 0.9, 0.9]]\n"),
              HasSubstr("collisions.restitution[0] must have 2 entries, got 3"));
  EXPECT_THAT(error_of("[collisions]\nrestitution = [[0.9, 0.9]]\n"),
              HasSubstr("must be a 2 x 2 matrix"));
  EXPECT_THAT(error_of("[collisions]\nrestitution = [0.9, 0.9, 0.9]\n"),
              HasSubstr("has 3 like-pair values but there are 2 species"));
}

TEST(Config, NonPositiveMassRejected) {
  const std::string msg = error_of(
      "[[species]]\nmass = 1\nfraction = 0.5\n[[species]]\nmass = 0\nfraction = 0.5\n");
  EXPECT_THAT(msg, AllOf(HasSubstr("test.toml:5:"), HasSubstr("species[1].mass must be positive (got 0)")));
  EXPECT_THAT(error_of("[[species]]\nmass = -1\n"), HasSubstr("species[0].mass must be positive"));
}

TEST(Config, NonPositiveDiameterRejected) {
  EXPECT_THAT(error_of("[[species]]\ndiameter = 0\n"), HasSubstr("species[0].diameter must be positive"));
}

TEST(Config, WaitingTimeBeyondRunRejected) {
  const std::string msg = error_of("[run]\ntime = 1000\n[vacf]\nwaiting_times = [10, 1200]\n");
  EXPECT_THAT(msg, AllOf(HasSubstr("test.toml:4:"),
                         HasSubstr("vacf.waiting_times: 1200 is beyond run.time = 1000")));
}

TEST(Config, DensityAboveClosePackingRejected) {
  EXPECT_THAT(error_of("[system]\nnumber_density = 2.0\n"),
              AllOf(HasSubstr("system.number_density"), HasSubstr("close packing")));
}

TEST(Config, GravityInPeriodicBoxRejected) {
  EXPECT_THAT(error_of("[system]\nboundary = \"periodic\"\ngravity = 1.0\n"),
              HasSubstr("system.gravity applies only with system.boundary = \"vibrated\""));
}

TEST(Config, AllProblemsReportedInLineOrder) {
  const std::string msg = error_of("[system]\nparticles = 0\n[run]\ntime = -1\nsample_interval = 0\n");
  const auto a = msg.find("system.particles"), b = msg.find("run.time"), c = msg.find("run.sample_interval");
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  ASSERT_NE(c, std::string::npos);
  EXPECT_LT(a, b);
  EXPECT_LT(b, c);
  try {
    load_config_string("[system]\nparticles = 0\n[run]\ntime = -1\n", {}, "t");
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.problems().size(), 2u);
  }
}

TEST(Config, MissingFileRejected) {
  try {
    load_config("/nonexistent/granmix.toml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot read config '/nonexistent/granmix.toml'"));
  }
}

TEST(Config, AFileTooLargeToBeAConfigIsRefusedUnread) {
  try {
    load_config("/dev/zero");  // endless: read to the limit, then refused
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("larger than 1 MB"));
  }
}

TEST(Config, ErrorsInAFileNameTheFile) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("granmix_config_test_" + std::to_string(::getpid()) + ".toml");
  {
    std::ofstream(path) << "[system]\n\nparticles = 0\n";
  }
  try {
    load_config(path);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path.string() + ":3: system.particles must be at least 1"));
  }
  std::filesystem::remove(path);
}

// ---- overrides ----------------------------------------------------------------

TEST(Config, OverrideSetsValue) {
  const Spec s = spec_of("[run]\nseed = 3\n", {"run.seed=7", "collisions.restitution=0.8",
                                                 "vacf.waiting_times=[10,20]"});
  EXPECT_EQ(s.run.seed, 7u);
  EXPECT_EQ(s.system.restitution, std::vector<double>(4, 0.8));
  EXPECT_EQ(s.run.vacf_waiting_times, (std::vector<double>{10, 20}));
}

TEST(Config, OverrideLaterWins) {
  EXPECT_EQ(spec_of("", {"run.seed=7", "run.seed=9"}).run.seed, 9u);
}

TEST(Config, OverrideBareWordIsAString) {
  const Spec s = spec_of("", {"system.boundary=periodic"});
  EXPECT_EQ(s.system.boundary, Boundary::periodic);
  EXPECT_EQ(spec_of("", {"base.model=velocity-kick"}).system.base.model, PlateModel::velocity_kick);
  EXPECT_EQ(spec_of("", {"system.boundary=\"periodic\""}).system.boundary, Boundary::periodic);
}

TEST(Config, OverrideSpeciesByIndex) {
  const Spec s = spec_of("", {"species[1].mass=0.25", "species[0].name=heavy"});
  EXPECT_EQ(s.system.species[1].mass, 0.25);
  EXPECT_EQ(s.system.species[0].name, "heavy");
  EXPECT_EQ(s.system.species[0].mass, 1.0);
  EXPECT_THAT(error_of("", {"species[2].mass=1"}), HasSubstr("only 2 species"));
}

TEST(Config, OverrideUnknownKeyRejected) {
  const std::string msg = error_of("", {"system.partcles=5"});
  EXPECT_THAT(msg, AllOf(HasSubstr("--set system.partcles=5"), HasSubstr("unknown key 'system.partcles'"),
                         HasSubstr("did you mean 'system.particles'?")));
  EXPECT_THAT(error_of("", {"sytem.particles=5"}), HasSubstr("unknown section 'sytem'"));
  EXPECT_THAT(error_of("", {"run.seed"}), HasSubstr("expected the form section.key=value"));
  EXPECT_THAT(error_of("", {"seed=5"}), HasSubstr("expected the form section.key=value"));
  EXPECT_THAT(error_of("", {"run.seed="}), HasSubstr("missing value"));
  EXPECT_THAT(error_of("", {"species.mass=1"}), HasSubstr("species[i].mass"));
  // A species key outside [[species]] points there.
  EXPECT_THAT(error_of("[system]\nmass = 1\n"), HasSubstr("did you mean 'species[i].mass'?"));
}

TEST(Config, OverrideIsValidatedAndNamed) {
  const std::string msg = error_of("[system]\nparticles = 100\n", {"system.particles=0"});
  EXPECT_THAT(msg, AllOf(HasSubstr("--set system.particles=0"),
                         HasSubstr("system.particles must be at least 1 (got 0)")));
  EXPECT_THAT(error_of("", {"collisions.restitution=1.2"}),
              AllOf(HasSubstr("--set collisions.restitution=1.2"), HasSubstr("(got 1.2)")));
  EXPECT_THAT(error_of("", {"run.seed=x y"}), HasSubstr("not valid TOML"));
  EXPECT_THAT(error_of("", {"run.seed=abc"}), HasSubstr("run.seed must be an integer, got string \"abc\""));
}

// In a periodic box the plate and the lid do not exist: a --set of either is
// refused like gravity there, never ignored in silence. A [base]
// table in the file stays allowed, so that a vibrated config can be run
// periodic with --set system.boundary=periodic.
TEST(Config, OverrideOfThePlateOrLidInAPeriodicBoxIsRefused) {
  EXPECT_THAT(error_of("[system]\nboundary = \"periodic\"\n", {"base.amplitude=0.2"}),
              AllOf(HasSubstr("--set base.amplitude=0.2"), HasSubstr("no effect"), HasSubstr("periodic")));
  EXPECT_THAT(error_of("", {"system.boundary=periodic", "lid.restitution=0.5"}), HasSubstr("lid.restitution"));
  EXPECT_THAT(error_of("", {"system.boundary=periodic", "base.restitution=[0.9,0.8]"}), HasSubstr("no effect"));
  EXPECT_EQ(spec_of("[base]\namplitude = 0.2\n", {"system.boundary=periodic"}).system.boundary,
            Boundary::periodic);
  EXPECT_EQ(spec_of("", {"base.amplitude=0.2"}).system.base.amplitude, 0.2);
}

TEST(Config, OverrideKeyMustBeSpelledExactly) {
  // empty parts are not skipped: none of these sets system.particles
  for (const char* key : {"system..particles=3", ".system.particles=3", "species[01].mass=2"})
    EXPECT_THAT(error_of("", {key}), HasSubstr("expected the form section.key=value")) << key;
}

TEST(Config, AnErrorInsideAnOverriddenArrayNamesTheOverride) {
  // the element's node carries line 1 of the --set's own document, which was
  // reported as line 1 of the config file
  const std::string msg = error_of("[run]\nseed = 3\n", {"vacf.waiting_times=[10,\"a\"]"});
  EXPECT_THAT(msg, HasSubstr("--set vacf.waiting_times=[10,\"a\"]: vacf.waiting_times[1] must be a number"));
  EXPECT_THAT(msg, Not(HasSubstr(":1:")));
}

TEST(Config, AProblemOfAWholeArrayThatAnOverrideChangedNamesTheOverride) {
  // fractions summing to 1.1 after --set species[0].fraction=0.6 were blamed
  // on the file's [[species]] line
  const std::string file =
      "[[species]]\nname = \"A\"\nfraction = 0.5\n[[species]]\nname = \"B\"\nmass = 0.1\nfraction = 0.5\n";
  const std::string msg = error_of(file, {"species[0].fraction=0.6"});
  EXPECT_THAT(msg, HasSubstr("--set species[0].fraction=0.6: species fractions must sum to 1 (got 1.1)"));
  EXPECT_THAT(msg, Not(HasSubstr("test.toml:")));
}

// ---- good input ----------------------------------------------------------------

TEST(Config, EmptyConfigGivesDefaults) { expect_same(spec_of(""), default_binary_spec()); }

TEST(Config, SpeciesOmittedGivesThePapersPair) {
  const Spec s = spec_of("[system]\nparticles = 100\n");
  ASSERT_EQ(s.system.species.size(), 2u);
  EXPECT_EQ(s.system.species[0].mass, 1.0);
  EXPECT_EQ(s.system.species[1].mass, 0.1);
  EXPECT_EQ(s.system.particles, 100u);
}

TEST(Config, SpeciesFractionsOmittedAreEqual) {
  const Spec s = spec_of("[[species]]\nmass = 1\n[[species]]\nmass = 2\n[[species]]\nmass = 3\n");
  ASSERT_EQ(s.system.species.size(), 3u);
  for (const auto& sp : s.system.species) EXPECT_DOUBLE_EQ(sp.fraction, 1.0 / 3.0);
  EXPECT_EQ(s.system.species[0].name, "A");
  EXPECT_EQ(s.system.species[2].name, "C");
  EXPECT_EQ(s.system.restitution, std::vector<double>(9, 0.9));
}

TEST(Config, OneSpecies) {
  const Spec s = spec_of("[[species]]\nname = \"grain\"\n[collisions]\nrestitution = [0.7]\n");
  ASSERT_EQ(s.system.species.size(), 1u);
  EXPECT_EQ(s.system.species[0].fraction, 1.0);
  EXPECT_EQ(s.system.restitution, std::vector<double>{0.7});
}

TEST(Config, LikeRestitutionArrayGivesMeanForUnlikePairs) {
  const Spec s = spec_of("[collisions]\nrestitution = [0.8, 0.9]\n");
  ASSERT_EQ(s.system.restitution.size(), 4u);
  EXPECT_EQ(s.system.restitution[0], 0.8);
  EXPECT_EQ(s.system.restitution[3], 0.9);
  EXPECT_DOUBLE_EQ(s.system.restitution[1], 0.85);
  EXPECT_EQ(s.system.restitution[2], s.system.restitution[1]);
}

TEST(Config, FullRestitutionMatrixAccepted) {
  const Spec s = spec_of("[collisions]\nrestitution = [[0.8, 0.7], [0.7, 0.95]]\n");
  EXPECT_EQ(s.system.restitution, (std::vector<double>{0.8, 0.7, 0.7, 0.95}));
}

TEST(Config, BaseRestitutionNumberOrPerSpecies) {
  EXPECT_TRUE(spec_of("").system.base.restitution.empty());
  EXPECT_EQ(spec_of("[base]\nrestitution = 0.7\n").system.base.restitution, (std::vector<double>{0.7, 0.7}));
  EXPECT_EQ(spec_of("[base]\nrestitution = [0.7, 0.8]\n").system.base.restitution,
            (std::vector<double>{0.7, 0.8}));
}

TEST(Config, IntegersWhereNumbersAreExpected) {
  const Spec s = spec_of("[system]\nnumber_density = 1\nbox_aspect = [1, 2, 3]\n[run]\ntime = 200\n");
  EXPECT_EQ(s.system.number_density, 1.0);
  EXPECT_EQ(s.system.box_aspect, (std::array<double, 3>{1, 2, 3}));
  EXPECT_EQ(s.run.time, 200.0);
  // And whole floats where integers are expected.
  EXPECT_EQ(spec_of("[system]\nparticles = 5e3\n").system.particles, 5000u);
}

TEST(Config, EverySectionRead) {
  const Spec s = spec_of(R"(
[system]
particles = 300
number_density = 0.05
box_aspect = [1, 1, 4]
boundary = "vibrated"
gravity = 0.5
cell_size = 2.5
[[species]]
name = "big"
mass = 8
diameter = 2
fraction = 0.25
[[species]]
name = "small"
mass = 1
diameter = 1
fraction = 0.75
[collisions]
restitution = 0.85
tc = 0
[base]
amplitude = 0.2
frequency = 2
restitution = [0.6, 0.7]
model = "velocity-kick"
[lid]
restitution = 0.5
[run]
seed = 42
initial_temperature = 2
relax_time = 0
time = 50
sample_interval = 0.25
snapshot_interval = 10
[vacf]
waiting_times = [0, 5]
origins = 3
origin_spacing = 0.5
[profiles]
bins = 10
)");
  EXPECT_EQ(s.system.particles, 300u);
  EXPECT_EQ(s.system.number_density, 0.05);
  EXPECT_EQ(s.system.box_aspect, (std::array<double, 3>{1, 1, 4}));
  EXPECT_EQ(s.system.gravity, 0.5);
  EXPECT_EQ(s.system.cell_size, 2.5);
  EXPECT_EQ(s.system.species[0].name, "big");
  EXPECT_EQ(s.system.species[0].diameter, 2.0);
  EXPECT_EQ(s.system.species[1].fraction, 0.75);
  EXPECT_EQ(s.system.restitution, std::vector<double>(4, 0.85));
  EXPECT_EQ(s.system.tc, 0.0);
  EXPECT_EQ(s.system.base.amplitude, 0.2);
  EXPECT_EQ(s.system.base.frequency, 2.0);
  EXPECT_EQ(s.system.base.restitution, (std::vector<double>{0.6, 0.7}));
  EXPECT_EQ(s.system.base.model, PlateModel::velocity_kick);
  EXPECT_EQ(s.system.lid_restitution, 0.5);
  EXPECT_EQ(s.run.seed, 42u);
  EXPECT_EQ(s.run.initial_temperature, 2.0);
  EXPECT_EQ(s.run.relax_time, 0.0);
  EXPECT_EQ(s.run.time, 50.0);
  EXPECT_EQ(s.run.sample_interval, 0.25);
  EXPECT_EQ(s.run.snapshot_interval, 10.0);
  EXPECT_EQ(s.run.vacf_waiting_times, (std::vector<double>{0, 5}));
  EXPECT_EQ(s.run.vacf_origins, 3);
  EXPECT_EQ(s.run.vacf_origin_spacing, 0.5);
  EXPECT_EQ(s.run.profile_bins, 10);
}

TEST(Config, EnsembleSectionAcceptedAndIgnored) {
  const Config c = load_config_string(
      "[ensemble]\nreplicas = 40\nsweep = { \"collisions.restitution\" = [0.8, 0.9] }\nanything = 1\n");
  expect_same(c.spec, default_binary_spec());
  EXPECT_THAT(c.ensemble_toml, AllOf(HasSubstr("replicas = 40"), HasSubstr("collisions.restitution")));
  EXPECT_THAT(c.resolved_toml, Not(HasSubstr("ensemble")));
  EXPECT_TRUE(load_config_string("").ensemble_toml.empty());
}

TEST(Config, ResolvedConfigRoundTrips) {
  const Config a = load_config_string(
      "[[species]]\nname = \"x\\\"y\"\nmass = 3\nfraction = 0.3\n[[species]]\nmass = 0.1\nfraction = 0.7\n"
      "[collisions]\nrestitution = [0.8, 0.95]\ntc = 1e-6\n[base]\nrestitution = [0.5, 0.6]\n",
      {"run.seed=11", "run.sample_interval=0.5", "vacf.waiting_times=[1, 2.5]", "system.boundary=periodic"});
  EXPECT_THAT(a.resolved_toml, AllOf(HasSubstr("[system]"), HasSubstr("[[species]]"), HasSubstr("[run]"),
                                     HasSubstr("# --set run.seed=11"), HasSubstr("seed = 11")));
  const Config b = load_config_string(a.resolved_toml);
  expect_same(a.spec, b.spec);
  // And the default (base.restitution omitted) survives too.
  const Config c = load_config_string("");
  expect_same(load_config_string(c.resolved_toml).spec, c.spec);
}

TEST(Config, AssetsParse) {
  const std::filesystem::path dir = GRANMIX_ASSETS_DIR;
  const Config quick = load_config(dir / "quick.toml");
  EXPECT_EQ(quick.spec.system.particles, 50000u);
  EXPECT_EQ(quick.spec.system.boundary, Boundary::vibrated);
  EXPECT_EQ(quick.spec.run.sample_interval, 0.5);
  EXPECT_EQ(quick.spec.run.vacf_waiting_times, (std::vector<double>{10, 50, 100, 200}));

  const Config paper = load_config(dir / "paper.toml");
  EXPECT_EQ(paper.spec.system.particles, 500000u);
  EXPECT_EQ(paper.spec.system.number_density, 0.02);
  EXPECT_EQ(paper.spec.system.restitution, std::vector<double>(4, 0.9));
  EXPECT_EQ(paper.spec.system.base.amplitude, 0.1);
  EXPECT_EQ(paper.spec.system.base.frequency, 1.0);
  EXPECT_EQ(paper.spec.run.relax_time, 100.0);
  EXPECT_EQ(paper.spec.run.time, 1000.0);
  EXPECT_EQ(paper.spec.run.vacf_waiting_times, (std::vector<double>{10, 50, 100, 200}));
  ASSERT_EQ(paper.spec.system.species.size(), 2u);
  EXPECT_EQ(paper.spec.system.species[1].mass, 0.1);
  EXPECT_THAT(paper.ensemble_toml, AllOf(HasSubstr("replicas = 40"), HasSubstr("collisions.restitution")));

  const Config hcs = load_config(dir / "hcs.toml");
  EXPECT_EQ(hcs.spec.system.boundary, Boundary::periodic);
  EXPECT_EQ(hcs.spec.system.particles, 20000u);
  EXPECT_EQ(hcs.spec.run.time, 200.0);

  for (const Config* c : {&quick, &paper, &hcs}) {
    EXPECT_TRUE(validate(c->spec).empty());
    expect_same(load_config_string(c->resolved_toml).spec, c->spec);
  }
}

TEST(Config, KnownKeysListsTheContract) {
  const auto& k = known_keys();
  for (const char* key : {"system.particles", "system.number_density", "system.box_aspect",
                          "system.boundary", "system.gravity", "species.name", "species.mass",
                          "species.diameter", "species.fraction", "collisions.restitution",
                          "collisions.tc", "base.amplitude", "base.frequency", "base.restitution",
                          "base.model", "lid.restitution", "run.seed", "run.initial_temperature",
                          "run.relax_time", "run.time", "run.sample_interval",
                          "run.snapshot_interval", "vacf.waiting_times"})
    EXPECT_NE(std::find(k.begin(), k.end(), key), k.end()) << key;
}

// The config table (src/io/config_keys.cpp) is the contract; the commented
// asset and the README's key list document it. A key added to the table
// without its line in assets/quick.toml and its name in the README fails here.
TEST(Config, EveryKeyIsDocumentedInTheQuickConfigAndTheReadme) {
  const std::filesystem::path assets = GRANMIX_ASSETS_DIR;
  auto read = [](const std::filesystem::path& p) {
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string quick = read(assets / "quick.toml");
  std::string readme = read(assets.parent_path() / "README.md");
  std::replace(readme.begin(), readme.end(), '\n', ' ');
  ASSERT_FALSE(quick.empty());
  ASSERT_FALSE(readme.empty());
  for (const std::string& path : known_keys()) {
    if (path == "ensemble.*") continue;
    const std::string section = path.substr(0, path.find('.')), name = path.substr(path.find('.') + 1);
    const std::string header = section == "species" ? "[[species]]" : "[" + section + "]";
    // quick.toml: `name = ...` (or commented out, `# name = ...`) inside the section
    const std::size_t start = quick.find("\n" + header);
    ASSERT_NE(start, std::string::npos) << header;
    const std::size_t end = std::min(quick.find("\n[", start + 1), quick.size());
    const std::string body = quick.substr(start, end - start);
    EXPECT_TRUE(body.find("\n" + name + " = ") != std::string::npos ||
                body.find("\n# " + name + " = ") != std::string::npos)
        << path << " is not in assets/quick.toml";
    // README: the name in the parenthesised list after `[section]`
    const std::size_t at = readme.find("`" + header + "` (");
    ASSERT_NE(at, std::string::npos) << header << " is not in the README's key list";
    const std::string list = readme.substr(at, readme.find(')', at) - at);
    EXPECT_NE(list.find(name), std::string::npos) << path << " is not in the README's key list";
  }
}

}  // namespace
}  // namespace granmix::io
