// The immutable description of a simulation: what the system is (SystemSpec)
// and how it is run and sampled (RunSpec). Plain structs with documented
// defaults, checked once by validate() before the engine touches them.
// The engine never reads files: src/io turns a TOML config into a Spec.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace granmix {

// Walls in z and periodicity. `vibrated` is the paper's box: periodic in x and
// y, a sinusoidally moving plate at the bottom, a lid at the top.
// `periodic` is periodic in all three directions (free cooling, HCS).
enum class Boundary { vibrated, periodic };

// How the bottom plate acts on a particle.
//  moving:        the true moving wall z_b(t) = A sin(omega tau); contact at the
//                 exact (transcendental) first touching time; the restitution
//                 law is applied in the plate's frame: v' - v_b = -e_w (v - v_b).
//  velocity_kick: the paper's model: a fixed plane at z = 0 that hands out the
//                 plate's current velocity, v_z' = -e_w (v_z - v_b(t)).
enum class PlateModel { moving, velocity_kick };

// How far the plate's surface rises above z = 0 with amplitude A: A for the
// moving plate, 0 for the velocity-kick plane, which stays at z = 0.
inline double plate_surface_top(PlateModel model, double amplitude) {
  return model == PlateModel::moving ? amplitude : 0.0;
}

struct SpeciesSpec {
  std::string name = "A";
  double mass = 1.0;
  double diameter = 1.0;
  double fraction = 1.0;  // number fraction; all fractions sum to 1
  // Moment of inertia I = inertia * mass * (diameter / 2)^2, in (0, 2/3]:
  // 2/5 for a solid sphere, 2/3 for a thin shell. Used by rough spheres only.
  double inertia = 0.4;
};

// How the normal restitution of a contact is found.
//  constant:     the configured coefficient (collisions.restitution,
//                base.restitution, lid.restitution).
//  viscoelastic: e(g_n) of viscoelastic spheres from the impact speed g_n
//                and the material constant viscoelastic_delta, for every
//                contact (pairs, plate, lid); the constant coefficients are
//                then unused (engine/src/viscoelastic.hpp, docs/model.md).
enum class RestitutionModel { constant, viscoelastic };

struct PlateSpec {
  double amplitude = 0.1;  // A
  double frequency = 1.0;  // f, omega = 2 pi f
  // Particle-plate restitution per species; empty means e_w = e_aa for each
  // species a (the paper's choice: "chosen to match the particle-particle CoR").
  std::vector<double> restitution;
  PlateModel model = PlateModel::moving;
  // Tangential restitution of particle-plate contacts per species, in
  // [-1, 1]; empty means -1 (smooth) for every species.
  std::vector<double> tangential_restitution;
  // Grains carried by the plate: a grain whose speed relative to the plate
  // after a contact is below rest_speed rides on it until the plate pulls
  // away faster than gravity (docs/model.md). Unset: rest_speed_of() derives
  // it; 0: no grain ever rides.
  std::optional<double> rest_speed;
};

struct SystemSpec {
  std::size_t particles = 1000;
  double number_density = 0.02;               // N / V
  std::array<double, 3> box_aspect{1.0, 1.0, 1.0};  // Lx : Ly : Lz
  Boundary boundary = Boundary::vibrated;
  double gravity = 0.0;                       // uniform, along -z (vibrated only)
  std::vector<SpeciesSpec> species;           // at least one
  // Full S x S restitution matrix, row-major, symmetric, entries in (0, 1].
  std::vector<double> restitution;
  // Tangential restitution of rough spheres, S x S like `restitution`,
  // entries in [-1, 1]: -1 smooth (no tangential impulse, the spheres never
  // spin), +1 perfectly rough. Empty means -1 for every pair.
  std::vector<double> tangential_restitution;
  RestitutionModel restitution_model = RestitutionModel::constant;
  // delta of the viscoelastic e(g_n) = 1 - C1 delta g_n^(1/5) + C2 delta^2 g_n^(2/5) - ...
  // for two spheres of the first species, in (velocity unit)^(-1/5), >= 0;
  // other pairs and the walls follow from their masses and radii
  // (viscoelastic_deltas below, docs/model.md).
  double viscoelastic_delta = 0.0;
  // TC model (Luding & McNamara, Granular Matter 1, 113 (1998)): a pair
  // collision is elastic when either partner collided less than tc ago.
  // 0 disables it.
  double tc = 1e-5;
  PlateSpec base;
  double lid_restitution = 1.0;
  double lid_tangential_restitution = -1.0;  // rough spheres at the lid; -1: smooth
  // Cell size in units of the largest diameter; 0 lets the engine choose.
  double cell_size = 0.0;
};

