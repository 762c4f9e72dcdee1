// Building a large system: N components, each with an input and an output, chained by N - 1
// connections, through add, configure, connect and initialize. Declaring ports, finding
// names and joining them must stay linear or n log n (a million plants is a plausible
// generated rest-bus or FMU interface), so items_per_second (components) must not fall with N.
#include <memory>
#include <string>

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include "vecusim/system.hpp"

namespace {

using namespace vecusim;

class PassThrough final : public Component {
 public:
  using Component::Component;
  std::string kind() const override { return "pass-through"; }
  void configure(ComponentContext& ctx) override {
    u_ = ctx.input<double>("u");
    y_ = ctx.output<double>("y");
    ctx.set_stepped();
  }
  void step(TimePoint, Duration) override { y_.write(u_.read()); }

 private:
  Input<double> u_;
  Output<double> y_;
};

void BM_BuildChain(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  std::vector<std::string> names;
  for (std::size_t i = 0; i < n; ++i) names.push_back(fmt::format("p{}", i));
  for (auto _ : state) {
    SystemOptions options;
    options.coupling = state.range(1) == 0 ? Coupling::jacobi : Coupling::gauss_seidel;
    System system(options);
    for (const std::string& name : names) system.emplace<PassThrough>(name);
    system.configure();
    for (std::size_t i = 1; i < n; ++i)
      if (system.connect(names[i - 1] + ".y", names[i] + ".u")) state.SkipWithError("connection refused");
    system.initialize();
    benchmark::DoNotOptimize(system.signals().size());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));  // components per second
}
BENCHMARK(BM_BuildChain)
    ->ArgsProduct({{1'000, 10'000, 100'000}, {0, 1}})
    ->ArgNames({"components", "gauss_seidel"})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
