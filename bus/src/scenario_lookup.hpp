// What the bus's scenario kinds ([[fault]], [[check]], [[stimulus]]) name, found in the
// system being built, with the located error that suggests the closest name.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vecusim/bus/can_bus_component.hpp"
#include "vecusim/config.hpp"
#include "vecusim/scenario.hpp"

namespace vecusim::bus::detail {

/// The CAN bus named by `t`'s key "bus".
CanBusComponent& find_bus(const ConfigTable& t, BuildContext& ctx);
/// The names of the bus's devices, in the order of their node indices.
std::vector<std::string> device_names(CanBusComponent& bus);
/// The device named by `t`'s key `key`.
NodeIndex find_node(const ConfigTable& t, std::string_view key, CanBusComponent& bus);
/// "0x120", "0x18DAF110".
std::string id_text(CanId id);
/// The keys `id` (when present) and `extended` (default false), checked to fit 11 or 29 bits.
std::optional<CanId> read_id(const ConfigTable& t);

/// The hex bytes of `t`'s key `key` ("02 01 0D", "02010D", "02:01:0d"), whole bytes only.
std::vector<std::uint8_t> read_hex_bytes(const ConfigTable& t, std::string_view key);

}  // namespace vecusim::bus::detail
