// Benchmark of W2 (workloads.hpp, README.md): one complete run over [0, 600 s) per
// iteration.
#include <benchmark/benchmark.h>

#include <chrono>

#include "workloads.hpp"

namespace vecusim::bus::bench {
namespace {

void run(benchmark::State& state, std::uint64_t error_every) {
  const TimePoint stop{std::chrono::seconds(600)};
  W2Result r{};
  double wall = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    r = run_w2(stop, error_every);
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(wall);
  }
  state.counters["frames"] = static_cast<double>(r.frames);
  state.counters["bus_load"] = r.load;
  state.counters["max_response_top8_us"] = static_cast<double>(r.max_response_top8.count()) / 1e3;
  state.counters["wall_s"] = wall;
  state.counters["real_time_factor"] = to_seconds(stop) / wall;
  state.counters["allocs_per_frame"] = static_cast<double>(r.allocations) / static_cast<double>(r.frames);
}

void W2_Periodic(benchmark::State& state) { run(state, 0); }
// One bit error per 1 000 frames on the wire (target: at least 80 % of W2's speed).
void W2_PeriodicBitErrors(benchmark::State& state) { run(state, 1000); }

BENCHMARK(W2_PeriodicBitErrors)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(W2_Periodic)->UseManualTime()->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace
}  // namespace vecusim::bus::bench
