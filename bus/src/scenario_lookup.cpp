#include "scenario_lookup.hpp"

#include <fmt/format.h>

#include "vecusim/system.hpp"

namespace vecusim::bus::detail {

CanBusComponent& find_bus(const ConfigTable& t, BuildContext& ctx) {
  const std::string name = t.get<std::string>("bus");
  if (auto* bus = dynamic_cast<CanBusComponent*>(ctx.system.find(name))) return *bus;
  std::vector<std::string> buses;
  for (const auto& c : ctx.system.components())
    if (dynamic_cast<const CanBusComponent*>(c.get()) != nullptr) buses.push_back(c->name());
  std::string message = fmt::format("'{}' is not a CAN bus of the scenario", name);
  if (auto close = closest_match(name, buses)) message += fmt::format("; did you mean '{}'?", *close);
  t.fail("bus", message);
}

std::vector<std::string> device_names(CanBusComponent& bus) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < bus.bus().device_count(); ++i)
    names.push_back(bus.bus().device(NodeIndex{static_cast<std::uint32_t>(i)}).name());
  return names;
}

NodeIndex find_node(const ConfigTable& t, std::string_view key, CanBusComponent& bus) {
  const std::string name = t.get<std::string>(key);
  if (NetworkInterface* d = bus.bus().find_device(name)) return d->index();
  std::string message = fmt::format("'{}' is no node of bus '{}'", name, bus.name());
  if (auto close = closest_match(name, device_names(bus))) message += fmt::format("; did you mean '{}'?", *close);
  t.fail(key, message);
}

std::string id_text(CanId id) {
  return id.extended ? fmt::format("0x{:08X}", id.value) : fmt::format("0x{:03X}", id.value);
}

std::optional<CanId> read_id(const ConfigTable& t) {
  const auto id = t.get_optional<std::int64_t>("id");
  const bool extended = t.get_or<bool>("extended", false);
  if (!id) return std::nullopt;
  if (*id < 0 || *id > (extended ? CanId::max_extended : CanId::max_standard))
    t.fail("id", fmt::format("0x{:X} does not fit {} bits", *id, extended ? 29 : 11));
  return CanId{static_cast<std::uint32_t>(*id), extended};
}

std::vector<std::uint8_t> read_hex_bytes(const ConfigTable& t, std::string_view key) {
  const std::string text = t.get<std::string>(key);
  std::vector<std::uint8_t> bytes;
  int nibbles = 0;
  unsigned value = 0;
  for (char c : text) {
    if (c == ' ' || c == '_' || c == ':') continue;
    int v;
    if (c >= '0' && c <= '9')
      v = c - '0';
    else if (c >= 'a' && c <= 'f')
      v = c - 'a' + 10;
    else if (c >= 'A' && c <= 'F')
      v = c - 'A' + 10;
    else
      t.fail(key, fmt::format("is not hexadecimal bytes: '{}' is not a hex digit", c));
    value = value * 16 + static_cast<unsigned>(v);
    if (++nibbles % 2 == 0) {
      bytes.push_back(static_cast<std::uint8_t>(value));
      value = 0;
    }
  }
  if (nibbles % 2 != 0) t.fail(key, "has an odd number of hex digits");
  return bytes;
}

}  // namespace vecusim::bus::detail
