// Experiment, not part of granmix's build (issue 22, phase A; the results are
// in docs/experiments/README.md): K independent replicas of the engine
// advanced on one thread, interleaved, so that one replica's cache misses are
// in flight while another computes (interleaved execution: Kocberber et al.,
// "Asynchronous Memory Access Chaining", PVLDB 9, 252 (2015); Psaropoulos et
// al., "Interleaving with Coroutines", PVLDB 11, 230 (2017)).
//
// `Replica` is the engine's algorithm (engine/src/engine.cpp and the calendar
// queue of event_queue.cpp, copied operation for operation) with each event
// cut into stages at its expected cache misses. Every stage ends by
// prefetching what the next one reads:
//
//   pop      the calendar's minimum (its bucket was located and its first
//            entry prefetched at the end of the previous event); prefetch the
//            particle's line, its pair candidate, species and TC clock
//   prepare  by the event's kind: the partner's line (pair), or the old and
//            new cell heads, the 9 heads beyond the crossed face and the
//            candidate partner's line (crossing)
//   execute  the rule (collision, crossing, wall); a full rescan prefetches
//            its 27 cell heads, a face scan reads its 9 heads (prefetched in
//            prepare) and prefetches each cell's first particle
//   collect  (full scans) read the 27 heads, prefetch the first particles
//   scan     the pair tests and the crossing / wall times; prefetch the
//            queue buckets the update will touch
//   update   the queue; locate the next minimum's bucket, prefetch its entry
//
// The stages are written once. The drivers only decide the order:
//   plain      one replica, its stages back to back (the engine's run_until)
//   pipeline   K replicas round-robin, one stage each per turn (a switch on
//              the event's stage: software pipelining across replicas)
//   coroutine  K C++20 coroutines, each the event loop with a co_await after
//              every stage, resumed round-robin
//   group      K replicas in lockstep: every replica's pop, then every
//              replica's prepare, ... (group prefetching)
//   engine     the real granmix::Engine (libgranmix_engine.a), for reference
// Each replica's trajectory is the same whatever the driver and K: `check`
// runs the real engine beside `plain` (same events, same state bit for bit),
// then every driver's K replicas against each replica run alone by `plain`
// and (row-major cells) by the real engine. `--morton` numbers the cells in Morton
// order (and so sorts the particles in it at the start; `--resort E` sorts
// them again every E events per particle).
//
// The state point is the paper's and `granmix bench`'s: binary mixture
// m = 1 and 0.1, n = 0.02, e = 0.9, TC model, vibrated box with the moving
// plate A = 0.1, f = 1; 2 time units of elastic relaxation, 2N inelastic
// warm-up events, then the timed events.
//
// It restates the engine's event loop (engine/src/engine.cpp) and calendar
// queue (event_queue.cpp) by design, as an experiment outside the build,
// until a measurement says the staged loop pays; then the stages are to be
// written once, in the engine, with Engine::run_until as the K = 1 driver
// (docs/experiments/README.md). `check` is what keeps the copy honest.
//
// Build (from the repository root, after the normal build made the library):
//   g++ -std=c++20 -O3 -DNDEBUG -Iengine/src -Iengine/include
//       docs/experiments/interleave.cpp build/engine/libgranmix_engine.a -o /tmp/interleave   (one line)
//   /tmp/interleave check N EVENTS_PER_PARTICLE K      the real engine against every driver, bit for bit
//   /tmp/interleave ab N K EVENTS_PER_PARTICLE WINDOWS [--morton] [--resort E]
//                      the drivers taking turns on the same K replicas in one
//                      process (CPU ns per event, and the ratio to plain)
//   /tmp/interleave bench N K DRIVER EVENTS_PER_PARTICLE [--morton] [--resort E] [--seed S] [--windows W]
//                      (--windows: the events in W equal parts, each one's CPU ns per event)
//   /tmp/interleave mlp MB [--huge]       ns per load with K dependent chains in flight
//   /tmp/interleave prefetch MB WORK      does a prefetch one step ahead hide a miss
// Diagnostics at compile time: -DNO_PREFETCH (no software prefetch at all),
// -DSTAGE_TIMES (the pipelined driver's rdtsc
// ticks per stage, wall-clock), -DDELAY_ITERS=D (D dependent multiply-adds
// between stages: a prefetch issued at the end of a stage then has that long
// to arrive before the next stage of the same replica).
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <coroutine>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <sys/mman.h>
#include <x86intrin.h>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cell_grid.hpp"
#include "collision_rules.hpp"
#include "engine.hpp"
#include "initial_state.hpp"
#include "model.hpp"
#include "motion.hpp"
#include "plate.hpp"

namespace {
using namespace granmix;
using motion::kNever;
constexpr double kInf = std::numeric_limits<double>::infinity();

// -DNO_PREFETCH: every prefetch of the prototype does nothing (what the
// interleaving costs by itself).
template <class T>
void prefetch(const T* p) {
#ifndef NO_PREFETCH
  __builtin_prefetch(p);
#else
  (void)p;
#endif
}
template <class T>
void prefetch_write(const T* p) {
#ifndef NO_PREFETCH
  __builtin_prefetch(p, 1);
#else
  (void)p;
#endif
}

// ---------------------------------------------------------------------------
// The engine's CalendarQueue (event_queue.cpp), without the virtual interface,
// with the search for the minimum made resumable: locate() walks to the first
// non-empty day and prefetches its first entry; each search_step() then reads
// one entry of that bucket and prefetches the next, so that a driver can run
// other replicas while each link of the bucket's list arrives. Every mutation
// happens in the same order as in find_top(), so the queue's state, and the
// trajectory, are the engine's.
class Calendar {
 public:
  void reset(std::size_t n) {
    std::size_t buckets = 16;
    while (buckets < 2 * n) buckets *= 2;
    mask_ = buckets - 1;
    node_.assign(n, Node{kInf, kNone, kNone, kNone, 0});
    head_.assign(buckets + 1, kNone);
    set_width(1.0);
    day_ = 0;
    year_end_ = static_cast<std::int64_t>(buckets);
    overflow_min_day_ = std::numeric_limits<std::int64_t>::max();
    top_ = n ? 0 : kNone;
    top_valid_ = false;
    located_ = false;
    finds_ = walked_ = scanned_ = 0;
    finite_ = 0;
  }
  void clear() {
    std::fill(node_.begin(), node_.end(), Node{kInf, kNone, kNone, kNone, 0});
    std::fill(head_.begin(), head_.end(), kNone);
    overflow_min_day_ = std::numeric_limits<std::int64_t>::max();
    top_ = node_.empty() ? kNone : 0;
    top_valid_ = false;
    located_ = false;
    finite_ = 0;
  }
  void update(std::uint32_t id, double time, std::uint8_t tag) {
    located_ = false;  // never in the stages: they locate after the last update of an event
    remove(id);
    node_[id].time = time;
    node_[id].tag = tag;
    insert(id);
    if (!top_valid_) return;
    if (static_cast<std::int32_t>(id) == top_) {
      top_valid_ = false;
    } else if (time < node_[top_].time) {
      top_ = static_cast<std::int32_t>(id);
    }
  }
  std::uint32_t top() {
    if (!top_valid_) find_top();
    return static_cast<std::uint32_t>(top_);
  }
  double top_time() {
    if (!top_valid_) find_top();
    return top_ == kNone ? kInf : node_[top_].time;
  }
  std::uint8_t top_tag() {
    if (!top_valid_) find_top();
    return top_ == kNone ? 0 : node_[top_].tag;
  }
  // The first half of find_top: walk to the first non-empty day, prefetch its
  // first entry. Call it only when the minimum will be asked for next.
  void locate() {
    if (top_valid_ || located_) return;
    ++finds_;
    if (finite_ == 0) {
      top_ = node_.empty() ? kNone : 0;
      top_valid_ = true;
      return;
    }
    const auto buckets = static_cast<std::int64_t>(mask_ + 1);
    for (;;) {
      for (std::int64_t d = day_; d < year_end_; ++d) {
        const std::int32_t first = head_[d & static_cast<std::int64_t>(mask_)];
        ++walked_;
        if (first == kNone) continue;
        day_ = d;
        located_ = true;
        scan_at_ = first;
        scan_best_ = first;
        scan_count_ = 0;
        prefetch(&node_[first]);
        return;
      }
      day_ = std::max(year_end_, overflow_min_day_);
      year_end_ = day_ + buckets;
      pull_overflow();
    }
  }
  // One step of the search for the minimum; true when top() is known. Each
  // step reads one entry (prefetched by the step before) and prefetches the
  // next: a bucket of m entries takes m steps after locate().
  bool search_step() {
    if (top_valid_) return true;
    if (!located_) {
      locate();
      return top_valid_;
    }
    return scan_step();
  }
  void prefetch_entry(std::uint32_t id) const { prefetch(&node_[id]); }
  // The bucket heads the update of `id` to `time` reads and writes (its entry
  // must be in cache already: it names its bucket).
  void prefetch_update(std::uint32_t id, double time) const {
    const std::int32_t list = node_[id].list;
    if (list != kNone) prefetch_write(&head_[static_cast<std::size_t>(list)]);
    if (time == kInf) return;
    const std::int64_t d = day_of(time);
    const std::size_t at = d >= day_ && d < year_end_ ? static_cast<std::size_t>(d & static_cast<std::int64_t>(mask_))
                                                      : mask_ + 1;
    prefetch_write(&head_[at]);
  }
  std::size_t memory_bytes() const { return node_.capacity() * sizeof(Node) + head_.capacity() * sizeof(std::int32_t); }
  // Ids renumbered (slot s of the particles moves to new_slot[s]), with every
  // list's order kept: the queue behaves exactly as before, apart from
  // rebuild()'s insertion order, which follows `canonical` (the order the ids
  // had when the run started), so that also stays the same.
  void renumber(const std::vector<std::uint32_t>& new_slot, const std::vector<std::uint32_t>& canonical) {
    std::vector<Node> old = node_;
    auto map = [&](std::int32_t id) { return id == kNone ? kNone : static_cast<std::int32_t>(new_slot[id]); };
    for (std::size_t s = 0; s < old.size(); ++s) {
      Node n = old[s];
      n.next = map(n.next);
      n.prev = map(n.prev);
      node_[new_slot[s]] = n;
    }
    for (std::int32_t& h : head_) h = map(h);
    top_ = map(top_);
    scan_at_ = map(scan_at_);
    scan_best_ = map(scan_best_);
    canonical_ = &canonical;
  }