struct RunSpec {
  std::uint64_t seed = 1;
  double initial_temperature = 1.0;
  double relax_time = 100.0;  // elastic relaxation with the plate at rest
  double time = 1000.0;       // inelastic phase, tau in [0, time]
  double sample_interval = 1.0;
  double snapshot_interval = 0.0;  // 0: no particle snapshots
  std::vector<double> vacf_waiting_times{10.0, 50.0, 100.0, 200.0};
  // Time origins per waiting time: origins tau_w, tau_w + dt, ... with
  // dt = vacf_origin_spacing; the VACF is averaged over them.
  int vacf_origins = 1;
  double vacf_origin_spacing = 1.0;
  int profile_bins = 32;      // height profiles (vibrated)
};

struct Spec {
  SystemSpec system;
  RunSpec run;
};

// The paper's binary mixture: m_A = 1, m_B = 0.1, sigma = 1, half and half,
// e = 0.9 for every pair, N and the run lengths of a quick test.
Spec default_binary_spec();

// Restitution matrix from like-pair values: e_ij = (e_ii + e_jj) / 2 for i != j
// (the paper's rule for unlike pairs).
std::vector<double> restitution_from_like(const std::vector<double>& like);

// The full S x S tangential restitution matrix of a system: its own, or -1
// (smooth) for every pair when it gives none.
std::vector<double> tangential_matrix(const SystemSpec& sys);

// True when any contact has a tangential restitution other than -1: the
// spheres can spin.
bool is_rough(const SystemSpec& sys);

// The viscoelastic delta of each contact (collisions.viscoelastic_delta is
// that of two spheres of the first species; one material throughout):
// pair[a * S + b] for pair collisions, wall[a] for the plate and the lid.
struct ViscoelasticDeltas {
  std::vector<double> pair;
  std::vector<double> wall;
};
ViscoelasticDeltas viscoelastic_deltas(const SystemSpec& sys);

// The shortest text that reads back as the same double ("0.9", "1e-05",
// "nan", "inf"): for messages that quote a value and for written configs.
std::string shortest_text(double x);

// Every problem with the spec, one readable sentence each, naming the field
// ("system.particles must be at least 1, got 0"). Empty when the spec is valid.
std::vector<std::string> validate(const Spec& spec);

// The problems of a pair restitution matrix for `species` species (its part
// of validate(), also asked of a matrix steered in while a run runs).
std::vector<std::string> validate_restitution(const std::vector<double>& matrix, std::size_t species);
std::vector<std::string> validate_tangential_restitution(const std::vector<double>& matrix, std::size_t species);

// Particles of each species: round(fraction x N) for all but the last, which
// takes the rest (for a system that validate() accepts). A tiny fraction can
// give 0.
std::vector<std::size_t> species_counts(std::size_t particles, const std::vector<double>& fractions);
std::vector<std::size_t> species_counts(const SystemSpec& sys);

// The rest speed a run uses: base.rest_speed when set, else (g + A omega^2) tc
// for the moving plate under gravity (a grain leaving the plate slower than
// that would meet it again within 2 tc, where the TC model makes every
// contact elastic and the grain would bounce for ever), else 0: without
// gravity nothing holds a grain on the plate, the velocity-kick plane
// cannot carry one, and rough spheres do not ride (a carried grain does not
// spin).
double rest_speed_of(const SystemSpec& sys);

// The box's edges Lx, Ly, Lz: volume particles / number_density in the
// proportions of box_aspect (for a system that validate() accepts).
std::array<double, 3> box_edges(const SystemSpec& sys);

}  // namespace granmix
