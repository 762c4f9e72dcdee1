#include "vecu_lookup.hpp"

#include <fmt/format.h>

#include "vecusim/system.hpp"

namespace vecusim::vecu::detail {

VecuComponent* find_vecu(const ConfigTable& t, BuildContext& ctx) {
  const std::string name = t.get<std::string>("vecu");
  if (auto* vecu = dynamic_cast<VecuComponent*>(ctx.system.find(name))) return vecu;
  if (ctx.names_left_out(name)) return nullptr;
  std::vector<std::string> vecus;
  for (const auto& component : ctx.system.components())
    if (dynamic_cast<VecuComponent*>(component.get()) != nullptr) vecus.push_back(component->name());
  std::string hint;
  if (auto near = closest_match(name, vecus)) hint = fmt::format("; did you mean '{}'?", *near);
  t.fail("vecu", fmt::format("is '{}', which is not a [[vecu]] of the scenario{}", name, hint));
}

std::uint32_t find_task(const ConfigTable& t, std::string_view key, const VecuComponent& vecu) {
  const std::string task = t.get<std::string>(key);
  const PluginInterface& declared = vecu.interface();
  if (const auto index = declared.find_task(task)) return *index;
  std::string hint;
  if (auto near = closest_match(task, PluginInterface::names(declared.tasks)))
    hint = fmt::format("; did you mean '{}'?", *near);
  t.fail(key, fmt::format("is '{}', which is not a task of vECU '{}'{}", task, vecu.name(), hint));
}

}  // namespace vecusim::vecu::detail