 private:
  static constexpr std::int32_t kNone = -1;
  struct Node {
    double time;
    std::int32_t next;
    std::int32_t prev;
    std::int32_t list;
    std::uint8_t tag;
  };
  std::int64_t day_of(double t) const {
    const double x = t * inv_width_;
    const auto d = static_cast<std::int64_t>(x);
    return d - (x < static_cast<double>(d));
  }
  void set_width(double width) {
    width_ = width;
    inv_width_ = 1.0 / width;
  }
  std::int32_t overflow_list() const { return static_cast<std::int32_t>(mask_ + 1); }
  void push(std::uint32_t id, std::int32_t list) {
    Node& node = node_[id];
    const std::int32_t first = head_[list];
    node.next = first;
    node.list = list;
    if (list == overflow_list()) {
      node.prev = kNone;
      if (first != kNone) node_[first].prev = static_cast<std::int32_t>(id);
    }
    head_[list] = static_cast<std::int32_t>(id);
  }
  void remove(std::uint32_t id) {
    Node& node = node_[id];
    if (node.list == kNone) return;
    if (node.list == overflow_list()) {
      const std::int32_t p = node.prev, n = node.next;
      if (p != kNone) node_[p].next = n; else head_[node.list] = n;
      if (n != kNone) node_[n].prev = p;
    } else {
      std::int32_t* link = &head_[node.list];
      while (*link != static_cast<std::int32_t>(id)) link = &node_[*link].next;
      *link = node.next;
    }
    node.list = kNone;
    --finite_;
  }
  void insert(std::uint32_t id) {
    const double t = node_[id].time;
    if (t == kInf) return;
    ++finite_;
    const std::int64_t d = day_of(t);
    if (d < day_) {
      rebuild(width_, t);
      return;
    }
    if (d < year_end_) {
      push(id, static_cast<std::int32_t>(d & static_cast<std::int64_t>(mask_)));
    } else {
      push(id, overflow_list());
      overflow_min_day_ = std::min(overflow_min_day_, d);
    }
  }
  void pull_overflow() {
    const std::int32_t overflow = overflow_list();
    std::int32_t j = head_[overflow];
    head_[overflow] = kNone;
    overflow_min_day_ = std::numeric_limits<std::int64_t>::max();
    while (j != kNone) {
      const std::int32_t after = node_[j].next;
      const std::int64_t d = day_of(node_[j].time);
      if (d < year_end_) {
        push(static_cast<std::uint32_t>(j), static_cast<std::int32_t>(d & static_cast<std::int64_t>(mask_)));
      } else {
        push(static_cast<std::uint32_t>(j), overflow);
        overflow_min_day_ = std::min(overflow_min_day_, d);
      }
      j = after;
    }
  }
  void rebuild(double width, double earliest) {
    set_width(width);
    std::fill(head_.begin(), head_.end(), kNone);
    for (Node& node : node_) node.list = kNone;
    day_ = earliest == kInf ? 0 : day_of(earliest);
    year_end_ = day_ + static_cast<std::int64_t>(mask_ + 1);
    overflow_min_day_ = std::numeric_limits<std::int64_t>::max();
    finite_ = 0;
    if (canonical_) {
      for (std::uint32_t id : *canonical_) insert(id);
    } else {
      for (std::uint32_t id = 0; id < node_.size(); ++id) insert(id);
    }
    top_valid_ = false;
    located_ = false;
  }
  void find_top() {
    locate();
    while (!top_valid_ && !scan_step()) {
    }
  }
  // The located bucket's earliest entry, one entry per call (find_top's scan:
  // the first entry, then each later one that is strictly earlier).
  bool scan_step() {
    const Node& at = node_[scan_at_];
    if (scan_at_ == scan_best_) {
      scan_best_time_ = at.time;  // the bucket's first entry
    } else {
      ++scan_count_;
      if (at.time < scan_best_time_) {
        scan_best_ = scan_at_;
        scan_best_time_ = at.time;
      }
    }
    if (at.next != kNone) {
      scan_at_ = at.next;
      prefetch(&node_[scan_at_]);
      return false;
    }
    located_ = false;
    scanned_ += scan_count_;
    top_ = scan_best_;
    top_valid_ = true;
    const bool urgent = scan_count_ > 256 && finds_ >= 16;
    if (urgent || finds_ >= std::max<std::uint64_t>(4096, node_.size() / 8)) adapt(urgent);
    return true;
  }
  void adapt(bool urgent) {
    const double scanned = static_cast<double>(scanned_) / static_cast<double>(finds_);
    const double walked = static_cast<double>(walked_) / static_cast<double>(finds_);
    finds_ = walked_ = scanned_ = 0;
    if (!urgent && scanned <= 4.0 && walked <= 8.0) return;
    rebuild(estimated_width(), node_[top_].time);
    find_top();
  }
  double estimated_width() const {
    std::vector<double> finite;
    finite.reserve(finite_);
    // the order of the values does not change the answer (an order statistic and a minimum)
    for (const Node& node : node_)
      if (node.time != kInf) finite.push_back(node.time);
    if (finite.size() < 2) return width_;
    const std::size_t m =
        std::max<std::size_t>(1, std::min(finite.size() - 1, std::max<std::size_t>(16, finite.size() / 64)));
    std::nth_element(finite.begin(), finite.begin() + static_cast<std::ptrdiff_t>(m), finite.end());
    const double earliest = *std::min_element(finite.begin(), finite.begin() + static_cast<std::ptrdiff_t>(m));
    const double spread = finite[m] - earliest;
    return spread > 0.0 ? 2.0 * spread / static_cast<double>(m) : width_;
  }

  std::vector<Node> node_;
  std::vector<std::int32_t> head_;
  std::size_t mask_ = 0;
  double width_ = 1.0, inv_width_ = 1.0;
  std::int64_t day_ = 0, year_end_ = 0, overflow_min_day_ = 0;
  std::int32_t top_ = kNone;
  bool top_valid_ = false;
  bool located_ = false;  // a search is under way: scan_at_ is the entry to read next
  std::int32_t scan_at_ = kNone, scan_best_ = kNone;
  double scan_best_time_ = kInf;
  std::uint64_t scan_count_ = 0;
  std::uint64_t finds_ = 0, walked_ = 0, scanned_ = 0;
  std::size_t finite_ = 0;
  const std::vector<std::uint32_t>* canonical_ = nullptr;
};

// ---------------------------------------------------------------------------
// One event in flight: what its stages hand on to each other.

enum class Stage : std::uint8_t { pop, prepare, execute, collect, scan, update };

struct CellBatch {
  std::int32_t head[27];
  double origin[27][3];
  int size = 0;
};

// One particle to schedule in this event. Its cells' lists are walked one
// link per level (every cell's first particle, then every cell's second...),
// so that each level's particles can be prefetched while the others compute;
// `best_key` ranks the candidate found so far in the engine's order (cell by
// cell, each list to its end) so that equal times pick the same partner.
struct Scan {
  std::uint32_t p = 0;
  CellBatch batch;  // batch.head[k]: the particle of cell k the next level tests
  int depth = 0;
  std::int32_t best_key = -1;  // -1: the candidate the scan started from
  bool done = false;
  double when = kNever;
  std::uint8_t tag = 0;
};

struct Flight {
  Stage stage = Stage::pop;
  std::uint32_t i = 0;
  std::uint8_t tag = 0;
  int scans = 0;
  bool full = false;  // the scans are full neighbourhoods (else one face scan)
  Scan scan[2];
};

enum class StepResult { running, event_done, stopped };
enum class Pop { popped, again, stopped };  // again: the queue's search needs another step

// ---------------------------------------------------------------------------
// The engine, staged.

class Replica {
 public:
  Replica(const Model& model, const RunParameters& parameters, const InitialState& init, bool morton)
      : model_(model), parameters_(parameters) {
    const std::size_t n = model.particles;
    const double bottom = model.vibrated ? model.grid_bottom : 0.0;
    geo_ = CellGrid({0.0, 0.0, bottom}, {model.box[0], model.box[1], model.box[2] - bottom}, model.periodic,
                    model.cell_target, 0);
    tabulate(morton);
    next_.assign(n, CellGrid::kEmpty);
    kin_.resize(n);
    species_ = init.species;
    last_collision_.assign(n, -kNever);
    pair_.assign(n, PairCandidate{});
    id_.resize(n);
    for (std::size_t i = 0; i < n; ++i) id_[i] = static_cast<std::uint32_t>(i);
    counters_.pair_collisions_by_species.assign(model.species * model.species, 0);
    uniform_contact_ = std::all_of(model.contact.begin(), model.contact.end(),
                                   [&](double c) { return c == model.contact[0]; });
    queue_.reset(n);
    for (std::size_t i = 0; i < n; ++i) {
      Kinematics& k = kin_[i];
      for (int d = 0; d < 3; ++d) {
        k.r[d] = init.position[3 * i + d];
        k.v[d] = init.velocity[3 * i + d];
      }
      k.t = 0.0;
      k.counter = 0;
      k.cell = geo_.cell_of(k.r);
      insert(static_cast<std::uint32_t>(i), k.cell);
    }
    sort_by_cell();
  }

