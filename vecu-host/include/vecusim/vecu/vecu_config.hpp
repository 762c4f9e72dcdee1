// A [[vecu]] entry of a scenario as plain data, resolved against what the plug-in declared
// (indices instead of names). read_vecu_config() (scenario_section.hpp) fills it; every key
// is documented in vecu-sdk/README.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "vecusim/time.hpp"

namespace vecusim::vecu {

/// How long a runnable takes on the simulated CPU, per activation.
struct ExecutionTime {
  enum class Kind : std::uint8_t { none, fixed, uniform, normal };
  Kind kind = Kind::none;
  Duration value{0};   ///< fixed
  Duration min{0};     ///< uniform, normal (clamp)
  Duration max{0};     ///< uniform, normal (clamp)
  Duration mean{0};    ///< normal
  Duration stddev{0};  ///< normal
};

struct TaskSettings {
  Duration period{0};
  Duration offset{0};
  std::int32_t priority = 0;
  /// The wall-clock time one call into the task's code may take; 0 = no limit.
  Duration max_wall_time{0};
};

/// How a port is wired: a kernel signal "<vecu>.<port>" (category 1, and category 2 unless
/// said otherwise), a hardware channel on that signal, or a Com signal.
struct PortWiring {
  enum class Kind : std::uint8_t { signal, adc, dio, pwm, com };
  Kind kind = Kind::signal;
  std::uint32_t bits = 0;  ///< adc, pwm: resolution, 0 = none
  double min = 0.0;
  double max = 1.0;
};

struct CanControllerSettings {
  enum class Layer : std::uint8_t { protocol, driver };
  enum class Selector : std::uint8_t { any, id, highest, lowest };
  std::string bus;
  Layer layer = Layer::protocol;
  Selector selector = Selector::any;  ///< driver layer
  std::uint32_t selector_id = 0;
  bool selector_extended = false;
  bool fifo = false;  ///< queue order: FIFO instead of priority
  std::uint32_t queue_size = 32;
  bool single_shot = false;          ///< no automatic retransmission (bus/README.md, "Error handling")
  bool recovery_on_request = false;  ///< bus-off recovery only when the plug-in asks for it
};

struct ComSignalSettings {
  std::uint32_t port = 0;
  bool full_resolution = false;  ///< the double's 64 bits, no factor
  bool exact = false;            ///< scaled on the wire, the exact value beside the frame (exact_values)
  std::uint32_t start_bit = 0;
  std::uint32_t length = 1;
  bool motorola = false;
  bool is_signed = false;
  double factor = 1.0;
  double offset = 0.0;
  std::optional<std::uint64_t> substitute;  ///< rx: value bits on a deadline timeout
};

struct PduSettings {
  enum class Mode : std::uint8_t { periodic, on_change, mixed };
  std::string name;
  std::uint32_t controller = 0;
  std::uint32_t id = 0;
  bool extended = false;
  bool fd = false;
  bool brs = false;
  bool tx = true;
  std::uint32_t length = 8;
  Mode mode = Mode::periodic;
  Duration period{0};
  Duration offset{0};
  Duration timeout{0};  ///< rx deadline monitoring, 0 = none
  std::vector<ComSignalSettings> signals;
};

struct VecuConfig {
  std::string name;
  std::filesystem::path plugin;
  int category = 1;
  std::vector<std::uint64_t> params;       ///< per declared parameter, its value bits
  std::vector<TaskSettings> tasks;         ///< per declared task
  std::vector<ExecutionTime> runnables;    ///< per declared runnable
  std::vector<PortWiring> ports;           ///< per declared port
  std::vector<CanControllerSettings> can;  ///< category 2
  std::vector<PduSettings> pdus;           ///< category 2

  bool has_execution_times() const {
    for (const ExecutionTime& e : runnables)
      if (e.kind != ExecutionTime::Kind::none) return true;
    return false;
  }
};

}  // namespace vecusim::vecu
