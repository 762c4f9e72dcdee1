// The DBC files in the shared reference folder, checked against what an independent
// implementation (cantools 43.0.0) made of them: the parsed structure of every message and
// signal, and every encode / off-grid encode / decode vector. See the folder's README.md
// for the schema. Every file must parse and every vector must pass.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "vecusim/dbc/codec.hpp"
#include "vecusim/dbc/database.hpp"

namespace vecusim::dbc {
namespace {

using nlohmann::json;

const std::filesystem::path shared_dbc = std::filesystem::path(VECUSIM_TEST_DATA_DIR) / "dbc" / "cantools";

// Runs when the binary starts (the parameter list is built then): a missing folder gives an
// empty list, which DbcVectorFiles.AllTenFilesArePresent reports, instead of an exception
// that would stop the binary before any test runs.
std::vector<std::string> vector_files() {
  std::vector<std::string> names;
  std::error_code error;
  for (const auto& e : std::filesystem::directory_iterator(shared_dbc, error)) {
    const std::string n = e.path().filename().string();
    const std::string suffix = ".vectors.json";
    if (n.size() > suffix.size() && n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0)
      names.push_back(n.substr(0, n.size() - suffix.size()));
  }
  std::sort(names.begin(), names.end());
  return names;
}

json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error("cannot open " + p.string());
  return json::parse(in);
}

std::vector<std::uint8_t> from_hex(const std::string& hex) {
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2)
    out.push_back(static_cast<std::uint8_t>(std::stoul(hex.substr(i, 2), nullptr, 16)));
  return out;
}

std::string to_hex(std::span<const std::uint8_t> bytes) {
  std::string out;
  for (const std::uint8_t b : bytes) out += fmt::format("{:02x}", b);
  return out;
}

double number(const json& j) {
  if (j.is_string()) {
    const auto s = j.get<std::string>();
    if (s == "NaN") return std::nan("");
    if (s == "Infinity") return HUGE_VAL;
    if (s == "-Infinity") return -HUGE_VAL;
    throw std::runtime_error("not a number: " + s);
  }
  return j.get<double>();
}

Value value_of(const json& j) {
  if (j.is_number_unsigned()) return j.get<std::uint64_t>();
  if (j.is_number_integer()) return j.get<std::int64_t>();
  return number(j);
}

// Text of a JSON integer, for exact comparison of 64-bit values.
std::string integer_text(const json& j) {
  if (j.is_number_unsigned()) return fmt::format("{}", j.get<std::uint64_t>());
  return fmt::format("{}", j.get<std::int64_t>());
}

void expect_close(double expected, double actual, const std::string& what) {
  if (std::isnan(expected)) {
    EXPECT_TRUE(std::isnan(actual)) << what;
    return;
  }
  if (std::isinf(expected)) {
    EXPECT_EQ(expected, actual) << what;
    return;
  }
  const double tolerance = 1e-9 * std::max(1.0, std::fabs(expected));
  EXPECT_NEAR(expected, actual, tolerance) << what;
}

void expect_raw(const json& expected, RawValue raw, const std::string& what) {
  if (expected.is_number_integer()) {
    ASSERT_TRUE(raw.is_integer()) << what;
    EXPECT_EQ(integer_text(expected), raw.to_string()) << what;
  } else {
    ASSERT_FALSE(raw.is_integer()) << what;
    const double e = number(expected);
    if (std::isnan(e))
      EXPECT_TRUE(std::isnan(raw.as_double())) << what;
    else
      EXPECT_EQ(e, raw.as_double()) << what;
  }
}

void expect_physical(const Signal& s, const json& expected, const DecodedSignal& d, const std::string& what) {
  if (expected.is_number_integer() && s.plan.integral_scaling && d.raw.is_integer())
    EXPECT_EQ(integer_text(expected), format_physical(s, d.raw)) << what;
  else
    expect_close(number(expected), d.physical, what);
}

