#include "vecusim/signal.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "vecusim/config.hpp"
#include "vecusim/error.hpp"

namespace vecusim {

std::string_view to_string(SignalType type) noexcept {
  switch (type) {
    case SignalType::real: return "real";
    case SignalType::integer: return "integer";
    case SignalType::boolean: return "boolean";
  }
  return "?";
}

SignalId SignalStore::add(std::string name, SignalType type, PortDirection direction, std::uint64_t initial,
                          std::string unit) {
  const auto index = static_cast<std::uint32_t>(ports_.size());
  if (index >= filtered_bit) throw Error(errc::bad_scenario, fmt::format("too many ports: '{}'", name));
  if (!index_.emplace(name, index).second)
    throw Error(errc::bad_scenario, fmt::format("port '{}' is declared twice", name));
  ports_.push_back(PortInfo{std::move(name), type, direction, std::move(unit), initial});
  values_.push_back(initial);
  source_.push_back(UINT32_MAX);
  fanout_state_ = FanoutState::stale;
  return SignalId{index};
}

std::optional<SignalId> SignalStore::find(std::string_view name) const {
  const auto it = index_.find(name);
  if (it == index_.end() || it->second == UINT32_MAX) return std::nullopt;
  return SignalId{it->second};
}

void SignalStore::add_unconnectable(std::string name, std::string reason) {
  if (!index_.emplace(name, UINT32_MAX).second)
    throw Error(errc::bad_scenario, fmt::format("port '{}' is declared twice", name));
  unconnectable_.emplace_back(std::move(name), std::move(reason));
}

std::string SignalStore::why_not_a_signal(std::string_view name) const {
  for (const auto& [n, reason] : unconnectable_)
    if (n == name) return fmt::format("'{}' cannot be connected: {}", name, reason);
  std::vector<std::string> names;
  names.reserve(ports_.size());
  for (const PortInfo& p : ports_) names.push_back(p.name);
  std::string message = fmt::format("no signal '{}'", name);
  if (auto near = closest_match(name, names)) message += fmt::format("; did you mean '{}'?", *near);
  return message;
}

std::optional<std::string> SignalStore::connect(SignalId from, SignalId to) {
  const PortInfo& a = ports_.at(from.index);
  const PortInfo& b = ports_.at(to.index);
  if (a.direction != PortDirection::output) return fmt::format("'{}' is an input, not an output", a.name);
  if (b.direction != PortDirection::input) return fmt::format("'{}' is an output, not an input", b.name);
  if (a.type != b.type)
    return fmt::format("'{}' is {} but '{}' is {}", a.name, to_string(a.type), b.name, to_string(b.type));
  if (source_[to.index] != UINT32_MAX)
    return fmt::format("'{}' is already fed by '{}'", b.name, ports_[source_[to.index]].name);
  source_[to.index] = from.index;
  connections_.push_back({from, to});
  // The input shows its source's current value from the start, not its own initial value.
  values_[to.index] = values_[from.index];
  fanout_state_ = FanoutState::stale;
  return std::nullopt;
}

std::optional<SignalId> SignalStore::source_of(SignalId input) const {
  const std::uint32_t s = source_.at(input.index);
  if (s == UINT32_MAX) return std::nullopt;
  return SignalId{s};
}

void SignalStore::add_filter(SignalId input, std::unique_ptr<ConnectionFilter> filter) {
  const std::uint32_t from = source_.at(input.index);
  if (from == UINT32_MAX)
    throw Error(errc::bad_scenario, fmt::format("'{}' has no source to filter", ports_[input.index].name));
  auto same = std::find_if(filtered_.begin(), filtered_.end(), [&](const Filtered& f) { return f.to == input.index; });
  if (same == filtered_.end()) same = filtered_.insert(filtered_.end(), Filtered{from, input.index, {}});
  same->chain.push_back(std::move(filter));
  fanout_state_ = FanoutState::stale;
}

void SignalStore::deliver(const Filtered& f) noexcept {
  std::uint64_t bits = values_[f.from];
  for (const auto& filter : f.chain) bits = filter->deliver(bits);
  values_[f.to] = bits;
}

void SignalStore::propagate_filtered(std::uint32_t from) noexcept {
  if (fanout_state_ == FanoutState::stale) rebuild_fanout();
  for (std::uint32_t i = fanout_begin_[from]; i < fanout_begin_[from + 1]; ++i) {
    const std::uint32_t to = fanout_[i];
    if (to & filtered_bit)
      deliver(filtered_[to & ~filtered_bit]);
    else
      values_[to] = values_[from];
  }
}

void SignalStore::deliver_filtered() noexcept {
  for (const Filtered& f : filtered_) deliver(f);
}

void SignalStore::rebuild_fanout() {
  fanout_begin_.assign(ports_.size() + 1, 0);
  for (const Connection& c : connections_) ++fanout_begin_[c.from.index + 1];
  for (std::size_t i = 1; i < fanout_begin_.size(); ++i) fanout_begin_[i] += fanout_begin_[i - 1];
  fanout_.assign(connections_.size(), 0);
  std::vector<std::uint32_t> fill(fanout_begin_.begin(), fanout_begin_.end() - 1);
  for (const Connection& c : connections_) fanout_[fill[c.from.index]++] = c.to.index;
  for (std::uint32_t k = 0; k < filtered_.size(); ++k) {
    const Filtered& f = filtered_[k];
    const auto begin = fanout_.begin() + fanout_begin_[f.from], end = fanout_.begin() + fanout_begin_[f.from + 1];
    *std::find(begin, end, f.to) = k | filtered_bit;
  }
  fanout_state_ = filtered_.empty() ? FanoutState::plain : FanoutState::filtered;
}

}  // namespace vecusim