  void set_elastic_phase(bool elastic) {
    elastic_ = elastic;
    reschedule_all();
  }
  void set_plate_motion(const motion::PlateMotion& plate) {
    plate_ = Plate(model_.plate_model, plate);
    reschedule_all();
  }

  // --- the stages of one event (see the file's header) ---

  Pop pop(Flight& f, double t_stop) {
    if (!queue_.search_step()) return Pop::again;
    const double t = queue_.top_time();
    if (t > t_stop) {
      now_ = std::max(now_, t_stop);
      return Pop::stopped;
    }
    f.i = queue_.top();
    f.tag = queue_.top_tag();
    now_ = t;
    ++counters_.events;
    prefetch(&kin_[f.i]);
    prefetch(&pair_[f.i]);
    prefetch(&species_[f.i]);
    if (!elastic_) prefetch(&last_collision_[f.i]);
    return Pop::popped;
  }

  void prepare(Flight& f) {
    const Kinematics& k = kin_[f.i];
    switch (event_tag::kind(f.tag)) {
      case EventKind::pair: {
        const std::uint32_t j = pair_[f.i].partner;
        prefetch(&kin_[j]);
        prefetch(&species_[j]);
        prefetch_write(&pair_[j]);
        queue_.prefetch_entry(j);
        if (!elastic_) prefetch(&last_collision_[j]);
        break;
      }
      case EventKind::cross: {
        const int face = event_tag::face(f.tag);
        const int axis = face >> 1, direction = (face & 1) ? 1 : -1;
        const CellGrid::Step& to = step(axis, CellGrid::coord(k.cell, axis), direction);
        const Cell next = CellGrid::with_coord(k.cell, axis, to.coord);
        prefetch_write(&head_[index(k.cell)]);
        prefetch_write(&head_[index(next)]);
        prefetch_write(&next_[f.i]);
        prefetch_face_heads(next, axis, direction);
        const PairCandidate& best = pair_[f.i];
        if (best.time != kNever) prefetch(&kin_[best.partner]);
        break;
      }
      default: break;
    }
  }

  // Returns true when a full scan follows (its heads are being prefetched:
  // collect next); false when the face scan's batch is ready (scan next).
  bool execute(Flight& f) {
    const std::uint32_t i = f.i;
    f.scans = 0;
    switch (event_tag::kind(f.tag)) {
      case EventKind::pair: {
        if (is_stale(i)) {
          ++counters_.stale_events;
          begin_full(f, i);
          break;
        }
        const std::uint32_t j = pair_[i].partner;
        collide(i);
        begin_full(f, i);
        begin_full(f, j);
        break;
      }
      case EventKind::cross: {
        const int face = event_tag::face(f.tag);
        const int axis = face >> 1, direction = (face & 1) ? 1 : -1;
        move_across(i, face);
        const PairCandidate& best = pair_[i];
        if (best.time == kNever || kin_[best.partner].counter == best.partner_counter) {
          begin_face(f, i, axis, direction);
          return false;
        }
        begin_full(f, i);
        break;
      }
      case EventKind::plate: plate_contact(i); begin_full(f, i); break;
      case EventKind::lid: lid_contact(i); begin_full(f, i); break;
      case EventKind::recheck:
      case EventKind::none: begin_full(f, i); break;
    }
    return true;
  }

  void collect(Flight& f) {
    for (int s = 0; s < f.scans; ++s) collect_neighbourhood(f.scan[s]);
  }

  // One level of every unfinished scan; a finished one adds its crossing and
  // wall times and prefetches the queue buckets of its update. Returns true
  // while a further level remains (its particles are being prefetched).
  bool scan(Flight& f) {
    bool more = false;
    for (int s = 0; s < f.scans; ++s) {
      Scan& x = f.scan[s];
      if (x.done) continue;
      if (scan_level(x)) {
        more = true;
        continue;
      }
      x.done = true;
      next_event(x.p, x.when, x.tag);
      queue_.prefetch_update(x.p, x.when);
    }
    return more;
  }

  // `more`: another event of this replica follows at once (then the next
  // minimum's bucket is located now; the engine searches it at the next pop).
  void update(Flight& f, bool more) {
    for (int s = 0; s < f.scans; ++s) queue_.update(f.scan[s].p, f.scan[s].when, f.scan[s].tag);
    if (more) queue_.locate();
  }

  // The update stage and what follows every event: the re-sort, when one is due.
  void finish(Flight& f, bool more) {
    update(f, more);
    if (resort_every_ && ++since_resort_ >= resort_every_) resort();
  }

  // One stage of the event in flight (the pipelined driver's step). `done`
  // counts the events popped, as the engine's run_until does.
  StepResult step(Flight& f, double t_stop, std::uint64_t& done, std::uint64_t budget) {
    switch (f.stage) {
      case Stage::pop: {
        const Pop p = pop(f, t_stop);
        if (p == Pop::stopped) return StepResult::stopped;
        if (p == Pop::again) return StepResult::running;
        ++done;
        f.stage = Stage::prepare;
        return StepResult::running;
      }
      case Stage::prepare:
        prepare(f);
        f.stage = Stage::execute;
        return StepResult::running;
      case Stage::execute:
        f.stage = execute(f) ? Stage::collect : Stage::scan;
        return StepResult::running;
      case Stage::collect:
        collect(f);
        f.stage = Stage::scan;
        return StepResult::running;
      case Stage::scan:
        if (!scan(f)) f.stage = Stage::update;
        return StepResult::running;
      case Stage::update:
        finish(f, done < budget);
        f.stage = Stage::pop;
        return StepResult::event_done;
    }
    return StepResult::stopped;
  }

  // The plain loop: the stages back to back (Engine::run_until).
  std::uint64_t run_until(double t_stop, std::uint64_t budget) {
    std::uint64_t done = 0;
    Flight f;
    while (done < budget) {
      Pop p;
      while ((p = pop(f, t_stop)) == Pop::again) {
      }
      if (p == Pop::stopped) return done;
      ++done;
      prepare(f);
      if (execute(f)) collect(f);
      while (scan(f)) {
      }
      finish(f, done < budget);
    }
    return done;
  }

  // Sort the particles in cell order again every `events` events (0: never).
  void resort_every(std::uint64_t events) { resort_every_ = events; }

  double now() const { return now_; }
  const Counters& counters() const { return counters_; }
  std::size_t size() const { return kin_.size(); }
  std::size_t memory_bytes() const {
    return kin_.capacity() * sizeof(Kinematics) + species_.capacity() + last_collision_.capacity() * sizeof(double) +
           pair_.capacity() * sizeof(PairCandidate) + (head_.capacity() + next_.capacity()) * 4 +
           queue_.memory_bytes();
  }

  // Every particle's position and velocity at now, in the initial state's order.
  std::uint64_t state_hash() const {
    std::vector<double> state(6 * kin_.size());
    for (std::uint32_t s = 0; s < kin_.size(); ++s) {
      const Kinematics& k = kin_[s];
      const double dt = now_ - k.t;
      double* x = &state[6 * static_cast<std::size_t>(id_[s])];
      x[0] = k.r[0] + k.v[0] * dt;
      x[1] = k.r[1] + k.v[1] * dt;
      x[2] = k.r[2] + (k.v[2] - 0.5 * model_.gravity * dt) * dt;
      x[3] = k.v[0];
      x[4] = k.v[1];
      x[5] = k.v[2] - model_.gravity * dt;
    }
    return hash_doubles(state);
  }
  static std::uint64_t hash_doubles(const std::vector<double>& values) {
    std::uint64_t h = 1469598103934665603ull;  // FNV-1a
    for (double v : values) {
      std::uint64_t bits;
      std::memcpy(&bits, &v, 8);
      for (int b = 0; b < 8; ++b) {
        h ^= (bits >> (8 * b)) & 0xff;
        h *= 1099511628211ull;
      }
    }
    return h;
  }

 private:
  // --- the grid: the engine's CellGrid for the geometry, own heads and links,
  // and own index tables (row-major as the engine's, or Morton order) ---
  void tabulate(bool morton) {
    const std::array<int, 3>& count = geo_.count();
    int bits = 0;
    while ((1 << bits) < std::max({count[0], count[1], count[2]})) ++bits;
    auto part = [&](int axis, int c) -> std::int32_t {
      if (!morton) return axis == 0 ? c : axis == 1 ? c * count[0] : c * count[0] * count[1];
      std::int32_t m = 0;
      for (int b = 0; b < bits; ++b) m |= ((c >> b) & 1) << (3 * b + axis);
      return m;
    };
    for (int axis = 0; axis < 3; ++axis) {
      steps_[axis].resize(3 * static_cast<std::size_t>(count[axis]));
      for (int c = 0; c < count[axis]; ++c) {
        for (int offset = -1; offset <= 1; ++offset) {
          CellGrid::Step s = geo_.step(axis, c, offset);
          if (s.part >= 0) s.part = part(axis, s.coord);
          steps_[axis][3 * c + offset + 1] = s;
        }
      }
    }
    const std::size_t cells = morton ? std::size_t{1} << (3 * bits)
                                     : static_cast<std::size_t>(count[0]) * count[1] * count[2];
    head_.assign(cells, CellGrid::kEmpty);
  }
  const CellGrid::Step& step(int axis, int c, int offset) const { return steps_[axis][3 * c + offset + 1]; }
  const CellGrid::Step* steps(int axis, int c) const { return &steps_[axis][3 * c]; }
  std::uint32_t index(Cell c) const {
    return static_cast<std::uint32_t>(step(0, CellGrid::coord(c, 0), 0).part + step(1, CellGrid::coord(c, 1), 0).part +
                                      step(2, CellGrid::coord(c, 2), 0).part);
  }
  void insert(std::uint32_t i, Cell cell) {
    const std::uint32_t at = index(cell);
    next_[i] = head_[at];
    head_[at] = static_cast<std::int32_t>(i);
  }
  void remove(std::uint32_t i, Cell cell) {
    std::int32_t* link = &head_[index(cell)];
    while (*link != static_cast<std::int32_t>(i)) link = &next_[static_cast<std::uint32_t>(*link)];
    *link = next_[i];
  }