class DbcVectors : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    vectors_ = read_json(shared_dbc / (GetParam() + ".vectors.json"));
    db_ = load_dbc(shared_dbc / (GetParam() + ".dbc"));
  }

  const Message& message(const json& v) {
    const bus::CanId id{v.at("frame_id").get<std::uint32_t>(), v.at("is_extended_frame").get<bool>()};
    const Message* m = db_.find(id);
    if (!m) throw std::runtime_error(fmt::format("no message {}", v.at("message").get<std::string>()));
    return *m;
  }

  // Decodes `data` and compares with `decoded` / `raw` / `labels` of a vector entry: the
  // same signals, the same values.
  void check_decode(const Message& m, const json& entry, const std::string& where) {
    const auto data = from_hex(entry.at("data").get<std::string>());
    const auto decoded = decode(m, data);
    std::map<std::string, const DecodedSignal*> ours;
    for (const DecodedSignal& d : decoded) ours[m.signals[d.index].name] = &d;
    std::set<std::string> theirs;
    for (const auto& [name, value] : entry.at("decoded").items()) {
      theirs.insert(name);
      const auto it = ours.find(name);
      if (it == ours.end()) {
        ADD_FAILURE() << where << ": signal " << name << " not decoded";
        continue;
      }
      const Signal& s = m.signals[it->second->index];
      expect_physical(s, value, *it->second, where + " decoded " + name);
      expect_raw(entry.at("raw").at(name), it->second->raw, where + " raw " + name);
    }
    for (const auto& [name, d] : ours) EXPECT_TRUE(theirs.count(name)) << where << ": extra signal " << name;
    if (entry.contains("labels"))
      for (const auto& [name, label] : entry.at("labels").items()) {
        const Signal* s = m.find_signal(name);
        ASSERT_NE(s, nullptr) << where << " " << name;
        const std::string* ours_label = s->describe(ours.at(name)->raw.as_signed());
        ASSERT_NE(ours_label, nullptr) << where << ": no label for " << name;
        EXPECT_EQ(label.get<std::string>(), *ours_label) << where << " label " << name;
      }
  }

  std::vector<std::uint8_t> encode_entry(const Message& m, const json& entry) {
    std::vector<std::pair<std::string, Value>> named;
    for (const auto& [name, value] : entry.at("input").items()) named.emplace_back(name, value_of(value));
    const auto values = by_name(m, named);
    std::vector<std::uint8_t> payload(m.length);
    const EncodeReport report = encode(m, values, payload, EncodeOptions{RangePolicy::error});
    EXPECT_EQ(report.inactive, 0u);
    EXPECT_EQ(report.clamped, 0u);
    EXPECT_EQ(report.encoded, values.size()) << "every active signal is given";
    return payload;
  }

  json vectors_;
  Database db_;
};

TEST_P(DbcVectors, StructureMatchesCantools) {
  const json& dump = vectors_.at("database");
  ASSERT_EQ(dump.at("messages").size(), db_.messages().size());
  EXPECT_EQ(dump.at("version").get<std::string>(), db_.version());
  for (const json& jm : dump.at("messages")) {
    const std::string name = jm.at("name").get<std::string>();
    SCOPED_TRACE(name);
    const Message* m = db_.find(name);
    ASSERT_NE(m, nullptr);
    EXPECT_EQ(jm.at("frame_id").get<std::uint32_t>(), m->id.value);
    EXPECT_EQ(jm.at("is_extended_frame").get<bool>(), m->id.extended);
    EXPECT_EQ(jm.at("dbc_id").get<std::uint32_t>(), m->dbc_id());
    EXPECT_EQ(jm.at("length").get<std::uint32_t>(), m->length);
    EXPECT_EQ(jm.at("is_fd").get<bool>(), m->is_fd());
    EXPECT_EQ(jm.at("senders").get<std::vector<std::string>>(), m->senders);
    EXPECT_EQ(jm.at("comment").is_null() ? std::string() : jm.at("comment").get<std::string>(), m->comment);
    EXPECT_EQ(jm.at("is_multiplexed").get<bool>(), m->is_multiplexed());
    if (jm.at("cycle_time").is_null())
      EXPECT_FALSE(m->cycle_time().has_value());
    else
      EXPECT_EQ(std::chrono::milliseconds(jm.at("cycle_time").get<std::int64_t>()), m->cycle_time());
    EXPECT_EQ(jm.at("send_type").is_null() ? std::string() : jm.at("send_type").get<std::string>(), m->send_type());
    for (const auto& [attr, value] : jm.at("attributes").items()) {
      const AttributeValue* ours = m->attributes.find(attr);
      ASSERT_NE(ours, nullptr) << attr;
      if (value.is_string())
        EXPECT_EQ(value.get<std::string>(), to_string(*ours)) << attr;
      else
        EXPECT_DOUBLE_EQ(value.get<double>(), *as_number(*ours)) << attr;
    }
    EXPECT_EQ(jm.at("attributes").size(), m->attributes.all().size());

    ASSERT_EQ(jm.at("signals").size(), m->signals.size());
    for (std::size_t i = 0; i < m->signals.size(); ++i) {
      const json& js = jm.at("signals")[i];
      const Signal& s = m->signals[i];
      SCOPED_TRACE(s.name);
      EXPECT_EQ(js.at("name").get<std::string>(), s.name);
      EXPECT_EQ(js.at("start").get<std::uint32_t>(), s.start_bit);
      EXPECT_EQ(js.at("length").get<std::uint32_t>(), s.length);
      EXPECT_EQ(js.at("byte_order").get<std::string>() == "big_endian", s.byte_order == ByteOrder::big_endian);
      EXPECT_EQ(js.at("is_signed").get<bool>(), s.is_signed);
      EXPECT_EQ(js.at("is_float").get<bool>(), s.is_float());
      EXPECT_DOUBLE_EQ(js.at("factor").get<double>(), s.factor);
      EXPECT_DOUBLE_EQ(js.at("offset").get<double>(), s.offset);
      EXPECT_EQ(js.at("minimum").is_null(), !s.has_range());
      if (!js.at("minimum").is_null()) {
        EXPECT_DOUBLE_EQ(js.at("minimum").get<double>(), s.minimum);
        EXPECT_DOUBLE_EQ(js.at("maximum").get<double>(), s.maximum);
      }
      EXPECT_EQ(js.at("unit").is_null() ? std::string() : js.at("unit").get<std::string>(), s.unit);
      EXPECT_EQ(js.at("receivers").get<std::vector<std::string>>(), s.receivers);
      EXPECT_EQ(js.at("comment").is_null() ? std::string() : js.at("comment").get<std::string>(), s.comment);
      EXPECT_EQ(js.at("is_multiplexer").get<bool>(), s.is_multiplexer);
      EXPECT_EQ(js.at("multiplexer_signal").is_null() ? std::string() : js.at("multiplexer_signal").get<std::string>(),
                s.multiplexer);
      if (!js.at("multiplexer_ids").is_null()) {
        std::vector<std::uint64_t> ids;
        for (const MultiplexRange& r : s.multiplexer_values)
          for (std::uint64_t v = r.low; v <= r.high; ++v) ids.push_back(v);
        EXPECT_EQ(js.at("multiplexer_ids").get<std::vector<std::uint64_t>>(), ids);
      }
      const json& choices = js.at("choices");
      EXPECT_EQ(choices.is_null() ? 0u : choices.size(), s.value_descriptions.size());
      if (!choices.is_null())
        for (const auto& [raw, label] : choices.items()) {
          const std::string* ours = s.describe(std::stoll(raw));
          ASSERT_NE(ours, nullptr) << raw;
          EXPECT_EQ(label.get<std::string>(), *ours);
        }
      if (!js.at("initial_raw").is_null()) {
        ASSERT_TRUE(s.start_value().has_value());
        EXPECT_DOUBLE_EQ(js.at("initial_raw").get<double>(), *s.start_value());
      }
      EXPECT_EQ(js.at("attributes").size(), s.attributes.all().size());
    }
  }
}

