// libFuzzer target: a CAN trace in the format given at build time (VECUSIM_FUZZ_FORMAT:
// candump, asc or blf), read to its end. A malformed trace must end in vecusim::Error with
// its place, never in a crash, a hang, a leak or undefined behaviour.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "vecusim/error.hpp"
#include "vecusim/trace/reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const auto reader = vecusim::trace::make_reader(vecusim::trace::TraceFormat::VECUSIM_FUZZ_FORMAT, in, "fuzz");
    vecusim::trace::TraceRecord record;
    while (reader->next(record)) {
    }
  } catch (const vecusim::Error&) {
  }
  return 0;
}