  // Engine::sort_by_cell, plus the canonical order the queue's rebuild follows
  // when the particles are renumbered later.
  void sort_by_cell() {
    const std::size_t n = kin_.size();
    for (std::uint32_t i = 0; i < n; ++i) bring_to_now(i);
    const std::vector<std::uint32_t> order = cell_order();
    auto permute = [&](auto& values) {
      auto old = values;
      for (std::size_t slot = 0; slot < n; ++slot) values[slot] = old[order[slot]];
    };
    permute(kin_);
    permute(species_);
    permute(id_);
    permute(last_collision_);
    std::fill(head_.begin(), head_.end(), CellGrid::kEmpty);
    for (std::size_t slot = n; slot-- > 0;) insert(static_cast<std::uint32_t>(slot), kin_[slot].cell);
    queue_.reset(n);
    reschedule_all();
  }
  // Slots in cell order, stable (a counting sort).
  std::vector<std::uint32_t> cell_order() const {
    const std::size_t n = kin_.size();
    std::vector<std::uint32_t> start(head_.size() + 1, 0);
    for (const Kinematics& k : kin_) ++start[index(k.cell) + 1];
    for (std::size_t c = 0; c < head_.size(); ++c) start[c + 1] += start[c];
    std::vector<std::uint32_t> order(n);
    for (std::uint32_t i = 0; i < n; ++i) order[start[index(kin_[i].cell)]++] = i;
    return order;
  }

  // Renumber the particles in today's cell order without changing anything
  // they do: no particle is brought to now, no event rescheduled, every cell
  // list and queue bucket keeps its order, and wherever the engine walks the
  // particles by slot (reschedule_all, the queue's rebuild) it walks them in
  // the order of the start (canonical_). So the trajectory stays bit for bit.
  void resort() {
    since_resort_ = 0;
    const std::size_t n = kin_.size();
    const std::vector<std::uint32_t> order = cell_order();  // order[new] = old
    std::vector<std::uint32_t> new_slot(n);
    for (std::uint32_t s = 0; s < n; ++s) new_slot[order[s]] = s;
    if (canonical_.empty()) {
      canonical_.resize(n);
      for (std::uint32_t s = 0; s < n; ++s) canonical_[s] = s;
    }
    for (std::uint32_t& s : canonical_) s = new_slot[s];
    auto permute = [&](auto& values) {
      auto old = values;
      for (std::size_t s = 0; s < n; ++s) values[new_slot[s]] = old[s];
    };
    permute(kin_);
    permute(species_);
    permute(id_);
    permute(last_collision_);
    permute(pair_);
    for (PairCandidate& c : pair_) c.partner = new_slot[c.partner];
    std::vector<std::int32_t> old_next = next_;
    auto map = [&](std::int32_t j) { return j == CellGrid::kEmpty ? j : static_cast<std::int32_t>(new_slot[j]); };
    for (std::size_t s = 0; s < n; ++s) next_[new_slot[s]] = map(old_next[s]);
    for (std::int32_t& h : head_) h = map(h);
    queue_.renumber(new_slot, canonical_);
  }

  void reschedule_all() {
    queue_.clear();
    const std::size_t n = kin_.size();
    for (std::uint32_t k = 0; k < n; ++k) schedule_now(canonical_.empty() ? k : canonical_[k]);
  }
  // Engine::schedule: a full scan and the queue update, outside any event.
  void schedule_now(std::uint32_t i) {
    Flight f;
    begin_full(f, i);
    collect(f);
    while (scan(f)) {
    }
    update(f, false);
  }

  // --- executing events (the engine's execute_* without their schedules) ---
  bool is_stale(std::uint32_t i) const {
    const PairCandidate& c = pair_[i];
    return kin_[c.partner].counter != c.partner_counter;
  }
  void bring_to_now(std::uint32_t i) {
    Kinematics& k = kin_[i];
    const double dt = now_ - k.t;
    if (dt == 0.0) return;
    motion::free_flight(k.r, k.v, model_.gravity, dt, k.r, k.v);
    k.t = now_;
  }
  double restitution(std::uint32_t i, std::uint32_t j) {
    if (elastic_) return 1.0;
    const std::size_t s = model_.species;
    double e = parameters_.restitution[species_[i] * s + species_[j]];
    const double tc = model_.tc;
    if (tc > 0.0 && (now_ - last_collision_[i] < tc || now_ - last_collision_[j] < tc)) {
      if (e < 1.0) ++counters_.tc_activations;
      e = 1.0;
    }
    last_collision_[i] = now_;
    last_collision_[j] = now_;
    return e;
  }
  double wall_restitution(std::uint32_t i, double e) {
    if (elastic_) return 1.0;
    if (model_.tc > 0.0 && now_ - last_collision_[i] < model_.tc) {
      if (e < 1.0) {
        ++counters_.tc_activations;
        ++counters_.tc_wall_activations;
      }
      e = 1.0;
    }
    last_collision_[i] = now_;
    return e;
  }
  void collide(std::uint32_t i) {
    const std::uint32_t j = pair_[i].partner;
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
    const double e = restitution(i, j);
    double impulse = 0.0;
    const double lost = rules::collide_pair(ki.v, kj.v, model_.mass[si], model_.mass[sj], n, e, &impulse);
    ++counters_.pair_collisions;
    ++counters_.pair_collisions_by_species[si * s + sj];
    if (si != sj) ++counters_.pair_collisions_by_species[sj * s + si];
    counters_.energy_dissipated += lost;
    counters_.pair_energy_dissipated += lost;
    counters_.virial += model_.contact[si * s + sj] * impulse;
    ++ki.counter;
    ++kj.counter;
  }
  void move_across(std::uint32_t i, int face) {
    bring_to_now(i);
    Kinematics& k = kin_[i];
    const int axis = face >> 1;
    const int direction = (face & 1) ? 1 : -1;
    const int from = CellGrid::coord(k.cell, axis);
    remove(i, k.cell);
    k.r[axis] = geo_.face_ahead(axis, from, direction > 0);
    const CellGrid::Step& to = step(axis, from, direction);
    k.r[axis] -= to.shift;
    k.cell = CellGrid::with_coord(k.cell, axis, to.coord);
    insert(i, k.cell);
    ++counters_.cell_crossings;
  }
  void plate_contact(std::uint32_t i) {
    bring_to_now(i);
    Kinematics& k = kin_[i];
    const std::uint8_t si = species_[i];
    const double m = model_.mass[si];
    const double e = wall_restitution(i, parameters_.plate_restitution[si]);
    bool reversed = false;
    const rules::WallExchange x = plate_.collide(now_, k.r[2], k.v[2], m, 0.5 * model_.diameter[si], e, reversed);
    if (reversed) ++counters_.kick_reversals;
    counters_.energy_injected += x.work;
    counters_.energy_dissipated += x.dissipated;
    ++counters_.plate_contacts;
    ++k.counter;
  }
  void lid_contact(std::uint32_t i) {
    bring_to_now(i);
    Kinematics& k = kin_[i];
    const std::uint8_t si = species_[i];
    const double e = wall_restitution(i, model_.lid_restitution);
    const rules::WallExchange x = rules::collide_moving_wall(k.v[2], model_.mass[si], 0.0, e);
    k.r[2] = std::min(k.r[2], model_.box[2] - 0.5 * model_.diameter[si]);
    counters_.energy_injected += x.work;
    counters_.energy_dissipated += x.dissipated;
    ++counters_.lid_contacts;
    ++k.counter;
  }

