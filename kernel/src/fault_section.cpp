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
  for (const FaultRecord& r : records_) {
    const bool fired = r.count() > 0;
    faults[r.name()] = {{"kind", r.kind()},
                        {"target", r.target()},
                        {"fired", r.count()},
                        {"first_s", fired ? nlohmann::json(to_seconds(r.first())) : nlohmann::json(nullptr)},
                        {"last_s", fired ? nlohmann::json(to_seconds(r.last())) : nlohmann::json(nullptr)}};
  }
  summary["faults"] = std::move(faults);
}

std::string FaultReport::summary_text() const {
  if (records_.empty()) return {};
  std::string out = fmt::format("faults: {}\n", records_.size());
  out += fmt::format("  {:<20} {:<16} {:>9} {:>12} {:>12}  {}\n", "name", "kind", "fired", "first", "last", "target");
  for (const FaultRecord& r : records_) {
    const bool fired = r.count() > 0;
    out += fmt::format("  {:<20} {:<16} {:>9} {:>12} {:>12}  {}\n", r.name(), r.kind(), r.count(),
                       fired ? format(r.first()) : "-", fired ? format(r.last()) : "-", r.target());
  }
  return out;
}

// ---- FaultSection -----------------------------------------------------------------------

void FaultSection::add_kind(std::string kind, std::string description, FaultBuilder builder) {
  kinds_.insert_or_assign(std::move(kind), Kind{std::move(description), std::move(builder)});
}

void FaultSection::begin(BuildContext& /*ctx*/) {
  report_ = nullptr;
  names_.clear();
  connected_.clear();
}

void FaultSection::when_connected(std::function<void(BuildContext& ctx)> step) {
  connected_.push_back(std::move(step));
}

namespace {

template <class Kinds>
std::string unknown_kind(std::string_view kind, const Kinds& kinds) {
  std::vector<std::pair<std::string, std::string>> described;
  for (const auto& [name, k] : kinds) described.emplace_back(name, k.description);
  return unknown_kind_of("fault", kind, described);
}

}  // namespace

void FaultSection::build(const ConfigTable& entry, BuildContext& ctx) {
  const std::string name = entry.get<std::string>("name");
  entry.require(!name.empty(), "name", "must not be empty");
  if (const auto first = names_.find(name); first != names_.end())
    entry.fail("name", fmt::format("is '{}', which names the fault at {} already", name, to_string(first->second)));
  names_.emplace(name, entry.source("name"));

  const std::string kind_name = entry.get<std::string>("kind");
  const auto kind = kinds_.find(kind_name);
  if (kind == kinds_.end()) entry.fail("kind", unknown_kind(kind_name, kinds_));

  const FaultWindow window = read_window(entry);

  if (report_ == nullptr) {
    if (ctx.system.find("faults") != nullptr)
      entry.fail("a component is named 'faults', which is the name of the run's fault report");
    report_ = &ctx.system.emplace<FaultReport>();
  }
  FaultRecord& record = report_->add(name, kind_name, {});
  kind->second.builder(FaultEntry{entry, name, kind_name, window, fmt::format("fault/{}", name), record}, ctx);
  entry.finish();
}

void FaultSection::connect(BuildContext& ctx) {
  ErrorList errors;
  for (const auto& step : connected_) errors.attempt([&] { step(ctx); });
  connected_.clear();
  errors.throw_if_any();
}

}  // namespace vecusim