TEST_P(DbcVectors, NetworkNodesAndAttributeDefinitions) {
  const json& dump = vectors_.at("database");
  ASSERT_EQ(dump.at("nodes").size(), db_.nodes().size());
  for (std::size_t i = 0; i < db_.nodes().size(); ++i) {
    const json& jn = dump.at("nodes")[i];
    EXPECT_EQ(jn.at("name").get<std::string>(), db_.nodes()[i].name);
    EXPECT_EQ(jn.at("comment").is_null() ? std::string() : jn.at("comment").get<std::string>(), db_.nodes()[i].comment);
    EXPECT_EQ(jn.at("attributes").size(), db_.nodes()[i].attributes.all().size());
  }
  for (const auto& [name, value] : dump.at("attributes").items()) {
    const AttributeValue* ours = db_.attributes().find(name);
    ASSERT_NE(ours, nullptr) << name;
    if (value.is_string())
      EXPECT_EQ(value.get<std::string>(), to_string(*ours)) << name;
    else
      EXPECT_DOUBLE_EQ(value.get<double>(), *as_number(*ours)) << name;
  }
  if (dump.at("attributes").contains("BusType")) {
    EXPECT_EQ(dump.at("attributes").at("BusType").get<std::string>(), db_.bus_type());
  }
  EXPECT_EQ(dump.at("attribute_definitions").size(), db_.attribute_definitions().size());
  for (const auto& [name, jd] : dump.at("attribute_definitions").items()) {
    SCOPED_TRACE(name);
    const std::string kind = jd.at("kind").is_null() ? std::string() : jd.at("kind").get<std::string>();
    const AttributeDefinition* d = nullptr;
    for (const AttributeDefinition& x : db_.attribute_definitions())
      if (x.name == name && to_string(x.scope) == kind) d = &x;
    ASSERT_NE(d, nullptr);
    EXPECT_EQ(jd.at("type").get<std::string>(), to_string(d->type));
    if (!jd.at("minimum").is_null()) {
      ASSERT_TRUE(d->minimum && d->maximum);
      EXPECT_DOUBLE_EQ(jd.at("minimum").get<double>(), *as_number(*d->minimum));
      EXPECT_DOUBLE_EQ(jd.at("maximum").get<double>(), *as_number(*d->maximum));
    }
    if (!jd.at("choices").is_null()) {
      EXPECT_EQ(jd.at("choices").get<std::vector<std::string>>(), d->enum_values);
    }
    const json& def = jd.at("default");
    if (def.is_null()) {
      EXPECT_FALSE(d->default_value.has_value());
    } else {
      ASSERT_TRUE(d->default_value.has_value());
      if (def.is_string())
        EXPECT_EQ(def.get<std::string>(), d->format(*d->default_value));
      else
        EXPECT_DOUBLE_EQ(def.get<double>(), *as_number(*d->default_value));
    }
  }
  EXPECT_EQ(dump.at("value_tables").size(), db_.value_tables().size());
  for (const auto& [table, values] : dump.at("value_tables").items()) {
    const ValueTable* t = db_.find_value_table(table);
    ASSERT_NE(t, nullptr) << table;
    EXPECT_EQ(values.size(), t->values.size()) << table;
  }
}

