// What the sections whose kinds the modules register have in common ([[fault]],
// [[stimulus]], [[check]]): the kinds with their builders and descriptions, each entry's
// `name` unique in the scenario, `kind` with the closest kind suggested, and the steps that
// wait until every section has declared its ports and connected them.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "vecusim/config.hpp"
#include "vecusim/expression.hpp"
#include "vecusim/scenario.hpp"
#include "vecusim/system.hpp"

namespace vecusim {

/// `Builder` is what a kind gets an entry with (FaultBuilder, CheckBuilder, ...). The
/// section's key() names the entries in messages ("the fault at ...", "not a check kind").
template <class Builder>
class KindSection : public SectionBuilder {
 public:
  /// The kind `kind`, with a line for the error that lists the kinds.
  void add_kind(std::string kind, std::string description, Builder builder) {
    kinds_.insert_or_assign(std::move(kind), Kind{std::move(description), std::move(builder)});
  }

  void begin(BuildContext& /*ctx*/) override {
    names_.clear();
    connected_.clear();
  }
  /// Runs the steps given to when_connected(), in the order they were given.
  void connect(BuildContext& ctx) override {
    ErrorList errors;
    for (const auto& step : connected_) errors.attempt([&] { step(ctx); });
    connected_.clear();
    errors.throw_if_any();
  }

  /// For a builder whose target exists only once the ports are declared and connected (a
  /// signal): `step` runs in connect(), after every other section's. An error it throws is
  /// reported with the others.
  void when_connected(std::function<void(BuildContext& ctx)> step) { connected_.push_back(std::move(step)); }

 protected:
  /// The entry's `name`: not empty, and not the name of an entry before it.
  std::string read_name(const ConfigTable& entry) {
    std::string name = entry.get<std::string>("name");
    entry.require(!name.empty(), "name", "must not be empty");
    if (const auto first = names_.find(name); first != names_.end())
      entry.fail("name",
                 fmt::format("is '{}', which names the {} at {} already", name, this->key(), to_string(first->second)));
    names_.emplace(name, entry.source("name"));
    return name;
  }
  /// The builder of the entry's `kind`, which is stored in `kind`.
  const Builder& read_kind(const ConfigTable& entry, std::string& kind) const {
    kind = entry.get<std::string>("kind");
    const auto found = kinds_.find(kind);
    if (found == kinds_.end()) {
      std::vector<std::pair<std::string, std::string>> described;
      for (const auto& [name, k] : kinds_) described.emplace_back(name, k.description);
      entry.fail("kind", unknown_kind_of(this->key(), kind, described));
    }
    return found->second.builder;
  }
  /// The component that reports this build's entries (FaultReport, ...), made at the first
  /// entry: `report` is null until then. Its name is the section's; a component of the
  /// scenario with that name is an error.
  template <class Report>
  Report& report_of(Report*& report, const ConfigTable& entry, BuildContext& ctx) const {
    if (report == nullptr) {
      Report made;
      if (ctx.system.find(made.name()) != nullptr)
        entry.fail(fmt::format("a component is named '{}', which is the name of the run's {} report", made.name(),
                               this->key()));
      report = &ctx.system.emplace<Report>();
    }
    return *report;
  }

 private:
  struct Kind {
    std::string description;
    Builder builder;
  };
  std::map<std::string, Kind, std::less<>> kinds_;
  std::map<std::string, toml::source_region, std::less<>> names_;  // where each entry of this build is named
  std::vector<std::function<void(BuildContext&)>> connected_;
};

/// The expression of `entry`'s key `key`, compiled against the system's signals (a located
/// error when it cannot be); nullopt when it names a signal of a component the build left
/// out (`vecusim check --no-load`: a vECU's ports are known only to its code).
std::optional<Expression> compile_unless_left_out(const ConfigTable& entry, std::string_view key, BuildContext& ctx);

}  // namespace vecusim
