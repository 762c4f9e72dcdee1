// What the vECU host's scenario kinds ([[fault]], [[check]]) name, found in the system
// being built, with the located error that suggests the closest name.
#pragma once

#include <cstdint>
#include <string_view>

#include "vecusim/config.hpp"
#include "vecusim/scenario.hpp"
#include "vecusim/vecu/vecu_component.hpp"

namespace vecusim::vecu::detail {

/// The vECU named by `t`'s key "vecu"; null when its entry was left out (not loaded, or
/// failed with an error of its own), since what it names cannot be checked then.
VecuComponent* find_vecu(const ConfigTable& t, BuildContext& ctx);
/// The declared task named by `t`'s key `key`.
std::uint32_t find_task(const ConfigTable& t, std::string_view key, const VecuComponent& vecu);

}  // namespace vecusim::vecu::detail
