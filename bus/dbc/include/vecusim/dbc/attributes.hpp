// DBC attributes: definitions (BA_DEF_, with their defaults from BA_DEF_DEF_) and the
// values set on the network, a node, a message, a signal or an environment variable (BA_).
// Relation attributes (BA_DEF_REL_, BA_DEF_DEF_REL_, BA_REL_) belong to a pair, a node and
// a message, signal or environment variable: a signal's timeout at one receiver.
//
//   BA_DEF_ BO_ "GenMsgCycleTime" INT 0 65535;      definition: object kind, type, range
//   BA_DEF_DEF_ "GenMsgCycleTime" 100;              default for objects without a value
//   BA_ "GenMsgCycleTime" BO_ 1024 20;              value for message 1024
//
// Values are kept as written: INT and HEX as integers, FLOAT as double, STRING as text and
// ENUM as the index into the definition's list (BA_ writes the index; a BA_DEF_DEF_ label
// is turned into its index). Database offers look-ups that apply the default, and typed
// accessors for the attributes the simulation uses (Message::cycle_time(), ...).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace vecusim::dbc {

/// A position in a DBC file, 1-based; 0 when unknown (a database built in code).
struct SourceLocation {
  std::uint32_t line = 0;
  std::uint32_t column = 0;
};

enum class AttributeType : std::uint8_t { integer, hex, floating, string, enumeration };
enum class AttributeScope : std::uint8_t {
  network,
  node,
  message,
  signal,
  environment_variable,
  node_message,               ///< BA_DEF_REL_ BU_BO_REL_: a node and a message it sends or receives
  node_signal,                ///< BA_DEF_REL_ BU_SG_REL_: a node and a signal it receives
  node_environment_variable,  ///< BA_DEF_REL_ BU_EV_REL_: a node and an environment variable
};

std::string_view to_string(AttributeType type) noexcept;  // "INT", "HEX", "FLOAT", "STRING", "ENUM"
/// "", "BU_", "BO_", "SG_", "EV_", "BU_BO_REL_", "BU_SG_REL_", "BU_EV_REL_"
std::string_view to_string(AttributeScope scope) noexcept;
/// The scopes of BA_DEF_REL_.
constexpr bool is_relation(AttributeScope scope) noexcept {
  return scope == AttributeScope::node_message || scope == AttributeScope::node_signal ||
         scope == AttributeScope::node_environment_variable;
}

/// INT, HEX and ENUM values are integers, FLOAT a double, STRING text.
using AttributeValue = std::variant<std::int64_t, double, std::string>;

/// The value as a number (integers converted), or nothing for text.
std::optional<double> as_number(const AttributeValue& value) noexcept;
std::string to_string(const AttributeValue& value);

struct AttributeDefinition {
  std::string name;
  AttributeScope scope = AttributeScope::network;
  AttributeType type = AttributeType::integer;
  /// Range of INT, HEX (integers) and FLOAT (doubles); empty for STRING and ENUM. INT and
  /// HEX bounds beyond 64 bits (CANdb++ writes "INT -9.22337203685478E+018
  /// 1.84467440737096E+019" for "any value") are kept as the nearest 64-bit integer.
  std::optional<AttributeValue> minimum;
  std::optional<AttributeValue> maximum;
  std::vector<std::string> enum_values;  ///< ENUM labels, in index order
  /// From BA_DEF_DEF_ (BA_DEF_DEF_REL_ for the relation scopes); an ENUM default that is
  /// not one of the labels stays text.
  std::optional<AttributeValue> default_value;
  SourceLocation location;

  /// The label of an ENUM value (an index in range, or a default kept as text).
  std::optional<std::string> enum_label(const AttributeValue& value) const;
  /// The value as text: ENUM values as their label, others as to_string().
  std::string format(const AttributeValue& value) const;
};

struct Attribute {
  std::string name;
  AttributeValue value;
};

/// The attributes set on one object, in file order (a later BA_ replaces an earlier one).
class Attributes {
 public:
  const AttributeValue* find(std::string_view name) const noexcept;
  void set(std::string name, AttributeValue value);
  const std::vector<Attribute>& all() const noexcept { return items_; }
  bool empty() const noexcept { return items_.empty(); }

 private:
  std::vector<Attribute> items_;
};

}  // namespace vecusim::dbc
