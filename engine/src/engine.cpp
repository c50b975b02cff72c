#include "engine.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "collision_rules.hpp"
#include "granmix/simulation.hpp"
#include "viscoelastic.hpp"

namespace granmix {

using motion::kNever;

Engine::Engine(const Model& model, const RunParameters& parameters, const InitialState& init)
    : model_(model), parameters_(parameters) {
  set_up();
  const std::size_t n = model.particles;
  species_ = init.species;
  for (std::size_t i = 0; i < n; ++i) {
    Kinematics& k = kin_[i];
    for (int d = 0; d < 3; ++d) {
      k.r[d] = init.position[3 * i + d];
      k.v[d] = init.velocity[3 * i + d];
    }
    k.t = 0.0;
    k.counter = 0;
    k.cell = grid_.cell_of(k.r);
    grid_.insert(static_cast<std::uint32_t>(i), k.cell);
  }
  if (model.rough) {
    spin_ = init.angular_velocity;
    spin_.resize(3 * n, 0.0);
  }
  sort_by_cell();
}

Engine::Engine(const Model& model, ArchiveReader& in) : model_(model) {
  set_up();
  load(in);
}

void Engine::set_up() {
  const Model& model = model_;
  const std::size_t n = model.particles;
  const double bottom = model.vibrated ? model.grid_bottom : 0.0;
  const std::array<double, 3> origin{0.0, 0.0, bottom};
  const std::array<double, 3> extent{model.box[0], model.box[1], model.box[2] - bottom};
  grid_ = CellGrid(origin, extent, model.periodic, model.cell_target, n);
  for (int d = 0; d < 3; ++d) {
    if (model.periodic[d] && grid_.width()[d] < model.max_diameter) {
      throw SpecError("the box is too small: a periodic edge must be at least 3 diameters long (edge " +
                      std::to_string(extent[d]) + " along axis " + std::to_string(d) + ")");
    }
    if (grid_.width()[d] < model.max_diameter) {
      throw SpecError("the box is too small for the neighbour grid: edge " + std::to_string(extent[d]) +
                      " along axis " + std::to_string(d) + " is less than one diameter");
    }
  }
  plate_ = Plate(model.plate_model, motion::PlateMotion{});  // at rest until the inelastic phase
  kin_.resize(n);
  species_.assign(n, 0);
  last_collision_.assign(n, -kNever);
  spin_.clear();
  pair_.assign(n, PairCandidate{});
  riding_.assign(n, 0);
  riders_ = 0;
  id_.resize(n);
  for (std::size_t i = 0; i < n; ++i) id_[i] = static_cast<std::uint32_t>(i);
  const std::size_t s = model.species;
  counters_.pair_collisions_by_species.assign(s * s, 0);
  uniform_contact_ = std::all_of(model.contact.begin(), model.contact.end(),
                                 [&](double c) { return c == model.contact[0]; });
  queue_ = make_event_queue(model.queue);
  queue_->reset(n);
}

void Engine::sort_by_cell() {
  const std::size_t n = kin_.size();
  for (std::uint32_t i = 0; i < n; ++i) bring_to_now(i);
  // counting sort by cell index: stable, so deterministic
  std::vector<std::uint32_t> start(grid_.cells() + 1, 0);
  for (const Kinematics& k : kin_) ++start[grid_.index(k.cell) + 1];
  for (std::size_t c = 0; c < grid_.cells(); ++c) start[c + 1] += start[c];
  std::vector<std::uint32_t> order(n);
  for (std::uint32_t i = 0; i < n; ++i) order[start[grid_.index(kin_[i].cell)]++] = i;
  auto permute = [&](auto& values) {
    auto old = values;
    for (std::size_t slot = 0; slot < n; ++slot) values[slot] = old[order[slot]];
  };
  permute(kin_);
  permute(species_);
  permute(id_);
  permute(last_collision_);
  if (rotating()) {
    const std::vector<double> old = spin_;
    for (std::size_t slot = 0; slot < n; ++slot)
      for (int d = 0; d < 3; ++d) spin_[3 * slot + d] = old[3 * order[slot] + d];
  }
  permute(riding_);
  grid_.clear();
  // insert in reverse so that each cell's list runs in memory order
  for (std::size_t slot = n; slot-- > 0;) grid_.insert(static_cast<std::uint32_t>(slot), kin_[slot].cell);
  queue_->reset(n);
  reschedule_all();
}

// ---------------------------------------------------------------------------
// Checkpoints

template <class Archive>
void transfer(Archive& a, Counters& c) {
  a.field(c.events);
  a.field(c.pair_collisions);
  a.field(c.pair_collisions_by_species);
  a.field(c.cell_crossings);
  a.field(c.plate_contacts);
  a.field(c.lid_contacts);
  a.field(c.tc_activations);
  a.field(c.tc_wall_activations);
  a.field(c.kick_reversals);
  a.field(c.rides);
  a.field(c.takeoffs);
  a.field(c.stale_events);
  a.field(c.energy_injected);
  a.field(c.energy_dissipated);
  a.field(c.pair_energy_dissipated);
  a.field(c.virial);
}
template void transfer(ArchiveWriter&, Counters&);
template void transfer(ArchiveReader&, Counters&);

template <class Archive>
void transfer(Archive& a, RunParameters& p) {
  a.field(p.restitution);
  a.field(p.plate_restitution);
  a.field(p.tangential_restitution);
  a.field(p.plate_amplitude);
  a.field(p.plate_frequency);
}

template <class Archive>
void Engine::transfer_state(Archive& a) {
  a.field(kin_);
  a.field(species_);
  a.field(id_);
  a.field(last_collision_);
  a.field(spin_);
  a.field(pair_);
  a.field(riding_);
  a.field(riders_);
  transfer(a, counters_);
  motion::PlateMotion plate_motion = plate_.motion();
  a.field(plate_motion);
  plate_ = Plate(model_.plate_model, plate_motion);
  a.field(elastic_);
  a.field(now_);
  transfer(a, parameters_);
}

void Engine::save(ArchiveWriter& out) const {
  const_cast<Engine*>(this)->transfer_state(out);
  grid_.save(out);
  queue_->save(out);
}

void Engine::load(ArchiveReader& in) {
  transfer_state(in);
  grid_.load(in);
  queue_->load(in);
  if (kin_.size() != model_.particles) throw std::runtime_error("checkpoint is for another number of particles");
}

// ---------------------------------------------------------------------------
// The event loop

std::uint64_t Engine::run_until(double t_stop, std::uint64_t budget) {
  std::uint64_t done = 0;
  while (done < budget) {
    const double t = queue_->top_time();
    if (t > t_stop) {
      now_ = std::max(now_, t_stop);
      break;
    }
    now_ = t;
    ++done;
    execute_next();
  }
  return done;
}

// The queue's earliest event, at now: dropped if stale, else its rule
// applied; each path ends by scheduling the particles it touched.
void Engine::execute_next() {
  const std::uint32_t i = queue_->top();
  const std::uint8_t tag = queue_->top_tag();
  ++counters_.events;
  const EventKind kind = event_tag::kind(tag);
  if (kind == EventKind::pair && is_stale(i)) {
    ++counters_.stale_events;
    schedule(i);
    return;
  }
  switch (kind) {
    case EventKind::pair: execute_pair(i); break;
    case EventKind::cross: execute_crossing(i, event_tag::face(tag)); break;
    case EventKind::plate: execute_plate(i); break;
    case EventKind::lid: execute_lid(i); break;
    case EventKind::takeoff: execute_takeoff(i); break;
    case EventKind::recheck:
    case EventKind::none: schedule(i); break;
  }
}

bool Engine::is_stale(std::uint32_t i) const {
  const PairCandidate& c = pair_[i];
  return kin_[c.partner].counter != c.partner_counter;
}

// ---------------------------------------------------------------------------
// Executing events

void Engine::bring_to_now(std::uint32_t i) {
  Kinematics& k = kin_[i];
  const double dt = now_ - k.t;
  if (dt == 0.0) return;
  if (riders_ != 0 && riding_[i]) {
    carry_to_now(i);
    return;
  }
  motion::free_flight(k.r, k.v, model_.gravity, dt, k.r, k.v);
  k.t = now_;
}

namespace {
// A contact that the TC model made elastic counts when it would have lost energy.
bool dissipative(const Restitution& r) { return r.e < 1.0 || (r.beta > -1.0 && r.beta < 1.0); }
}  // namespace

// The restitution of a pair collision now: the steered coefficients, e from
// the impact speed |g_n| with the viscoelastic model; elastic and smooth
// (1, -1) in the relaxation and by the TC model: a collision within tc of
// the previous one of either partner (Luding & McNamara, Granular Matter 1,
// 113 (1998)). That removes inelastic collapse, the infinite sequence of
// ever closer collisions that stalls an event-driven code, while touching
// only the rare dense clusters.
Restitution Engine::restitution(std::uint32_t i, std::uint32_t j, double impact_speed) {
  if (elastic_) return {1.0, -1.0};
  const std::size_t pair = species_[i] * model_.species + species_[j];
  Restitution r{parameters_.restitution[pair], rotating() ? parameters_.tangential_restitution[pair] : -1.0};
  if (model_.viscoelastic)
    r.e = viscoelastic::restitution(viscoelastic::scaled_speed(model_.pair_delta[pair], impact_speed));
  const double tc = model_.tc;
  if (tc > 0.0 && (now_ - last_collision_[i] < tc || now_ - last_collision_[j] < tc)) {
    if (dissipative(r)) ++counters_.tc_activations;
    r = {1.0, -1.0};
  }
  last_collision_[i] = now_;
  last_collision_[j] = now_;
  return r;
}

bool Engine::tc_makes_wall_elastic(std::uint32_t i) const {
  return model_.tc > 0.0 && now_ - last_collision_[i] < model_.tc;
}

// The normal restitution of a plate contact of i at the given impact speed,
// before the TC model: the steered e_w, or the viscoelastic one.
double Engine::plate_coefficient(std::uint32_t i, double impact_speed) const {
  return wall_coefficient(i, parameters_.plate_restitution[species_[i]], impact_speed);
}

double Engine::wall_coefficient(std::uint32_t i, double e, double impact_speed) const {
  if (!model_.viscoelastic) return e;
  return viscoelastic::restitution(viscoelastic::scaled_speed(model_.wall_delta[species_[i]], impact_speed));
}

// The same for a plate or lid contact of particle i with coefficients e and beta.
Restitution Engine::wall_restitution(std::uint32_t i, double e, double beta, double impact_speed) {
  if (elastic_) return {1.0, -1.0};
  Restitution r{wall_coefficient(i, e, impact_speed), rotating() ? beta : -1.0};
  if (tc_makes_wall_elastic(i)) {
    if (dissipative(r)) {
      ++counters_.tc_activations;
      ++counters_.tc_wall_activations;
    }
    r = {1.0, -1.0};
  }
  last_collision_[i] = now_;
  return r;
}

rules::Spin Engine::spin_of(std::uint32_t i) {
  const std::uint8_t a = species_[i];
  return {&spin_[3 * i], 0.5 * model_.diameter[a], model_.inertia[a]};
}

void Engine::execute_pair(std::uint32_t i) {
  const std::uint32_t j = pair_[i].partner;
  if (j == i) {  // a recheck (PairCandidate)
    schedule(i);
    return;
  }
  bring_to_now(i);
  bring_to_now(j);
  Kinematics& ki = kin_[i];
  Kinematics& kj = kin_[j];
  double n[3];
  double dist2 = 0.0;
  for (int d = 0; d < 3; ++d) {
    double dx = ki.r[d] - kj.r[d];
    if (model_.periodic[d]) {
      const double edge = model_.box[d];
      if (dx > 0.5 * edge) dx -= edge;
      if (dx < -0.5 * edge) dx += edge;
    }
    n[d] = dx;
    dist2 += dx * dx;
  }
  const double inv = 1.0 / std::sqrt(dist2);
  for (double& c : n) c *= inv;
  const std::size_t s = model_.species;
  const std::uint8_t si = species_[i], sj = species_[j];
  double impact = 0.0;  // |g_n|, read by the viscoelastic model only
  if (model_.viscoelastic)
    for (int d = 0; d < 3; ++d) impact -= n[d] * (ki.v[d] - kj.v[d]);
  const Restitution r = restitution(i, j, impact);
  double impulse = 0.0;
  const double mi = model_.mass[si], mj = model_.mass[sj];
  // riders and rough spheres never meet: spec validation refuses the pair
  const double lost =
      riders_ != 0 && (riding_[i] || riding_[j]) ? collide_with_rider(i, j, n, r.e, impulse)
      : rotating() ? rules::collide_rough_pair(ki.v, kj.v, mi, mj, spin_of(i), spin_of(j), n, r.e, r.beta, &impulse)
                   : rules::collide_pair(ki.v, kj.v, mi, mj, n, r.e, &impulse);
  ++counters_.pair_collisions;
  ++counters_.pair_collisions_by_species[si * s + sj];
  if (si != sj) ++counters_.pair_collisions_by_species[sj * s + si];
  counters_.energy_dissipated += lost;
  counters_.pair_energy_dissipated += lost;
  counters_.virial += model_.contact[si * s + sj] * impulse;
  ++ki.counter;
  ++kj.counter;
  schedule(i);
  schedule(j);
}

void Engine::execute_crossing(std::uint32_t i, int face) {
  bring_to_now(i);
  Kinematics& k = kin_[i];
  const int axis = face >> 1;
  const int direction = (face & 1) ? 1 : -1;
  const int from = CellGrid::coord(k.cell, axis);
  grid_.remove(i, k.cell);
  // land exactly on the face, so round-off never leaves a particle outside
  // its cell (a riding grain's height is the plate's: it stays as it is)
  if (axis != 2 || riders_ == 0 || !riding_[i]) k.r[axis] = grid_.face_ahead(axis, from, direction > 0);
  // crossings are never scheduled through a wall, so the step exists; through
  // a periodic edge the particle takes the image inside the box
  const CellGrid::Step& to = grid_.step(axis, from, direction);
  k.r[axis] -= to.shift;
  k.cell = CellGrid::with_coord(k.cell, axis, to.coord);
  grid_.insert(i, k.cell);
  ++counters_.cell_crossings;
  schedule_after_crossing(i, axis, direction);
}

// A rough sphere's tangential impulse at a wall whose normal towards it is
// +z (the plate) or -z (the lid); the loss is booked, the wall does no work.
void Engine::collide_with_wall_tangentially(std::uint32_t i, double normal_z, double beta) {
  const double n[3] = {0.0, 0.0, normal_z};
  counters_.energy_dissipated +=
      rules::collide_rough_wall_tangential(kin_[i].v, model_.mass[species_[i]], spin_of(i), n, beta);
}

void Engine::execute_plate(std::uint32_t i) {
  bring_to_now(i);
  Kinematics& k = kin_[i];
  const std::uint8_t si = species_[i];
  const double m = model_.mass[si];
  if (comes_to_rest(i)) {
    start_ride(i);
  } else {
    const Restitution r = wall_restitution(i, parameters_.plate_restitution[si], model_.plate_tangential[si],
                                           plate_.impact_speed(now_, k.v[2]));
    bool reversed = false;
    const rules::WallExchange x = plate_.collide(now_, k.r[2], k.v[2], m, 0.5 * model_.diameter[si], r.e, reversed);
    if (reversed) ++counters_.kick_reversals;
    if (rotating()) collide_with_wall_tangentially(i, 1.0, r.beta);
    counters_.energy_injected += x.work;
    counters_.energy_dissipated += x.dissipated;
  }
  ++counters_.plate_contacts;
  ++k.counter;
  schedule(i);
}

void Engine::execute_lid(std::uint32_t i) {
  bring_to_now(i);
  Kinematics& k = kin_[i];
  const std::uint8_t si = species_[i];
  const Restitution r = wall_restitution(i, model_.lid_restitution, model_.lid_tangential, std::abs(k.v[2]));
  const rules::WallExchange x = rules::collide_moving_wall(k.v[2], model_.mass[si], 0.0, r.e);
  k.r[2] = std::min(k.r[2], model_.box[2] - 0.5 * model_.diameter[si]);
  if (rotating()) collide_with_wall_tangentially(i, -1.0, r.beta);
  counters_.energy_injected += x.work;
  counters_.energy_dissipated += x.dissipated;
  ++counters_.lid_contacts;
  ++k.counter;
  schedule(i);
}

// ---------------------------------------------------------------------------
// Riding the plate
//
// A grain whose speed relative to the plate after a contact would be below
// model_.rest_speed, at a time when the plate holds it (its downward
// acceleration is less than g), comes to rest on it and rides: its height is
// the plate's surface plus its radius, its vertical velocity the plate's, its
// horizontal motion free flight. It schedules no plate contact; it leaves at
// the takeoff, where A omega^2 sin(phase) = g with the plate decelerating
// (the same time for every rider), or when a collision knocks it off.
// Without riders (riders_ == 0) none of this is on the event path.

bool Engine::comes_to_rest(std::uint32_t i) const {
  if (elastic_ || !(model_.rest_speed > 0.0)) return false;
  const Kinematics& k = kin_[i];
  const double u = k.v[2] - plate_.velocity(now_);
  const double e = tc_makes_wall_elastic(i) ? 1.0 : plate_coefficient(i, std::abs(u));
  return e * std::abs(u) < model_.rest_speed && plate_.holds(now_, model_.gravity);
}

// The contact that stops the grain is completely inelastic (e = 0 in the
// plate's frame, booked as one), and the grain is set onto the surface it
// touched within the search's tolerance (the plate's work on that last bit
// of height is booked too).
void Engine::start_ride(std::uint32_t i) {
  Kinematics& k = kin_[i];
  const std::uint8_t si = species_[i];
  const double m = model_.mass[si];
  const rules::WallExchange x = rules::collide_moving_wall(k.v[2], m, plate_.velocity(now_), 0.0);
  counters_.energy_injected += x.work;
  counters_.energy_dissipated += x.dissipated;
  const double on_plate = plate_.surface(now_) + 0.5 * model_.diameter[si];
  counters_.energy_injected += m * model_.gravity * (on_plate - k.r[2]);
  k.r[2] = on_plate;
  last_collision_[i] = now_;
  riding_[i] = 1;
  ++riders_;
  ++counters_.rides;
}

void Engine::end_ride(std::uint32_t i) {
  riding_[i] = 0;
  --riders_;
}

void Engine::execute_takeoff(std::uint32_t i) {
  bring_to_now(i);
  end_ride(i);
  ++counters_.takeoffs;
  ++kin_[i].counter;
  schedule(i);
}

void Engine::release_riders() {
  if (riders_ == 0) return;
  for (std::uint32_t i = 0; i < kin_.size(); ++i) {
    if (!riding_[i]) continue;
    bring_to_now(i);
    end_ride(i);
    ++kin_[i].counter;
  }
}

void Engine::carried_state(std::uint32_t i, double t, double* r, double* v) const {
  const Kinematics& k = kin_[i];
  const double dt = t - k.t;
  r[0] = k.r[0] + k.v[0] * dt;
  r[1] = k.r[1] + k.v[1] * dt;
  r[2] = plate_.surface(t) + 0.5 * model_.diameter[species_[i]];
  v[0] = k.v[0];
  v[1] = k.v[1];
  v[2] = plate_.velocity(t);
}

// m v_z^2 / 2 + m g z: the part of a grain's energy that riding changes.
double Engine::vertical_energy(std::uint32_t i, const double* r, const double* v) const {
  return model_.mass[species_[i]] * (0.5 * v[2] * v[2] + model_.gravity * r[2]);
}

// The plate's work on a riding grain is the change of that energy.
void Engine::carry_to_now(std::uint32_t i) {
  Kinematics& k = kin_[i];
  const double before = vertical_energy(i, k.r, k.v);
  carried_state(i, now_, k.r, k.v);
  k.t = now_;
  counters_.energy_injected += vertical_energy(i, k.r, k.v) - before;
}

double Engine::unbooked_ride_work() const {
  double work = 0.0;
  if (riders_ == 0) return work;
  for (std::uint32_t i = 0; i < kin_.size(); ++i) {
    if (!riding_[i]) continue;
    double r[3], v[3];
    carried_state(i, now_, r, v);
    work += vertical_energy(i, r, v) - vertical_energy(i, kin_[i].r, kin_[i].v);
  }
  return work;
}

// A collision of i and j (n from j to i, both at now) of which at least one
// rides. A rider pushed into the plate is held by it (rules::collide_pair_held;
// the plate's impulse on it does work at the plate's velocity). A rider
// pushed up leaves the plate, unless its speed relative to the plate stays
// below rest_speed (settle_after_push).
double Engine::collide_with_rider(std::uint32_t i, std::uint32_t j, const double* n, double e, double& impulse) {
  const bool held_i = riding_[i] && n[2] < 0.0;
  const bool held_j = riding_[j] && n[2] > 0.0;
  double held_impulse = 0.0;
  const double lost = rules::collide_pair_held(kin_[i].v, kin_[j].v, model_.mass[species_[i]],
                                               model_.mass[species_[j]], n, e, held_i, held_j, &impulse,
                                               &held_impulse);
  counters_.energy_injected += held_impulse * plate_.velocity(now_);
  if (riding_[i] && !held_i) settle_after_push(i);
  if (riding_[j] && !held_j) settle_after_push(j);
  return lost;
}

// A rider pushed up by a collision at speed u relative to the plate leaves
// it when u > rest_speed; slower, it stays (it would land again within
// 2 u / (g + plate acceleration)), and the plate takes u as a completely
// inelastic contact would, booked as one.
void Engine::settle_after_push(std::uint32_t i) {
  Kinematics& k = kin_[i];
  const double v_plate = plate_.velocity(now_);
  if (k.v[2] - v_plate > model_.rest_speed) {
    end_ride(i);
    return;
  }
  const rules::WallExchange x = rules::collide_moving_wall(k.v[2], model_.mass[species_[i]], v_plate, 0.0);
  counters_.energy_injected += x.work;
  counters_.energy_dissipated += x.dissipated;
}

// A rider's next event: a pair collision, a cell crossing (horizontally in
// straight flight, vertically with the plate) or the takeoff.
void Engine::finish_schedule_rider(std::uint32_t i) {
  const std::array<int, 3> c = grid_.coords(kin_[i].cell);
  double when = pair_[i].time;
  EventKind kind = when == kNever ? EventKind::none : EventKind::pair;
  int cross_code = 0;
  auto consider = [&](double t, EventKind k, int code) {
    if (t < when) {
      when = t;
      kind = k;
      cross_code = code;
    }
  };
  for (int axis = 0; axis < 2; ++axis) {
    int code = 0;
    const double s = straight_crossing(i, axis, c, code);
    consider(now_ + s, EventKind::cross, code);
  }
  int face = 0;
  const double up_or_down = carried_crossing(i, face);
  consider(up_or_down, EventKind::cross, face);
  consider(plate_.takeoff_after(now_, model_.gravity), EventKind::takeoff, 0);
  queue_->update(i, when, event_tag::make(kind, kind == EventKind::cross ? cross_code : 0));
}

// When a rider's height, the plate's surface plus its radius, passes a face
// of its layer of cells (absolute time). One already beyond a face by
// round-off and moving on through it crosses at once (up: at or above the
// upper face; down: strictly below the lower one, so no grain can pass to
// and fro at one instant).
double Engine::carried_crossing(std::uint32_t i, int& face) const {
  const int layer = CellGrid::coord(kin_[i].cell, 2);
  const double half = 0.5 * model_.diameter[species_[i]];
  const double surface = plate_.surface(now_), v_plate = plate_.velocity(now_);
  const double amplitude = plate_.motion().amplitude;
  double best = kNever;
  if (layer + 1 < grid_.count()[2]) {
    const double level = grid_.upper(2, layer) - half;
    const bool through = surface >= level && (v_plate > 0.0 || level <= -amplitude);
    best = through ? now_ : plate_.surface_passes(now_, level, true);
    face = 2 * 2 + 1;
  }
  if (layer > 0) {
    const double level = grid_.lower(2, layer) - half;
    const bool through = surface < level && (v_plate < 0.0 || level >= amplitude);
    const double down = through ? now_ : plate_.surface_passes(now_, level, false);
    if (down < best) {
      best = down;
      face = 2 * 2;
    }
  }
  return best;
}

// The first contact of i (at ri, the batch's image of it, with velocity vi)
// and j, of which at least one rides, up to the earlier of `best_time` and
// the takeoff (at which every rider rescans). Two riders move alike
// vertically: a straight line. A rider and a free grain: the curved search,
// over at most one plate period; finding nothing in it, i looks again then
// (a recheck), since the free grain may yet come down onto the rider.
motion::PlateContact Engine::carried_pair_contact(std::uint32_t i, std::uint32_t j, const double* ri,
                                                  const double* vi, double sigma, double best_time) const {
  double rj[3], vj[3];
  state_at_unwrapped(j, now_, rj, vj);
  const double dr[3] = {rj[0] - ri[0], rj[1] - ri[1], rj[2] - ri[2]};
  const double dv[3] = {vj[0] - vi[0], vj[1] - vi[1], vj[2] - vi[2]};
  const double horizon = std::min(best_time, plate_.takeoff_after(now_, model_.gravity)) - now_;
  const bool i_rides = riding_[i], j_rides = riding_[j];
  if (i_rides && j_rides) {
    const double s = motion::pair_contact_time(dr, dv, sigma);
    return {s <= horizon ? s : kNever, true};
  }
  const double g = model_.gravity, p = riding_[i] ? 1.0 : -1.0;  // p: +1 when i rides, -1 when j does
  const motion::PlateMotion& plate = plate_.motion();
  const double now = now_, surface_now = plate.height(now_);
  const double vz_free = i_rides ? vj[2] : vi[2];
  // dr_z(s) = dr_z + (rise of j - rise of i): the free one's parabola against the plate's surface
  auto vertical = [&](double s, double& dz, double& dvz) {
    double surface = 0.0, v_plate = 0.0;
    plate.height_and_velocity(now + s, surface, v_plate);
    const double free_rise = vz_free * s - 0.5 * g * s * s;
    const double free_v = motion::vertical_velocity_after(vz_free, g, s);
    dz = dr[2] + p * (free_rise - (surface - surface_now));
    dvz = p * (free_v - v_plate);
  };
  const double period = 2.0 * std::numbers::pi / plate.omega;
  const double window = std::min(horizon, period);
  const motion::PlateContact c = motion::curved_pair_contact_time(dr, dv, sigma, g + plate.max_acceleration(),
                                                                  window, vertical);
  if (c.time == kNever && window < horizon) return {window, false};
  return c;
}

// ---------------------------------------------------------------------------
// Scheduling

void Engine::schedule(std::uint32_t i) {
  bring_to_now(i);
  PairCandidate& best = pair_[i];
  best = PairCandidate{};
  scan_neighbourhood(i, best);
  finish_schedule(i);
}

void Engine::schedule_after_crossing(std::uint32_t i, int axis, int direction) {
  // The old neighbourhood needs no new scan unless the candidate partner has
  // changed course: the later candidates behind it were not kept. "No
  // candidate" stays true: a neighbour that changed course since has looked
  // for i itself.
  const PairCandidate& best = pair_[i];
  const bool still_valid = best.time == kNever || kin_[best.partner].counter == best.partner_counter;
  if (!still_valid) {
    schedule(i);
    return;
  }
  scan_face(i, axis, direction, pair_[i]);
  finish_schedule(i);
}

void Engine::scan_neighbourhood(std::uint32_t i, PairCandidate& best) const {
  const Kinematics& k = kin_[i];
  const CellGrid::Step* sx = grid_.steps(0, CellGrid::coord(k.cell, 0));
  const CellGrid::Step* sy = grid_.steps(1, CellGrid::coord(k.cell, 1));
  const CellGrid::Step* sz = grid_.steps(2, CellGrid::coord(k.cell, 2));
  CellBatch batch;
  for (int oz = 0; oz < 3; ++oz) {
    if (sz[oz].part < 0) continue;
    for (int oy = 0; oy < 3; ++oy) {
      if (sy[oy].part < 0) continue;
      const std::int32_t zy = sz[oz].part + sy[oy].part;
      for (int ox = 0; ox < 3; ++ox) {
        if (sx[ox].part < 0) continue;
        collect(batch, zy + sx[ox].part, k.r, sx[ox].shift, sy[oy].shift, sz[oz].shift);
      }
    }
  }
  scan_cells(i, batch, best);
}

// The 9 cells that became neighbours by a crossing along `axis`.
void Engine::scan_face(std::uint32_t i, int axis, int direction, PairCandidate& best) const {
  const Kinematics& k = kin_[i];
  const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
  const CellGrid::Step& face = grid_.step(axis, CellGrid::coord(k.cell, axis), direction);
  if (face.part < 0) return;
  const CellGrid::Step* s1 = grid_.steps(a1, CellGrid::coord(k.cell, a1));
  const CellGrid::Step* s2 = grid_.steps(a2, CellGrid::coord(k.cell, a2));
  // the scanning particle's position minus each cell's image shift, per axis
  const double along = k.r[axis] - face.shift;
  CellBatch batch;
  for (int o2 = 0; o2 < 3; ++o2) {
    if (s2[o2].part < 0) continue;
    const double across2 = k.r[a2] - s2[o2].shift;
    for (int o1 = 0; o1 < 3; ++o1) {
      if (s1[o1].part < 0) continue;
      const int at = batch.size;
      batch.head[at] = grid_.first(static_cast<std::uint32_t>(face.part + s2[o2].part + s1[o1].part));
      prefetch_first(batch.head[at]);
      batch.origin[at][axis] = along;
      batch.origin[at][a1] = k.r[a1] - s1[o1].shift;
      batch.origin[at][a2] = across2;
      batch.size += batch.head[at] != CellGrid::kEmpty;
    }
  }
  scan_cells(i, batch, best);
}

// At low density most cells hold zero or one particle, so a scan is a chain
// of cache misses: cell head, then the particle. Each cell's first particle
// is prefetched as soon as its head is read, and all heads are read before
// any pair is tested, so those misses overlap. Only non-empty cells enter
// the batch (branch-free: the slot is written, kept if non-empty).
void Engine::collect(CellBatch& batch, std::int32_t cell_index, const double* r, double sx, double sy,
                     double sz) const {
  const std::int32_t head = grid_.first(static_cast<std::uint32_t>(cell_index));
  prefetch_first(head);
  const int k = batch.size;
  batch.head[k] = head;
  batch.origin[k][0] = r[0] - sx;
  batch.origin[k][1] = r[1] - sy;
  batch.origin[k][2] = r[2] - sz;
  batch.size += head != CellGrid::kEmpty;
}

// The first particle of a cell, as soon as its head is read: no branch on an
// empty cell (whose "first particle" is then particle 0, prefetched for nothing).
void Engine::prefetch_first(std::int32_t head) const {
  const auto j = static_cast<std::uint32_t>(head < 0 ? 0 : head);
  __builtin_prefetch(&kin_[j]);
  grid_.prefetch_next(j);
}

void Engine::scan_cells(std::uint32_t i, CellBatch& batch, PairCandidate& best) const {
  const bool gravity = model_.gravity != 0.0;
  if (riders_ != 0) {  // a pair with a grain riding the plate is searched on its true motion
    if (gravity && uniform_contact_) scan_cells_of<true, true, true>(i, batch, best);
    else if (gravity) scan_cells_of<true, false, true>(i, batch, best);
    else if (uniform_contact_) scan_cells_of<false, true, true>(i, batch, best);
    else scan_cells_of<false, false, true>(i, batch, best);
    return;
  }
  if (gravity && uniform_contact_) scan_cells_of<true, true, false>(i, batch, best);
  else if (gravity) scan_cells_of<true, false, false>(i, batch, best);
  else if (uniform_contact_) scan_cells_of<false, true, false>(i, batch, best);
  else scan_cells_of<false, false, false>(i, batch, best);
}

// The hot loop: test particle i (already at time now) against every particle
// of the batch's cells, each brought to now on the fly from its own clock.
template <bool kGravity, bool kUniformContact, bool kRiders>
void Engine::scan_cells_of(std::uint32_t i, const CellBatch& batch, PairCandidate& best) const {
  const Kinematics* kin = kin_.data();
  const Kinematics& ki = kin[i];
  const double vi[3] = {ki.v[0], ki.v[1], ki.v[2]};
  const double g = model_.gravity;
  const double now = now_;
  const double* contact_row = &model_.contact[species_[i] * model_.species];
  const double sigma_uniform = model_.contact[0];
  // the running best in locals: stores to it cannot alias the particle data
  double best_time = best.time;
  std::uint32_t best_partner = best.partner, best_counter = best.partner_counter;
  [[maybe_unused]] const bool i_rides = kRiders && riding_[i];
  for (int k = 0; k < batch.size; ++k) {
    const double* ri = batch.origin[k];
    for (std::int32_t j = batch.head[k]; j != CellGrid::kEmpty; j = grid_.next(static_cast<std::uint32_t>(j))) {
      if (static_cast<std::uint32_t>(j) == i) continue;
      const Kinematics& kj = kin[j];
      if constexpr (kRiders) {
        if (i_rides || riding_[j]) {
          const double sigma = kUniformContact ? sigma_uniform : contact_row[species_[j]];
          const motion::PlateContact c =
              carried_pair_contact(i, static_cast<std::uint32_t>(j), ri, vi, sigma, best_time);
          if (now + c.time < best_time) {
            best_time = now + c.time;
            best_partner = c.contact ? static_cast<std::uint32_t>(j) : i;
            best_counter = c.contact ? kj.counter : ki.counter;
          }
          continue;
        }
      }
      double rj[3], vj[3];
      motion::free_flight<kGravity>(kj.r, kj.v, g, now - kj.t, rj, vj);
      const double dr[3] = {rj[0] - ri[0], rj[1] - ri[1], rj[2] - ri[2]};
      const double dv[3] = {vj[0] - vi[0], vj[1] - vi[1], vj[2] - vi[2]};
      const double sigma = kUniformContact ? sigma_uniform : contact_row[species_[j]];
      const double when = now + motion::pair_contact_time(dr, dv, sigma);
      if (when < best_time) {
        best_time = when;
        best_partner = static_cast<std::uint32_t>(j);
        best_counter = kj.counter;
      }
    }
  }
  best = PairCandidate{best_time, best_partner, best_counter};
}

// Add the cell crossing and the wall contacts to the pair candidate and put
// the earliest into the queue.
void Engine::finish_schedule(std::uint32_t i) {
  if (riders_ != 0 && riding_[i]) {
    finish_schedule_rider(i);
    return;
  }
  const Kinematics& k = kin_[i];
  const std::array<int, 3> c = grid_.coords(k.cell);
  const double g = model_.gravity;
  double cross = kNever;
  std::uint8_t cross_code = 0;
  auto consider = [&](double s, int code) {
    if (s < cross) {
      cross = s;
      cross_code = static_cast<std::uint8_t>(code);
    }
  };
  for (int axis = 0; axis < 3; ++axis) {
    // walls, not cell faces, bound the top and bottom layers
    const bool wall_below = !grid_.periodic(axis) && c[axis] == 0;
    const bool wall_above = !grid_.periodic(axis) && c[axis] == grid_.count()[axis] - 1;
    if (axis == 2 && g != 0.0) {
      consider(wall_above ? kNever : motion::ballistic_up_time(k.r[2], k.v[2], g, grid_.upper(2, c[2])), 5);
      consider(wall_below ? kNever : motion::ballistic_down_time(k.r[2], k.v[2], g, grid_.lower(2, c[2])), 4);
      continue;
    }
    int code = 0;
    const double s = straight_crossing(i, axis, c, code);
    consider(s, code);
  }
  const double pair = pair_[i].time;
  double when = pair;
  EventKind kind = pair == kNever ? EventKind::none : EventKind::pair;
  if (now_ + cross < when) {
    when = now_ + cross;
    kind = EventKind::cross;
  }
  if (model_.vibrated && layer_near_a_wall(c[2])) {
    EventKind wall_kind = EventKind::none;
    const double wall = wall_event(i, when - now_, wall_kind);
    if (now_ + wall < when) {
      when = now_ + wall;
      kind = wall_kind;
    }
  }
  queue_->update(i, when, event_tag::make(kind, cross_code));
}

// Straight flight along `axis` from cell coordinates c: only the face ahead
// can be reached (walls, not cell faces, bound the outer layers of a
// non-periodic axis). The time from now, and the face's code.
double Engine::straight_crossing(std::uint32_t i, int axis, const std::array<int, 3>& c, int& code) const {
  const Kinematics& k = kin_[i];
  const bool wall_below = !grid_.periodic(axis) && c[axis] == 0;
  const bool wall_above = !grid_.periodic(axis) && c[axis] == grid_.count()[axis] - 1;
  const double v = k.v[axis];
  const bool up = v > 0.0;
  const double face = grid_.face_ahead(axis, c[axis], up);
  const bool blocked = v == 0.0 || (up ? wall_above : wall_below);
  code = axis * 2 + (up ? 1 : 0);
  return blocked ? kNever : std::max(0.0, (face - k.r[axis]) / v);
}

// Only the layers next to the plate or the lid can reach them: wall_event
// checks exactly, per species; this saves the call for the others.
bool Engine::layer_near_a_wall(int layer) const {
  const double reach = 0.5 * model_.max_diameter;
  return grid_.lower(2, layer) <= plate_.top() + reach || grid_.upper(2, layer) >= model_.box[2] - reach;
}

// Time from now of the next plate or lid contact, if it comes within `horizon`.
double Engine::wall_event(std::uint32_t i, double horizon, EventKind& kind) const {
  const Kinematics& k = kin_[i];
  const int layer = CellGrid::coord(k.cell, 2);
  const double half = 0.5 * model_.diameter[species_[i]];
  const double g = model_.gravity;
  double best = kNever;
  // the plate: only particles in a layer that reaches down to the plate's top
  if (grid_.lower(2, layer) <= plate_.top() + half) {
    const motion::PlateContact pc = plate_.next_contact(now_, k.r[2], k.v[2], g, half, horizon);
    if (pc.time != kNever) {
      best = pc.time;
      kind = pc.contact ? EventKind::plate : EventKind::recheck;
    }
  }
  // the lid
  const double lid = model_.box[2] - half;
  if (grid_.upper(2, layer) >= lid) {
    const double s = motion::rise_time(k.r[2], k.v[2], g, lid);
    if (s < best) {
      best = s;
      kind = EventKind::lid;
    }
  }
  return best;
}

void Engine::reschedule_all() {
  queue_->clear();  // every update below is then an insertion (see EventQueue::clear)
  for (std::uint32_t i = 0; i < kin_.size(); ++i) schedule(i);
}

// ---------------------------------------------------------------------------
// Steering

void Engine::set_elastic_phase(bool elastic) {
  release_riders();
  elastic_ = elastic;
  reschedule_all();
}

void Engine::set_parameters(const RunParameters& parameters) {
  parameters_ = parameters;
  const std::vector<double>& beta = parameters_.tangential_restitution;
  const bool rough = std::any_of(beta.begin(), beta.end(), [](double b) { return b != -1.0; });
  if (rough && !rotating()) spin_.assign(3 * kin_.size(), 0.0);
}

// The riding grains leave the old motion with its velocity: at a steering
// change (the plate's zero crossing, where its height is 0 for any motion) a
// slower plate lets them fly on and a faster one meets them at once.
void Engine::set_plate_motion(const motion::PlateMotion& plate) {
  release_riders();
  plate_ = Plate(model_.plate_model, plate);
  reschedule_all();
}


// ---------------------------------------------------------------------------
// Reading the state

void Engine::state_at(std::uint32_t i, double t, double* r, double* v) const {
  state_at_unwrapped(i, t, r, v);
  for (int d = 0; d < 3; ++d) {
    if (!model_.periodic[d]) continue;
    const double edge = model_.box[d];
    if (r[d] < 0.0) r[d] += edge;
    if (r[d] >= edge) r[d] -= edge;
  }
}

void Engine::state_at_unwrapped(std::uint32_t i, double t, double* r, double* v) const {
  if (riders_ != 0 && riding_[i]) {
    carried_state(i, t, r, v);
    return;
  }
  const Kinematics& k = kin_[i];
  motion::free_flight(k.r, k.v, model_.gravity, t - k.t, r, v);
}

// Overlaps can only occur between particles in neighbouring cells (cells are
// at least one diameter wide), so the grid keeps this O(N).
double Engine::min_gap() const {
  double gap = kNever;
  const std::size_t s = model_.species;
  for (std::uint32_t i = 0; i < kin_.size(); ++i) {
    double ri[3], vi[3];
    state_at_unwrapped(i, now_, ri, vi);
    const std::array<int, 3> c = grid_.coords(kin_[i].cell);
    for (int oz = -1; oz <= 1; ++oz) {
      for (int oy = -1; oy <= 1; ++oy) {
        for (int ox = -1; ox <= 1; ++ox) {
          const int off[3] = {ox, oy, oz};
          std::int32_t cell_index = 0;
          double shift[3];
          bool inside = true;
          for (int d = 0; d < 3; ++d) {
            const CellGrid::Step& step = grid_.step(d, c[d], off[d]);
            inside = inside && step.part >= 0;
            cell_index += step.part;
            shift[d] = step.shift;
          }
          if (!inside) continue;
          for (std::int32_t j = grid_.first(static_cast<std::uint32_t>(cell_index)); j != CellGrid::kEmpty;
               j = grid_.next(j)) {
            if (static_cast<std::uint32_t>(j) <= i) continue;
            double rj[3], vj[3];
            state_at_unwrapped(static_cast<std::uint32_t>(j), now_, rj, vj);
            double d2 = 0.0;
            for (int d = 0; d < 3; ++d) d2 += (rj[d] + shift[d] - ri[d]) * (rj[d] + shift[d] - ri[d]);
            gap = std::min(gap, std::sqrt(d2) - model_.contact[species_[i] * s + species_[j]]);
          }
        }
      }
    }
  }
  return gap;
}

double Engine::min_plate_gap() const {
  double gap = kNever;
  const double plate = plate_.surface(now_);
  for (std::uint32_t i = 0; i < kin_.size(); ++i) {
    double r[3], v[3];
    state_at(i, now_, r, v);
    gap = std::min(gap, r[2] - 0.5 * model_.diameter[species_[i]] - plate);
  }
  return gap;
}

std::size_t Engine::memory_bytes() const {
  return kin_.capacity() * sizeof(Kinematics) + species_.capacity() + riding_.capacity() +
         (last_collision_.capacity() + spin_.capacity()) * sizeof(double) +
         pair_.capacity() * sizeof(PairCandidate) +
         grid_.memory_bytes() + queue_->memory_bytes();
}

}  // namespace granmix