TEST_P(DbcVectors, EncodeVectors) {
  std::size_t checked = 0;
  for (const json& v : vectors_.at("vectors")) {
    const Message& m = message(v);
    for (std::size_t k = 0; k < v.at("encode").size(); ++k) {
      const json& e = v.at("encode")[k];
      const std::string where = fmt::format("{} encode[{}]", m.name, k);
      EXPECT_EQ(e.at("data").get<std::string>(), to_hex(encode_entry(m, e))) << where;
      check_decode(m, e, where);
      ++checked;
    }
  }
  EXPECT_EQ(vectors_.at("counts").at("encode").get<std::size_t>(), checked);
}

TEST_P(DbcVectors, OffGridEncodeVectorsRoundToNearest) {
  std::size_t checked = 0;
  for (const json& v : vectors_.at("vectors")) {
    const Message& m = message(v);
    for (std::size_t k = 0; k < v.at("encode_offgrid").size(); ++k) {
      const json& e = v.at("encode_offgrid")[k];
      const std::string where = fmt::format("{} encode_offgrid[{}]", m.name, k);
      const auto payload = encode_entry(m, e);
      EXPECT_EQ(e.at("data").get<std::string>(), to_hex(payload)) << where;
      for (const DecodedSignal& d : decode(m, payload)) {
        const std::string& name = m.signals[d.index].name;
        expect_raw(e.at("expected_raw").at(name), d.raw, where + " expected_raw " + name);
      }
      ++checked;
    }
  }
  EXPECT_EQ(vectors_.at("counts").at("encode_offgrid").get<std::size_t>(), checked);
}

TEST_P(DbcVectors, DecodeVectors) {
  std::size_t checked = 0;
  for (const json& v : vectors_.at("vectors")) {
    const Message& m = message(v);
    for (std::size_t k = 0; k < v.at("decode").size(); ++k) {
      const json& e = v.at("decode")[k];
      const std::string where = fmt::format("{} decode[{}]", m.name, k);
      ++checked;
      if (e.contains("error")) {
        // cantools refuses a multiplexer value that selects nothing; this decoder returns
        // the signals that are present: none of those the multiplexer value would select.
        const auto data = from_hex(e.at("data").get<std::string>());
        const auto decoded = decode(m, data);
        std::set<std::string> unselecting;  // multiplexers in the frame whose value selects no signal
        for (const DecodedSignal& d : decoded) {
          const Signal& mux = m.signals[d.index];
          if (!mux.is_multiplexer) continue;
          bool selects = false;
          for (const Signal& s : m.signals)
            if (s.multiplexer == mux.name)
              for (const MultiplexRange& r : s.multiplexer_values) selects |= r.contains(d.raw.as_unsigned());
          if (!selects) unselecting.insert(mux.name);
        }
        EXPECT_FALSE(unselecting.empty()) << where << ": " << e.at("error");
        for (const DecodedSignal& d : decoded)
          EXPECT_FALSE(unselecting.count(m.signals[d.index].multiplexer)) << where << ": " << m.signals[d.index].name;
        continue;
      }
      check_decode(m, e, where);
    }
  }
  EXPECT_EQ(vectors_.at("counts").at("decode").get<std::size_t>(), checked);
}

INSTANTIATE_TEST_SUITE_P(CantoolsFiles, DbcVectors, ::testing::ValuesIn(vector_files()),
                         [](const ::testing::TestParamInfo<std::string>& param) { return param.param; });

TEST(DbcVectorFiles, AllTenFilesArePresent) {
  // Guards against a silently empty parameter list (a moved folder would pass vacuously).
  EXPECT_EQ(vector_files().size(), 10u) << "in " << shared_dbc;
}

}  // namespace
}  // namespace vecusim::dbc
