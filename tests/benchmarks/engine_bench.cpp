// Google Benchmark micro-benchmarks of the engine's parts and of the real
// event loop. Not run by ctest (timings are not tests); run
//   ./build/tests/engine_bench
// Figures are recorded in docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include <limits>

#include "event_queue.hpp"
#include "initial_state.hpp"
#include "model.hpp"
#include "sampler.hpp"
#include "granmix/parameters.hpp"
#include "granmix/simulation.hpp"
#include "motion.hpp"
#include "random.hpp"

namespace granmix {
namespace {

// The engine's pattern: pop the earliest entry and move it later.
template <class Queue>
void BM_QueuePopAndReschedule(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  Queue q;
  q.reset(n);
  Random rng(1);
  for (std::uint32_t i = 0; i < n; ++i) q.update(i, rng.uniform() * 10.0);
  for (auto _ : state) {
    const std::uint32_t top = q.top();
    q.update(top, q.top_time() + rng.uniform() * 10.0);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_QueuePopAndReschedule<HeapQueue>)->Arg(100000)->Arg(500000);
BENCHMARK(BM_QueuePopAndReschedule<CalendarQueue>)->Arg(100000)->Arg(500000);

void BM_PairContactTime(benchmark::State& state) {
  Random rng(2);
  double dr[64][3], dv[64][3];
  for (auto& r : dr)
    for (double& x : r) x = 4.0 * (rng.uniform() - 0.5);
  for (auto& v : dv)
    for (double& x : v) x = 2.0 * (rng.uniform() - 0.5);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(motion::pair_contact_time(dr[k & 63], dv[k & 63], 1.0));
    ++k;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PairContactTime);

// The real engine at the paper's state point: events per second.
void BM_EngineEvents(benchmark::State& state) {
  Spec spec = default_binary_spec();
  spec.system.particles = static_cast<std::size_t>(state.range(0));
  spec.system.restitution = restitution_from_like({0.9, 0.9});
  spec.run.relax_time = 1.0;
  spec.run.time = 1e9;
  spec.run.sample_interval = 1e8;
  spec.run.vacf_waiting_times.clear();
  Simulation sim(spec);
  sim.advance_to(0.0);
  const std::uint64_t before = sim.counters().pair_collisions;
  for (auto _ : state) sim.advance_events(10000);
  state.SetItemsProcessed(state.iterations() * 10000);
  state.counters["collisions/s"] = benchmark::Counter(
      static_cast<double>(sim.counters().pair_collisions - before), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EngineEvents)->Arg(100000)->Unit(benchmark::kMillisecond)->MinTime(3.0);

// One sample of every observable (Sampler::sample) of the paper's vibrated
// binary mixture, in the second half of the run (the height profiles on)
// with one live VACF origin: what a run pays per sample, per particle.
void BM_SamplerSample(benchmark::State& state) {
  Spec spec = default_binary_spec();
  spec.system.particles = static_cast<std::size_t>(state.range(0));
  spec.run.relax_time = 0.5;
  spec.run.time = 1e6;
  spec.run.sample_interval = 0.5;
  spec.run.vacf_waiting_times = {0.5 * spec.run.time};
  const Model model = Model::from_spec(spec);
  Engine engine(model, initial_parameters(spec.system), make_initial_state(model, spec.run));
  engine.run_until(1.0);
  Sampler sampler(model, spec.run);
  double tau = spec.run.vacf_waiting_times[0];
  sampler.sample(engine, tau);  // the VACF's origin
  for (auto _ : state) {
    tau += spec.run.sample_interval;
    sampler.sample(engine, tau);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(spec.system.particles));
}
BENCHMARK(BM_SamplerSample)->Arg(20000)->Arg(500000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace granmix

BENCHMARK_MAIN();
