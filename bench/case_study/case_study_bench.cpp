// The case study end to end: the 60 s overtaking scenario at a 1 ms macro step, MiL and SiL,
// built from the shipped scenario files with every module the CLI registers.
//
// Measured per iteration: initialize, run to 60 s, finish (what `vecusim run` times as its
// wall time), in CPU time of the thread; building the scenario (parsing, loading the
// plug-ins) is outside. `recorded` is what the run writes into a temporary folder:
//   0  nothing, the simulation alone;
//   1  the scenario's outputs as shipped: signals.csv and the bus's can_frames.csv;
//   2  signals.mf4 in place of signals.csv (the signals' binary values), can_frames.csv;
//   3  signals.mf4 alone.
// Counter realtime_factor: simulated seconds per CPU second.
// Target: SiL >= 2000x real time on one core; SiL with ten checks (BM_CaseStudySilChecks) at
// least 90 % of SiL's speed.
//
//   build/bin/case_study_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <time.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "vecusim/recording/signal_recorders.hpp"
#include "vecusim/app/modules.hpp"
#include "vecusim/results.hpp"
#include "vecusim/scenario.hpp"

namespace {

double thread_cpu_seconds() {
  timespec t{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

std::vector<std::string> recording_overrides(int recorded) {
  if (recorded == 2) return {"simulation.outputs.signals_csv=false", "simulation.outputs.signals_mf4=true"};
  if (recorded == 3)
    return {"simulation.outputs.signals_csv=false", "simulation.outputs.signals_mf4=true",
            "bus.chassis.frames_csv=false"};
  return {};
}

void run_case_study(benchmark::State& state, const char* file) {
  const int recording = static_cast<int>(state.range(0));
  const bool recorded = recording != 0;
  const std::filesystem::path scenario_file = std::filesystem::path(VECUSIM_SOURCE_DIR) / "configs" / file;
  // One folder per process, so that benchmark processes side by side keep to their own.
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("vecusim-case-study-bench-" + std::to_string(::getpid()));
  vecusim::ScenarioBuilder builder;
  vecusim::app::register_modules(builder);
  const vecusim::Scenario scenario = vecusim::Scenario::load(scenario_file, recording_overrides(recording));
  const auto settings = vecusim::ScenarioBuilder::read_simulation(scenario);
  double total = 0;
  for (auto _ : state) {
    std::unique_ptr<vecusim::System> system = builder.build(scenario);
    std::unique_ptr<vecusim::ResultFiles> results;
    if (recorded) results = std::make_unique<vecusim::ResultFiles>(out);
    const double start = thread_cpu_seconds();
    if (results) vecusim::recording::record_signals(*system, *results);
    system->initialize(results.get());
    system->run_until(settings.stop_time);
    system->finish();
    if (results) results->commit();
    const double seconds = thread_cpu_seconds() - start;
    state.SetIterationTime(seconds);
    total += seconds;
  }
  state.counters["realtime_factor"] =
      vecusim::to_seconds(settings.stop_time) * static_cast<double>(state.iterations()) / total;
  if (recorded) std::filesystem::remove_all(out);
}

void BM_CaseStudyMil(benchmark::State& state) { run_case_study(state, "recuperation_mil.toml"); }
void BM_CaseStudySil(benchmark::State& state) { run_case_study(state, "recuperation_sil.toml"); }
// The SiL run with ten checks evaluated while it goes (bench/case_study/sil_ten_checks.toml).
// Target: at least 90 % of BM_CaseStudySil's speed.
void BM_CaseStudySilChecks(benchmark::State& state) {
  run_case_study(state, "../bench/case_study/sil_ten_checks.toml");
}

BENCHMARK(BM_CaseStudyMil)->ArgName("recorded")->DenseRange(0, 2)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CaseStudySil)->ArgName("recorded")->DenseRange(0, 3)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CaseStudySilChecks)->ArgName("recorded")->Arg(0)->UseManualTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
