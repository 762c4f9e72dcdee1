// Damaged DBC text: every prefix of a file and randomly mutated copies either parse or
// fail with vecusim::Error; nothing else escapes and nothing crashes (run these under the
// sanitizer build too).
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "vecusim/dbc/codec.hpp"
#include "vecusim/dbc/database.hpp"
#include "vecusim/error.hpp"

namespace vecusim::dbc {
namespace {

std::string shared_file(const std::string& name) {
  std::ifstream in(std::string(VECUSIM_TEST_DATA_DIR) + "/dbc/cantools/" + name, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Parses and, when that works, decodes and encodes every message once.
void exercise(const std::string& text) {
  try {
    const Database db = parse_dbc(text, "damaged.dbc");
    std::vector<std::uint8_t> payload(64, 0xA5);
    for (const Message& m : db.messages()) {
      (void)decode(m, payload);
      std::vector<std::uint8_t> out(m.length);
      try {
        encode(m, {}, out);
      } catch (const Error&) {
      }
    }
  } catch (const Error& e) {
    EXPECT_EQ(make_error_code(errc::bad_input_file), e.code()) << e.what();
  }
}

TEST(DbcRobustness, EveryPrefixParsesOrFailsCleanly) {
  for (const char* name : {"multiplex_2.dbc", "attributes.dbc", "choices.dbc", "floating_point.dbc"}) {
    const std::string text = shared_file(name);
    ASSERT_FALSE(text.empty()) << name;
    for (std::size_t n = 0; n <= text.size(); ++n) exercise(text.substr(0, n));
  }
}

TEST(DbcRobustness, MutatedFilesParseOrFailCleanly) {
  const std::string original = shared_file("tesla_can.dbc");
  std::mt19937 rng(2024);
  const std::string alphabet = " \n\t\"';:|@+-()[],.0123456789AMmx_SGBOVAL";
  for (int round = 0; round < 300; ++round) {
    std::string text = original;
    for (int k = 0; k < 5; ++k) text[rng() % text.size()] = alphabet[rng() % alphabet.size()];
    exercise(text);
  }
}

}  // namespace
}  // namespace vecusim::dbc