  // --- scheduling (Engine::schedule, scan_neighbourhood, scan_face) ---
  void begin_full(Flight& f, std::uint32_t p) {
    bring_to_now(p);
    pair_[p] = PairCandidate{};
    start_scan(f.scan[f.scans++], p);
    f.full = true;
    const Kinematics& k = kin_[p];
    const CellGrid::Step* sx = steps(0, CellGrid::coord(k.cell, 0));
    const CellGrid::Step* sy = steps(1, CellGrid::coord(k.cell, 1));
    const CellGrid::Step* sz = steps(2, CellGrid::coord(k.cell, 2));
    for (int oz = 0; oz < 3; ++oz) {
      if (sz[oz].part < 0) continue;
      for (int oy = 0; oy < 3; ++oy) {
        if (sy[oy].part < 0) continue;
        const std::int32_t zy = sz[oz].part + sy[oy].part;
        for (int ox = 0; ox < 3; ++ox)
          if (sx[ox].part >= 0) prefetch(&head_[static_cast<std::uint32_t>(zy + sx[ox].part)]);
      }
    }
  }
  static void start_scan(Scan& x, std::uint32_t p) {
    x.p = p;
    x.batch.size = 0;
    x.depth = 0;
    x.best_key = -1;
    x.done = false;
  }
  void collect_neighbourhood(Scan& x) {
    const Kinematics& k = kin_[x.p];
    const CellGrid::Step* sx = steps(0, CellGrid::coord(k.cell, 0));
    const CellGrid::Step* sy = steps(1, CellGrid::coord(k.cell, 1));
    const CellGrid::Step* sz = steps(2, CellGrid::coord(k.cell, 2));
    x.batch.size = 0;
    for (int oz = 0; oz < 3; ++oz) {
      if (sz[oz].part < 0) continue;
      for (int oy = 0; oy < 3; ++oy) {
        if (sy[oy].part < 0) continue;
        const std::int32_t zy = sz[oz].part + sy[oy].part;
        for (int ox = 0; ox < 3; ++ox) {
          if (sx[ox].part < 0) continue;
          collect(x.batch, zy + sx[ox].part, k.r, sx[ox].shift, sy[oy].shift, sz[oz].shift);
        }
      }
    }
  }
  void prefetch_face_heads(Cell cell, int axis, int direction) const {
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    const CellGrid::Step& face = step(axis, CellGrid::coord(cell, axis), direction);
    if (face.part < 0) return;
    const CellGrid::Step* s1 = steps(a1, CellGrid::coord(cell, a1));
    const CellGrid::Step* s2 = steps(a2, CellGrid::coord(cell, a2));
    for (int o2 = 0; o2 < 3; ++o2) {
      if (s2[o2].part < 0) continue;
      for (int o1 = 0; o1 < 3; ++o1)
        if (s1[o1].part >= 0) prefetch(&head_[static_cast<std::uint32_t>(face.part + s2[o2].part + s1[o1].part)]);
    }
  }
  void begin_face(Flight& f, std::uint32_t i, int axis, int direction) {
    Scan& x = f.scan[f.scans++];
    f.full = false;
    start_scan(x, i);
    const Kinematics& k = kin_[i];
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    const CellGrid::Step& face = step(axis, CellGrid::coord(k.cell, axis), direction);
    if (face.part < 0) return;
    const CellGrid::Step* s1 = steps(a1, CellGrid::coord(k.cell, a1));
    const CellGrid::Step* s2 = steps(a2, CellGrid::coord(k.cell, a2));
    const double along = k.r[axis] - face.shift;
    CellBatch& batch = x.batch;
    for (int o2 = 0; o2 < 3; ++o2) {
      if (s2[o2].part < 0) continue;
      const double across2 = k.r[a2] - s2[o2].shift;
      for (int o1 = 0; o1 < 3; ++o1) {
        if (s1[o1].part < 0) continue;
        const int at = batch.size;
        batch.head[at] = head_[static_cast<std::uint32_t>(face.part + s2[o2].part + s1[o1].part)];
        prefetch_first(batch.head[at]);
        batch.origin[at][axis] = along;
        batch.origin[at][a1] = k.r[a1] - s1[o1].shift;
        batch.origin[at][a2] = across2;
        batch.size += batch.head[at] != CellGrid::kEmpty;
      }
    }
  }
  void collect(CellBatch& batch, std::int32_t cell_index, const double* r, double sx, double sy, double sz) const {
    const std::int32_t head = head_[static_cast<std::uint32_t>(cell_index)];
    prefetch_first(head);
    const int k = batch.size;
    batch.head[k] = head;
    batch.origin[k][0] = r[0] - sx;
    batch.origin[k][1] = r[1] - sy;
    batch.origin[k][2] = r[2] - sz;
    batch.size += head != CellGrid::kEmpty;
  }
  void prefetch_first(std::int32_t head) const {
    const auto j = static_cast<std::uint32_t>(head < 0 ? 0 : head);
    prefetch(&kin_[j]);
    prefetch(&next_[j]);
  }
  bool scan_level(Scan& x) {
    const bool gravity = model_.gravity != 0.0;
    if (gravity && uniform_contact_) return scan_level_of<true, true>(x);
    if (gravity) return scan_level_of<true, false>(x);
    if (uniform_contact_) return scan_level_of<false, true>(x);
    return scan_level_of<false, false>(x);
  }
  // Engine::scan_cells_of for one level: test particle x.p against the next
  // particle of each cell, and prefetch the one after it. The candidate is
  // the earliest contact, and among equal times the first in the engine's
  // order (key: cell, then place in its list), which is the engine's answer.
  template <bool kGravity, bool kUniformContact>
  bool scan_level_of(Scan& x) {
    const std::uint32_t i = x.p;
    CellBatch& batch = x.batch;
    PairCandidate& best = pair_[i];
    const Kinematics* kin = kin_.data();
    const Kinematics& ki = kin[i];
    const double vi[3] = {ki.v[0], ki.v[1], ki.v[2]};
    const double g = model_.gravity;
    const double now = now_;
    const double* contact_row = &model_.contact[species_[i] * model_.species];
    const double sigma_uniform = model_.contact[0];
    double best_time = best.time;
    std::uint32_t best_partner = best.partner, best_counter = best.partner_counter;
    std::int32_t best_key = x.best_key;
    bool more = false;
    for (int k = 0; k < batch.size; ++k) {
      const std::int32_t j = batch.head[k];
      if (j == CellGrid::kEmpty) continue;
      const std::int32_t after = next_[static_cast<std::uint32_t>(j)];
      batch.head[k] = after;
      if (after != CellGrid::kEmpty) {
        more = true;
        prefetch(&kin[after]);
        prefetch(&next_[static_cast<std::uint32_t>(after)]);
      }
      if (static_cast<std::uint32_t>(j) == i) continue;
      const double* ri = batch.origin[k];
      const Kinematics& kj = kin[j];
      double rj[3], vj[3];
      motion::free_flight<kGravity>(kj.r, kj.v, g, now - kj.t, rj, vj);
      const double dr[3] = {rj[0] - ri[0], rj[1] - ri[1], rj[2] - ri[2]};
      const double dv[3] = {vj[0] - vi[0], vj[1] - vi[1], vj[2] - vi[2]};
      const double sigma = kUniformContact ? sigma_uniform : contact_row[species_[j]];
      const double when = now + motion::pair_contact_time(dr, dv, sigma);
      const std::int32_t key = k << 16 | x.depth;
      if (when < best_time || (when == best_time && key < best_key)) {
        best_time = when;
        best_partner = static_cast<std::uint32_t>(j);
        best_counter = kj.counter;
        best_key = key;
      }
    }
    ++x.depth;
    x.best_key = best_key;
    best = PairCandidate{best_time, best_partner, best_counter};
    return more;
  }
  // Engine::finish_schedule without the queue update: the earliest of the
  // pair candidate, the crossing and the wall contacts, and its tag.
  void next_event(std::uint32_t i, double& out_when, std::uint8_t& out_tag) const {
    const Kinematics& k = kin_[i];
    const std::array<int, 3> c = geo_.coords(k.cell);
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
      const bool wall_below = !geo_.periodic(axis) && c[axis] == 0;
      const bool wall_above = !geo_.periodic(axis) && c[axis] == geo_.count()[axis] - 1;
      if (axis == 2 && g != 0.0) {
        consider(wall_above ? kNever : motion::ballistic_up_time(k.r[2], k.v[2], g, geo_.upper(2, c[2])), 5);
        consider(wall_below ? kNever : motion::ballistic_down_time(k.r[2], k.v[2], g, geo_.lower(2, c[2])), 4);
        continue;
      }
      const double v = k.v[axis];
      const bool up = v > 0.0;
      const double face = geo_.face_ahead(axis, c[axis], up);
      const bool blocked = v == 0.0 || (up ? wall_above : wall_below);
      consider(blocked ? kNever : std::max(0.0, (face - k.r[axis]) / v), axis * 2 + (up ? 1 : 0));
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
    out_when = when;
    out_tag = event_tag::make(kind, cross_code);
  }
  bool layer_near_a_wall(int layer) const {
    const double reach = 0.5 * model_.max_diameter;
    return geo_.lower(2, layer) <= plate_.top() + reach || geo_.upper(2, layer) >= model_.box[2] - reach;
  }
  double wall_event(std::uint32_t i, double horizon, EventKind& kind) const {
    const Kinematics& k = kin_[i];
    const int layer = CellGrid::coord(k.cell, 2);
    const double half = 0.5 * model_.diameter[species_[i]];
    const double g = model_.gravity;
    double best = kNever;
    if (geo_.lower(2, layer) <= plate_.top() + half) {
      const motion::PlateContact pc = plate_.next_contact(now_, k.r[2], k.v[2], g, half, horizon);
      if (pc.time != kNever) {
        best = pc.time;
        kind = pc.contact ? EventKind::plate : EventKind::recheck;
      }
    }
    const double lid = model_.box[2] - half;
    if (geo_.upper(2, layer) >= lid) {
      const double s = motion::rise_time(k.r[2], k.v[2], g, lid);
      if (s < best) {
        best = s;
        kind = EventKind::lid;
      }
    }
    return best;
  }

