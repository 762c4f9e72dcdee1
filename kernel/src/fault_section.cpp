#include "vecusim/fault_section.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "vecusim/error.hpp"

namespace vecusim {

// ---- FaultReport ------------------------------------------------------------------------

FaultRecord& FaultReport::add(std::string name, std::string kind, std::string target) {
  return records_.emplace_back(std::move(name), std::move(kind), std::move(target));
}

void FaultReport::report(nlohmann::json& summary) const {
  nlohmann::json faults = nlohmann::json::object();
  for (const FaultRecord& r : records_) faults[r.name()] = to_json(r, "fired");
  summary["faults"] = std::move(faults);
}

std::string FaultReport::summary_text() const { return activity_table("faults", "fired", records_); }

// ---- FaultSection -----------------------------------------------------------------------

void FaultSection::begin(BuildContext& ctx) {
  KindSection::begin(ctx);
  report_ = nullptr;
}

void FaultSection::build(const ConfigTable& entry, BuildContext& ctx) {
  const std::string name = read_name(entry);
  std::string kind;
  const FaultBuilder& builder = read_kind(entry, kind);
  const FaultWindow window = read_window(entry);

  FaultRecord& record = report_of(report_, entry, ctx).add(name, kind, {});
  builder(FaultEntry{entry, name, kind, window, fmt::format("fault/{}", name), record}, ctx);
  entry.finish();
}

}  // namespace vecusim
