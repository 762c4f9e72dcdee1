// libFuzzer target: scenario TOML, parsed and its [simulation] table read. Bad input must
// end in vecusim::Error with file:line:col, never in a crash, a hang, a leak or undefined
// behaviour.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "vecusim/error.hpp"
#include "vecusim/scenario.hpp"
#include "vecusim/system.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto scenario =
        vecusim::Scenario::parse(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.toml");
    static_cast<void>(vecusim::ScenarioBuilder::read_simulation(scenario));
  } catch (const vecusim::Error&) {
  }
  return 0;
}