  Model model_;
  RunParameters parameters_;
  CellGrid geo_;
  std::array<std::vector<CellGrid::Step>, 3> steps_;
  std::vector<std::int32_t> head_, next_;
  Calendar queue_;
  std::vector<Kinematics> kin_;
  std::vector<std::uint8_t> species_;
  std::vector<std::uint32_t> id_;
  std::vector<double> last_collision_;
  std::vector<PairCandidate> pair_;
  std::vector<std::uint32_t> canonical_;  // empty until the first re-sort
  Counters counters_;
  Plate plate_;
  bool elastic_ = true;
  bool uniform_contact_ = true;
  double now_ = 0.0;
  std::uint64_t resort_every_ = 0, since_resort_ = 0;
};

// ---------------------------------------------------------------------------
// Drivers

#ifdef STAGE_TIMES
// -DSTAGE_TIMES: the pipelined driver's time per stage (rdtsc ticks)
std::uint64_t stage_ticks[6], stage_calls[6];
const std::uint64_t spin_ticks = std::getenv("SPIN_TICKS") ? std::stoull(std::getenv("SPIN_TICKS")) : 0;
void print_stage_times(double ns_per_tick) {
  const char* names[6] = {"pop", "prepare", "execute", "collect", "scan", "update"};
  for (int s = 0; s < 6; ++s)
    std::printf("  stage %-8s %10llu calls %7.1f ns per call\n", names[s], (unsigned long long)stage_calls[s],
                stage_calls[s] ? ns_per_tick * static_cast<double>(stage_ticks[s]) / static_cast<double>(stage_calls[s]) : 0.0);
}
#endif

#ifdef DELAY_ITERS
double delay_sink = 0.0;
#endif

// K replicas round-robin, one stage each per turn: while one replica's
// prefetches are in flight the others compute.
void run_pipelined(std::vector<Replica*>& replicas, std::uint64_t budget) {
  struct Track {
    Replica* r;
    Flight f;
    std::uint64_t done = 0;
    bool live = true;
  };
  std::vector<Track> tracks;
  for (Replica* r : replicas) tracks.push_back(Track{r, Flight{}, 0, budget > 0});
  std::size_t live = budget > 0 ? tracks.size() : 0;
  while (live > 0) {
    for (Track& t : tracks) {
      if (!t.live) continue;
#ifdef STAGE_TIMES
      const int stage = static_cast<int>(t.f.stage);
      const std::uint64_t t0 = __rdtsc();
#endif
      const StepResult s = t.r->step(t.f, kNever, t.done, budget);
#ifdef STAGE_TIMES
      stage_ticks[stage] += __rdtsc() - t0;
      ++stage_calls[stage];
#endif
#ifdef DELAY_ITERS
      {  // compute without memory traffic between stages (does a prefetch survive it?)
        double w = 1.0;
        for (int it = 0; it < DELAY_ITERS; ++it) w = w * 1.0000001 + 1e-9;
        delay_sink += w;
      }
#endif
      if (s == StepResult::stopped || (s == StepResult::event_done && t.done == budget)) {
        t.live = false;
        --live;
      }
    }
  }
}

// K replicas in lockstep, stage by stage: every replica takes its pop, then
// every replica its prepare, and so on (group prefetching: Chen et al.,
// "Improving Hash Join Performance through Prefetching", ICDE 2004). Each
// stage's prefetches have the other K - 1 replicas' same stage to arrive,
// and the code runs each stage's loop K times in a row, so its branches
// stay as predictable as in the plain loop.
void run_grouped(std::vector<Replica*>& replicas, std::uint64_t budget) {
  struct Track {
    Replica* r;
    Flight f;
    std::uint64_t done = 0;
    bool live = true, busy = false, full = false;
  };
  std::vector<Track> tracks;
  for (Replica* r : replicas) tracks.push_back(Track{r, Flight{}, 0, budget > 0});
  std::size_t live = budget > 0 ? tracks.size() : 0;
  while (live > 0) {
    for (Track& t : tracks) t.busy = t.live;
    for (bool again = true; again;) {  // the pops, each as many search steps as its queue needs
      again = false;
      for (Track& t : tracks) {
        if (!t.busy) continue;
        const Pop p = t.r->pop(t.f, kNever);
        if (p == Pop::again) {
          again = true;
          continue;
        }
        t.busy = false;
        if (p == Pop::stopped) {
          t.live = false;
          --live;
        } else {
          ++t.done;
        }
      }
    }
    for (Track& t : tracks)
      if (t.live) t.r->prepare(t.f);
    for (Track& t : tracks)
      if (t.live) t.full = t.r->execute(t.f);
    for (Track& t : tracks)
      if (t.live && t.full) t.r->collect(t.f);
    for (Track& t : tracks) t.busy = t.live;
    for (bool more = true; more;) {  // the scans, one level of every replica per turn
      more = false;
      for (Track& t : tracks) {
        if (!t.busy) continue;
        t.busy = t.r->scan(t.f);
        more = more || t.busy;
      }
    }
    for (Track& t : tracks) {
      if (!t.live) continue;
      t.r->finish(t.f, t.done < budget);
      if (t.done == budget) {
        t.live = false;
        --live;
      }
    }
  }
}

// The event loop as a C++20 coroutine: the same stages, a co_await after each.
struct Lane {
  struct promise_type {
    Lane get_return_object() { return Lane{std::coroutine_handle<promise_type>::from_promise(*this)}; }
    std::suspend_always initial_suspend() noexcept { return {}; }
    std::suspend_always final_suspend() noexcept { return {}; }
    void return_void() {}
    void unhandled_exception() { std::abort(); }
  };
  explicit Lane(std::coroutine_handle<promise_type> h) : handle(h) {}
  Lane(Lane&& o) noexcept : handle(std::exchange(o.handle, {})) {}
  ~Lane() {
    if (handle) handle.destroy();
  }
  std::coroutine_handle<promise_type> handle;
};

Lane event_loop(Replica& r, std::uint64_t budget) {
  Flight f;
  for (std::uint64_t done = 0; done < budget;) {
    Pop p;
    while ((p = r.pop(f, kNever)) == Pop::again) co_await std::suspend_always{};
    if (p == Pop::stopped) co_return;
    ++done;
    co_await std::suspend_always{};
    r.prepare(f);
    co_await std::suspend_always{};
    if (r.execute(f)) {
      co_await std::suspend_always{};
      r.collect(f);
    }
    co_await std::suspend_always{};
    while (r.scan(f)) co_await std::suspend_always{};
    co_await std::suspend_always{};
    r.finish(f, done < budget);
    co_await std::suspend_always{};
  }
}

void run_coroutines(std::vector<Replica*>& replicas, std::uint64_t budget) {
  std::vector<Lane> lanes;
  for (Replica* r : replicas) lanes.push_back(event_loop(*r, budget));
  std::size_t live = lanes.size();
  while (live > 0) {
    for (Lane& l : lanes) {
      if (l.handle.done()) continue;
      l.handle.resume();
      if (l.handle.done()) --live;
    }
  }
}

// ---------------------------------------------------------------------------
// Set-up: the bench's state point and protocol

Spec state_point(std::size_t n, std::uint64_t seed) {
  Spec spec = default_binary_spec();
  spec.system.particles = n;
  spec.system.number_density = 0.02;
  spec.system.restitution = restitution_from_like({0.9, 0.9});
  spec.run.seed = seed;
  spec.run.relax_time = 2.0;
  return spec;
}

motion::PlateMotion paper_plate(const RunParameters& parameters, double t0) {
  motion::PlateMotion p;
  p.amplitude = parameters.plate_amplitude;
  p.omega = 2.0 * M_PI * parameters.plate_frequency;
  p.t0 = t0;
  return p;
}

// A replica after the relaxation and the 2N-event warm-up.
std::unique_ptr<Replica> make_replica(std::size_t n, std::uint64_t seed, bool morton) {
  const Spec spec = state_point(n, seed);
  const Model model = Model::from_spec(spec);
  const RunParameters parameters = initial_parameters(spec.system);
  auto r = std::make_unique<Replica>(model, parameters, make_initial_state(model, spec.run), morton);
  r->run_until(spec.run.relax_time, std::numeric_limits<std::uint64_t>::max());
  r->set_elastic_phase(false);
  r->set_plate_motion(paper_plate(parameters, spec.run.relax_time));
  r->run_until(kNever, 2 * n);
  return r;
}

// The real engine after the same relaxation and warm-up as make_replica.
std::unique_ptr<Engine> make_engine(std::size_t n, std::uint64_t seed) {
  const Spec spec = state_point(n, seed);
  const Model model = Model::from_spec(spec);
  const RunParameters parameters = initial_parameters(spec.system);
  auto e = std::make_unique<Engine>(model, parameters, make_initial_state(model, spec.run));
  e->run_until(spec.run.relax_time);
  e->set_elastic_phase(false);
  e->set_plate_motion(paper_plate(parameters, spec.run.relax_time));
  e->run_until(kNever, 2 * n);
  return e;
}

std::uint64_t engine_hash(const Engine& e) {
  std::vector<double> state(6 * e.size());
  for (std::uint32_t s = 0; s < e.size(); ++s) e.state_at_unwrapped(s, e.now(), &state[6 * e.id(s)], &state[6 * e.id(s) + 3]);
  return Replica::hash_doubles(state);
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// This thread's CPU time: on a shared host the wall time also counts the
// time the thread waited for a core; the CPU time does not (the cache and
// memory the other tenants take it does count).
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double load_average() {
  double load = -1.0;
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &load) != 1) load = -1.0;
    std::fclose(f);
  }
  return load;
}

// With PERF_CTL set to a fifo that `perf record --control fifo:PATH -D -1`
// reads, the timed window alone is profiled.
void perf_control(const char* command) {
  const char* path = std::getenv("PERF_CTL");
  if (!path) return;
  if (std::FILE* f = std::fopen(path, "w")) {
    std::fprintf(f, "%s\n", command);
    std::fclose(f);
  }
}

