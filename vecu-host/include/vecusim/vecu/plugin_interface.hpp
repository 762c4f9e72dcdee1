// What a plug-in instance declared during create: its parameters, ports, tasks, runnables
// and alarms, as the host checked and numbered them (in declaration order). The scenario's
// [[vecu]] keys are checked against this: a parameter, port, task or runnable the scenario
// names must exist.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vecusim/signal.hpp"
#include "vecusim/time.hpp"

namespace vecusim::vecu {

struct PluginInterface {
  struct Param {
    std::string name;
    std::string description;
    SignalType type;
    std::uint64_t default_bits;
    bool operator==(const Param&) const = default;
  };
  struct Port {
    std::string name;
    std::string unit;
    SignalType type;
    PortDirection direction;
    std::uint64_t initial;
    bool operator==(const Port&) const = default;
  };
  struct Task {
    std::string name;
    Duration period{0};
    Duration offset{0};
    std::int32_t priority = 0;
    std::vector<std::uint32_t> runnables;  // in declaration order
    bool operator==(const Task&) const = default;
  };
  struct Runnable {
    std::string name;
    std::uint32_t task;
    bool operator==(const Runnable&) const = default;
  };
  struct Alarm {
    std::string name;
    std::uint32_t task;
    bool operator==(const Alarm&) const = default;
  };

  std::vector<Param> params;
  std::vector<Port> ports;
  std::vector<Task> tasks;
  std::vector<Runnable> runnables;
  std::vector<Alarm> alarms;

  /// The same declaration (a plug-in re-created by a vecu-reset fault must declare what it
  /// declared the first time).
  bool operator==(const PluginInterface&) const = default;

  std::optional<std::uint32_t> find_param(std::string_view name) const { return find(params, name); }
  std::optional<std::uint32_t> find_port(std::string_view name) const { return find(ports, name); }
  std::optional<std::uint32_t> find_task(std::string_view name) const { return find(tasks, name); }
  std::optional<std::uint32_t> find_runnable(std::string_view name) const { return find(runnables, name); }

  template <class T>
  static std::vector<std::string> names(const std::vector<T>& items) {
    std::vector<std::string> out;
    for (const T& item : items) out.push_back(item.name);
    return out;
  }

 private:
  template <class T>
  static std::optional<std::uint32_t> find(const std::vector<T>& items, std::string_view name) {
    for (std::size_t i = 0; i < items.size(); ++i)
      if (items[i].name == name) return static_cast<std::uint32_t>(i);
    return std::nullopt;
  }
};

}  // namespace vecusim::vecu
