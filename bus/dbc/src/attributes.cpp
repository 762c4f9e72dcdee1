#include "vecusim/dbc/attributes.hpp"

#include <fmt/format.h>

namespace vecusim::dbc {

std::string_view to_string(AttributeType type) noexcept {
  switch (type) {
    case AttributeType::integer: return "INT";
    case AttributeType::hex: return "HEX";
    case AttributeType::floating: return "FLOAT";
    case AttributeType::string: return "STRING";
    case AttributeType::enumeration: return "ENUM";
  }
  return "?";
}

std::string_view to_string(AttributeScope scope) noexcept {
  switch (scope) {
    case AttributeScope::network: return "";
    case AttributeScope::node: return "BU_";
    case AttributeScope::message: return "BO_";
    case AttributeScope::signal: return "SG_";
    case AttributeScope::environment_variable: return "EV_";
    case AttributeScope::node_message: return "BU_BO_REL_";
    case AttributeScope::node_signal: return "BU_SG_REL_";
    case AttributeScope::node_environment_variable: return "BU_EV_REL_";
  }
  return "?";
}

std::optional<double> as_number(const AttributeValue& value) noexcept {
  if (const auto* i = std::get_if<std::int64_t>(&value)) return static_cast<double>(*i);
  if (const auto* d = std::get_if<double>(&value)) return *d;
  return std::nullopt;
}

std::string to_string(const AttributeValue& value) {
  if (const auto* i = std::get_if<std::int64_t>(&value)) return fmt::format("{}", *i);
  if (const auto* d = std::get_if<double>(&value)) return fmt::format("{}", *d);
  return std::get<std::string>(value);
}

std::optional<std::string> AttributeDefinition::enum_label(const AttributeValue& value) const {
  if (type != AttributeType::enumeration) return std::nullopt;
  if (const auto* i = std::get_if<std::int64_t>(&value)) {
    if (*i >= 0 && static_cast<std::size_t>(*i) < enum_values.size()) return enum_values[static_cast<std::size_t>(*i)];
    return std::nullopt;
  }
  if (const auto* s = std::get_if<std::string>(&value)) return *s;
  return std::nullopt;
}

std::string AttributeDefinition::format(const AttributeValue& value) const {
  if (auto label = enum_label(value)) return *label;
  return to_string(value);
}

const AttributeValue* Attributes::find(std::string_view name) const noexcept {
  for (const Attribute& a : items_)
    if (a.name == name) return &a.value;
  return nullptr;
}

void Attributes::set(std::string name, AttributeValue value) {
  for (Attribute& a : items_)
    if (a.name == name) {
      a.value = std::move(value);
      return;
    }
  items_.push_back({std::move(name), std::move(value)});
}

}  // namespace vecusim::dbc