// Ask for transparent huge pages (this kernel: madvise mode) for an array.
void madvise_huge(void* p, std::size_t bytes) {
  const auto begin = (reinterpret_cast<std::uintptr_t>(p) + 4095) & ~std::uintptr_t{4095};
  const auto end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~std::uintptr_t{4095};
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

// The process's memory in transparent huge pages, kB (from /proc/self/smaps_rollup).
long huge_kb() {
  std::FILE* f = std::fopen("/proc/self/smaps_rollup", "r");
  if (!f) return -1;
  char line[256];
  long kb = -1;
  while (std::fgets(line, sizeof line, f))
    if (std::sscanf(line, "AnonHugePages: %ld kB", &kb) == 1) break;
  std::fclose(f);
  return kb;
}

bool same(const char* what, std::uint64_t a, std::uint64_t b) {
  std::printf("  %-40s %20llu %20llu  %s\n", what, (unsigned long long)a, (unsigned long long)b, a == b ? "same" : "DIFFERENT");
  return a == b;
}

// The machine's memory-level parallelism: K independent chains of dependent
// loads through one array of `bytes` (every 64-byte line once, in one random
// cycle, Sattolo's algorithm as in granmix bench's latency probe), advanced
// together. ns per load for K chains: the latency divided by the misses the
// core keeps in flight, the bound on what interleaving K replicas can give.
int memory_parallelism(std::size_t bytes, bool huge) {
  struct alignas(64) Line {
    std::uint64_t next;
  };
  const std::size_t n = std::max<std::size_t>(bytes / sizeof(Line), 64);
  std::vector<Line> lines(n);
  if (huge) madvise_huge(lines.data(), n * sizeof(Line));
  for (std::size_t i = 0; i < n; ++i) lines[i].next = i;
  std::uint64_t state = 1;
  auto random_below = [&](std::uint64_t m) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return (state >> 33) % m;
  };
  for (std::size_t i = n - 1; i > 0; --i) std::swap(lines[i].next, lines[random_below(i)].next);
  std::printf("%zu MB%s: ns per load with K chains in flight (load %.2f)\n", bytes >> 20, huge ? ", huge pages" : "",
              load_average());
  for (int k : {1, 2, 4, 8, 12, 16, 24, 32}) {
    std::vector<std::uint64_t> at(k);
    // start the chains far apart along the one cycle
    std::uint64_t p = 0;
    for (int c = 0; c < k; ++c) {
      at[c] = p;
      for (std::size_t s = 0; s < n / k; ++s) p = lines[p].next;
    }
    const std::size_t steps = 4'000'000 / k;
    const double start = cpu_seconds();
    for (std::size_t s = 0; s < steps; ++s)
      for (int c = 0; c < k; ++c) at[c] = lines[at[c]].next;
    const double t = cpu_seconds() - start;
    std::uint64_t keep = 0;
    for (std::uint64_t a : at) keep += a;
    std::printf("  K = %2d: %6.1f ns per load (%llu)\n", k, 1e9 * t / (static_cast<double>(steps) * k),
                (unsigned long long)(keep & 1));
  }
  return 0;
}

// Does a software prefetch hide a miss on this machine? One random line of an
// array of `bytes` per step (an index array, read in order, names it), with a
// dependent computation of `work` steps after each load that needs the loaded
// value. Without prefetch each step pays the miss and the work; with the
// next step's line prefetched before the work, only the work (if the
// prefetch arrives in time). ns per step for both, and the work alone.
int prefetch_probe(std::size_t bytes, int work) {
  struct alignas(64) Line {
    std::uint64_t value;
  };
  const std::size_t n = std::max<std::size_t>(bytes / sizeof(Line), 64);
  std::vector<Line> lines(n);
  std::vector<std::uint32_t> order(n);
  std::uint64_t state = 1;
  for (std::size_t i = 0; i < n; ++i) {
    lines[i].value = i;
    order[i] = static_cast<std::uint32_t>(i);
  }
  for (std::size_t i = n - 1; i > 0; --i) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    std::swap(order[i], order[(state >> 33) % (i + 1)]);
  }
  const std::size_t steps = std::min<std::size_t>(n - 1, 2'000'000);
  auto run = [&](int mode) {  // 0: work only (same line), 1: no prefetch, 2: prefetch the next step's line
    double w = 1.0;
    const double start = cpu_seconds();
    for (std::size_t s = 0; s < steps; ++s) {
      if (mode == 2) prefetch(&lines[order[s + 1]]);
      const std::uint64_t v = lines[mode == 0 ? 0 : order[s]].value;
      w += static_cast<double>(v & 1) * 1e-30;  // the work waits for the load
      for (int it = 0; it < work; ++it) w = w * 1.0000001 + 1e-9;
    }
    const double ns = 1e9 * (cpu_seconds() - start) / static_cast<double>(steps);
    return std::make_pair(ns, w);
  };
  const auto [alone, w0] = run(0);
  const auto [plain, w1] = run(1);
  const auto [ahead, w2] = run(2);
  std::printf("%zu MB, work %d: ns per step: work alone %.1f, miss then work %.1f, prefetched a step ahead %.1f "
              "(load %.2f) %g\n",
              bytes >> 20, work, alone, plain, ahead, load_average(), (w0 + w1 + w2) * 1e-300);
  return 0;
}

// The prototype against the real engine, then the drivers against the plain loop.
int check(std::size_t n, double events_per_particle, int k) {
  bool ok = true;
  const Spec spec = state_point(n, 1);
  const Model model = Model::from_spec(spec);
  const InitialState init = make_initial_state(model, spec.run);
  const RunParameters parameters = initial_parameters(spec.system);
  Engine engine(model, parameters, init);
  Replica replica(model, parameters, init, false);
  std::printf("engine (libgranmix_engine.a) against the prototype's plain loop, N = %zu\n", n);
  ok &= same("state after construction", engine_hash(engine), replica.state_hash());
  engine.run_until(spec.run.relax_time);
  replica.run_until(spec.run.relax_time, std::numeric_limits<std::uint64_t>::max());
  ok &= same("events of the relaxation", engine.counters().events, replica.counters().events);
  ok &= same("state after the relaxation", engine_hash(engine), replica.state_hash());
  engine.set_elastic_phase(false);
  engine.set_plate_motion(paper_plate(parameters, spec.run.relax_time));
  replica.set_elastic_phase(false);
  replica.set_plate_motion(paper_plate(parameters, spec.run.relax_time));
  const auto events = static_cast<std::uint64_t>(events_per_particle * static_cast<double>(n));
  engine.run_until(kNever, events);
  replica.run_until(kNever, events);
  ok &= same("events", engine.counters().events, replica.counters().events);
  ok &= same("pair collisions", engine.counters().pair_collisions, replica.counters().pair_collisions);
  ok &= same("plate contacts", engine.counters().plate_contacts, replica.counters().plate_contacts);
  ok &= same("TC activations", engine.counters().tc_activations, replica.counters().tc_activations);
  ok &= same("state hash", engine_hash(engine), replica.state_hash());
  std::printf("  (plate contacts %llu, collisions %llu, stale %llu)\n", (unsigned long long)engine.counters().plate_contacts,
              (unsigned long long)engine.counters().pair_collisions, (unsigned long long)engine.counters().stale_events);

  for (const bool morton : {false, true}) {
    for (const char* driver : {"pipeline", "coroutine", "group", "resort"}) {
      std::printf("%s driver, K = %d, %s cells: each replica against itself run alone\n", driver, k,
                  morton ? "Morton" : "row-major");
      std::vector<std::unique_ptr<Replica>> alone, together;
      for (int s = 0; s < k; ++s) {
        alone.push_back(make_replica(n, 1 + s, morton));
        together.push_back(make_replica(n, 1 + s, morton));
      }
      std::vector<Replica*> lanes;
      for (auto& r : together) lanes.push_back(r.get());
      if (std::string(driver) == "resort") {
        for (auto& r : together) r->resort_every(n / 3);  // three re-sorts per particle's worth of events
        run_pipelined(lanes, events);
      } else if (std::string(driver) == "pipeline") {
        run_pipelined(lanes, events);
      } else if (std::string(driver) == "group") {
        run_grouped(lanes, events);
      } else {
        run_coroutines(lanes, events);
      }
      for (int s = 0; s < k; ++s) {
        alone[s]->run_until(kNever, events);
        char what[64];
        std::snprintf(what, sizeof what, "replica %d: events", s);
        ok &= same(what, alone[s]->counters().events, together[s]->counters().events);
        std::snprintf(what, sizeof what, "replica %d: state hash", s);
        ok &= same(what, alone[s]->state_hash(), together[s]->state_hash());
        if (morton) continue;  // Morton numbering is another (equally valid) order of the same system
        // row-major cells are the engine's: the interleaved replica is the real engine's run
        const std::unique_ptr<Engine> reference = make_engine(n, 1 + s);
        reference->run_until(kNever, events);
        std::snprintf(what, sizeof what, "replica %d: events, engine", s);
        ok &= same(what, reference->counters().events, together[s]->counters().events);
        std::snprintf(what, sizeof what, "replica %d: state hash, engine", s);
        ok &= same(what, engine_hash(*reference), together[s]->state_hash());
      }
    }
  }
  std::printf("%s\n", ok ? "all the same" : "SOME DIFFER");
  return ok ? 0 : 1;
}

// The timed events, in a function of their own so that a profiler can be
// told to count this alone (callgrind --toggle-collect=*timed_window*).
[[gnu::noinline]] bool timed_window(const std::string& driver, std::vector<Replica*>& lanes, std::uint64_t events) {
  if (driver == "plain") {
    for (Replica* r : lanes) r->run_until(kNever, events);
  } else if (driver == "pipeline") {
    run_pipelined(lanes, events);
  } else if (driver == "coroutine") {
    run_coroutines(lanes, events);
  } else if (driver == "group") {
    run_grouped(lanes, events);
  } else {
    return false;
  }
  return true;
}

