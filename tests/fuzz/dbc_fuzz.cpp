// libFuzzer target: DBC text. Anything may come in; what must never happen is a crash, a
// hang, a leak or undefined behaviour. Malformed text ends in vecusim::Error, whose
// message names the place.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "vecusim/dbc/database.hpp"
#include "vecusim/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto db = vecusim::dbc::parse_dbc(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.dbc");
    static_cast<void>(db.messages().size());
  } catch (const vecusim::Error&) {
  }
  return 0;
}
