#include "vecusim/kind_section.hpp"

namespace vecusim {

std::optional<Expression> compile_unless_left_out(const ConfigTable& entry, std::string_view key, BuildContext& ctx) {
  if (ctx.left_out.empty()) return compile_at(entry, key, ctx.system.signals());
  return compile_at(entry, key, ctx.system.signals(), [&](std::string_view name) { return ctx.names_left_out(name); });
}

}  // namespace vecusim