// Interleaved A/B inside one process: the same K replicas advanced in short
// windows, the drivers taking turns (plain = the K replicas one after
// another; pipeline; coroutine), so that the host's slow changes hit every
// driver alike. Every driver continues the same trajectories, so the final
// state is that of a plain run of the same total length. Prints each
// driver's median and quartiles of CPU ns per event, and the median of the
// per-window ratios to plain.
int ab(std::size_t n, int k, double events_per_particle, int windows, bool morton, double resort_per_particle) {
  std::vector<std::unique_ptr<Replica>> replicas;
  std::vector<Replica*> lanes;
  for (int s = 0; s < k; ++s) {
    replicas.push_back(make_replica(n, 1 + s, morton));
    if (resort_per_particle > 0.0) replicas.back()->resort_every(static_cast<std::uint64_t>(resort_per_particle * n));
    lanes.push_back(replicas.back().get());
  }
  const auto events = static_cast<std::uint64_t>(events_per_particle * static_cast<double>(n));
  const std::vector<std::string> drivers{"plain", "pipeline", "coroutine", "group"};
  std::vector<std::vector<double>> ns(drivers.size());
  std::vector<double> cpu(drivers.size(), 0.0), collisions(drivers.size(), 0.0);
  auto all_collisions = [&] {
    std::uint64_t c = 0;
    for (const Replica* r : lanes) c += r->counters().pair_collisions;
    return static_cast<double>(c);
  };
  const double load_start = load_average();
  for (int w = 0; w < windows; ++w) {
    for (std::size_t d = 0; d < drivers.size(); ++d) {
      const std::size_t which = (d + static_cast<std::size_t>(w)) % drivers.size();  // rotate the order
      const double collisions_before = all_collisions();
      const double start = cpu_seconds();
      timed_window(drivers[which], lanes, events);
      const double spent = cpu_seconds() - start;
      ns[which].push_back(1e9 * spent / static_cast<double>(events * k));
      cpu[which] += spent;
      collisions[which] += all_collisions() - collisions_before;
    }
  }
  auto quantile = [](std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
  };
  std::uint64_t combined = 0;
  for (int s = 0; s < k; ++s) combined ^= replicas[s]->state_hash() + 0x9e3779b97f4a7c15ull * (s + 1);
  std::printf("AB N %zu K %d%s%s windows %d x %.3g events/particle, load %.2f-%.2f, %ld MB in huge pages, hash %016llx\n",
              n, k, morton ? " morton" : "", resort_per_particle > 0 ? " resort" : "", windows, events_per_particle,
              load_start, load_average(), huge_kb() / 1024, (unsigned long long)combined);
  for (std::size_t d = 0; d < drivers.size(); ++d) {
    std::vector<double> ratio;
    for (int w = 0; w < windows; ++w) ratio.push_back(ns[d][w] / ns[0][w]);
    std::printf("  %-10s ns/event median %7.1f (quartiles %7.1f %7.1f)  ratio to plain: median %.3f (quartiles %.3f %.3f)"
                "  collisions/s per core %.3g\n",
                drivers[d].c_str(), quantile(ns[d], 0.5), quantile(ns[d], 0.25), quantile(ns[d], 0.75),
                quantile(ratio, 0.5), quantile(ratio, 0.25), quantile(ratio, 0.75), collisions[d] / cpu[d]);
  }
  return 0;
}

int bench(std::size_t n, int k, const std::string& driver, double events_per_particle, bool morton,
          double resort_per_particle, std::uint64_t first_seed, int windows) {
  const auto events = static_cast<std::uint64_t>(events_per_particle * static_cast<double>(n));
  std::uint64_t collisions = 0, total = 0;
  std::uint64_t combined = 0;
  double seconds = 0.0, cpu = 0.0;
  std::size_t bytes = 0;
  if (driver == "engine") {
    // the real engine, the K replicas one after another (the Simulation's protocol)
    for (int s = 0; s < k; ++s) {
      const std::unique_ptr<Engine> engine = make_engine(n, first_seed + s);
      Engine& e = *engine;
      const Counters before = e.counters();
      const auto start = std::chrono::steady_clock::now();
      const double cpu_start = cpu_seconds();
      e.run_until(kNever, events);
      cpu += cpu_seconds() - cpu_start;
      seconds += seconds_since(start);
      collisions += e.counters().pair_collisions - before.pair_collisions;
      total += e.counters().events - before.events;
      const std::uint64_t h = engine_hash(e);
      std::printf("replica seed %llu: events %llu hash %016llx\n", (unsigned long long)(first_seed + s),
                  (unsigned long long)e.counters().events, (unsigned long long)h);
      combined ^= h + 0x9e3779b97f4a7c15ull * (s + 1);
      bytes = e.memory_bytes();
    }
  } else {
    std::vector<std::unique_ptr<Replica>> replicas;
    for (int s = 0; s < k; ++s) replicas.push_back(make_replica(n, first_seed + s, morton));
    std::vector<Replica*> lanes;
    std::vector<Counters> before;
    for (auto& r : replicas) {
      lanes.push_back(r.get());
      before.push_back(r->counters());
      if (resort_per_particle > 0.0) r->resort_every(static_cast<std::uint64_t>(resort_per_particle * n));
    }
    perf_control("enable");
#ifdef STAGE_TIMES
    const std::uint64_t ticks_start = __rdtsc();
#endif
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = cpu_seconds();
    // The events in `windows` equal parts, each timed: how the rate drifts
    // over the run (as the initial order decays, or the re-sorts keep it).
    const std::uint64_t per_window = events / static_cast<std::uint64_t>(windows);
    for (int w = 0; w < windows; ++w) {
      std::uint64_t events_before = 0, collisions_before = 0;
      for (const Replica* r : lanes) {
        events_before += r->counters().events;
        collisions_before += r->counters().pair_collisions;
      }
      const double window_start = cpu_seconds();
      if (!timed_window(driver, lanes, w + 1 < windows ? per_window : events - per_window * (windows - 1))) {
        std::fprintf(stderr, "unknown driver '%s' (plain, pipeline, coroutine, group, engine)\n", driver.c_str());
        return 2;
      }
      const double window_cpu = cpu_seconds() - window_start;
      std::uint64_t window_events = 0, window_collisions = 0;
      for (const Replica* r : lanes) {
        window_events += r->counters().events;
        window_collisions += r->counters().pair_collisions;
      }
      window_events -= events_before;
      window_collisions -= collisions_before;
      if (windows > 1) {
        std::printf("WINDOW %d of %d: events/particle %.3g-%.3g ns/event %.1f collisions/s %.4g\n", w + 1, windows,
                    static_cast<double>(w * per_window) / n, static_cast<double>(w * per_window + window_events) / n,
                    1e9 * window_cpu / static_cast<double>(window_events), window_collisions / window_cpu);
        std::fflush(stdout);
      }
    }
    cpu = cpu_seconds() - cpu_start;
    seconds = seconds_since(start);
#ifdef STAGE_TIMES
    const std::uint64_t ticks_end = __rdtsc();
#endif
    perf_control("disable");
#ifdef STAGE_TIMES
    print_stage_times(1e9 * seconds / static_cast<double>(ticks_end - ticks_start));
#endif
    for (int s = 0; s < k; ++s) {
      const Replica& r = *replicas[s];
      collisions += r.counters().pair_collisions - before[s].pair_collisions;
      total += r.counters().events - before[s].events;
      const std::uint64_t h = r.state_hash();
      std::printf("replica seed %llu: events %llu hash %016llx\n", (unsigned long long)(first_seed + s),
                  (unsigned long long)r.counters().events, (unsigned long long)h);
      combined ^= h + 0x9e3779b97f4a7c15ull * (s + 1);
    }
    bytes = replicas[0]->memory_bytes();
  }
  double load[3] = {0, 0, 0};
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf %lf %lf", &load[0], &load[1], &load[2]) != 3) load[0] = -1;
    std::fclose(f);
  }
  // rates per CPU second (see cpu_seconds); the wall time beside them
  std::printf("RESULT N %zu K %d driver %s%s%s events/s %.4g collisions/s %.4g ns/event %.1f cpu_s %.2f wall_s %.2f "
              "bytes/particle %.0f load %.2f hash %016llx\n",
              n, k, driver.c_str(), morton ? "+morton" : "", resort_per_particle > 0 ? "+resort" : "", total / cpu,
              collisions / cpu, 1e9 * cpu / total, cpu, seconds, static_cast<double>(bytes) / n, load[0],
              (unsigned long long)combined);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 3 && std::string(argv[1]) == "mlp") {
    return memory_parallelism(std::stoull(argv[2]) << 20, argc > 3 && std::string(argv[3]) == "--huge");
  }
  if (argc >= 4 && std::string(argv[1]) == "prefetch") {
    return prefetch_probe(std::stoull(argv[2]) << 20, std::stoi(argv[3]));
  }
  if (argc >= 6 && std::string(argv[1]) == "ab") {
    bool morton = false;
    double resort = 0.0;
    for (int a = 6; a < argc; ++a) {
      const std::string arg = argv[a];
      if (arg == "--morton") morton = true;
      else if (arg == "--resort" && a + 1 < argc) resort = std::stod(argv[++a]);
    }
    return ab(std::stoul(argv[2]), std::stoi(argv[3]), std::stod(argv[4]), std::stoi(argv[5]), morton, resort);
  }
  if (argc >= 4 && std::string(argv[1]) == "check") {
    return check(std::stoul(argv[2]), std::stod(argv[3]), argc > 4 ? std::stoi(argv[4]) : 4);
  }
  if (argc >= 6 && std::string(argv[1]) == "bench") {
    bool morton = false;
    double resort = 0.0;
    std::uint64_t seed = 1;
    int windows = 1;
    for (int a = 6; a < argc; ++a) {
      const std::string arg = argv[a];
      if (arg == "--morton") morton = true;
      else if (arg == "--resort" && a + 1 < argc) resort = std::stod(argv[++a]);
      else if (arg == "--seed" && a + 1 < argc) seed = std::stoull(argv[++a]);
      else if (arg == "--windows" && a + 1 < argc) windows = std::max(1, std::stoi(argv[++a]));
      else {
        std::fprintf(stderr, "unknown option '%s'\n", arg.c_str());
        return 2;
      }
    }
    return bench(std::stoul(argv[2]), std::stoi(argv[3]), argv[4], std::stod(argv[5]), morton, resort, seed,
                 windows);
  }
  std::fprintf(stderr,
               "usage: %s check N EVENTS_PER_PARTICLE [K]\n"
               "       %s ab N K EVENTS_PER_PARTICLE_PER_WINDOW WINDOWS [--morton] [--resort E]\n"
               "       %s bench N K plain|pipeline|coroutine|group|engine EVENTS_PER_PARTICLE [--morton] [--resort E] "
               "[--seed S] [--windows W]\n",
               argv[0], argv[0], argv[0]);
  return 2;
}
