// The application class a vECU author writes. Everything the application has is a member:
// its ports, parameters, tasks, runnables, alarms and random streams are declared as data
// members that take `this`, so that every instance of a plug-in keeps its own state and the
// plug-in needs no global or static variable:
//
//   using namespace std::chrono_literals;
//   class HelloVecu final : public vecu::Application {
//    public:
//     using Application::Application;
//    private:
//     void step() { y.write(gain.value() * u.read()); }
//     vecu::Parameter<double> gain{this, "gain", 2.0, "y = gain * u"};
//     vecu::Receiver<double> u{this, "u"};
//     vecu::Sender<double> y{this, "y"};
//     vecu::Task cyclic{this, "Cyclic10ms", {.period = 10ms, .priority = 1}};
//     vecu::Runnable run_step{this, cyclic, "step", &HelloVecu::step};
//   };
//   VECU_PLUGIN(HelloVecu, "hello_vecu", "1.0.0")
//
// Members are declared in the order they are written, so a task comes before its runnables.
// What the application does not say: how its ports are wired (directly to plant signals in
// category 1, through Com and a CAN bus in category 2, or to ADC/DIO/PWM channels), which
// lives in the scenario.
//
// Lifecycle: the constructor runs during the host's create (declarations only; ports and
// parameters have no values yet); on_init() runs once the parameters have their values and
// the ports are bound, before the first task; runnables run when their task starts;
// on_shutdown() runs once after the run. An exception from any of these ends the run with
// its message.
#pragma once

#include <cstdint>
#include <string_view>

#include "vecu/abi.h"
#include "vecu/time.hpp"

namespace vecu {

namespace detail {
class Instance;
}

enum class LogLevel : std::uint32_t {
  debug = VECU_LOG_DEBUG,
  info = VECU_LOG_INFO,
  warning = VECU_LOG_WARNING,
  error = VECU_LOG_ERROR
};

/// What the SDK hands an application's constructor: the link to its own instance.
class Context {
 public:
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

 private:
  friend class detail::Instance;
  friend class Application;
  explicit Context(detail::Instance& instance) noexcept : instance_(&instance) {}
  detail::Instance* instance_;
};

/// A CAN controller's error state (ISO 11898-1 fault confinement) and its counters.
enum class CanState : std::uint32_t { error_active = 0, error_passive = 1, bus_off = 2 };
struct CanControllerState {
  CanState state = CanState::error_active;
  std::uint32_t transmit_errors = 0;  ///< TEC
  std::uint32_t receive_errors = 0;   ///< REC
};

class Application {
 public:
  explicit Application(Context& context) noexcept : instance_(context.instance_) {}
  virtual ~Application() = default;
  Application(const Application&) = delete;
  Application& operator=(const Application&) = delete;

  /// After parameters and ports are set up, before the first task (alarms may be set here).
  virtual void on_init() {}
  /// Once after the run.
  virtual void on_shutdown() {}

  /// Com notifications (category 2), by the PDU's name in the scenario: a frame of an rx
  /// PDU was received; a frame of a tx PDU was sent; an rx PDU's deadline passed without a frame.
  virtual void on_rx_indication(std::string_view /*pdu*/) {}
  virtual void on_tx_confirmation(std::string_view /*pdu*/) {}
  virtual void on_rx_timeout(std::string_view /*pdu*/) {}
  /// CanIf: controller `controller` (the vECU's [[vecu.can]] entries, in order) changed its
  /// error state (error-passive, bus-off, error-active again); while it is bus-off its frames
  /// wait, and Com's deadline monitoring on the receivers' side sees them missing.
  virtual void on_can_state(std::uint32_t /*controller*/, const CanControllerState& /*state*/) {}

  /// The SDK's bookkeeping for this application; members use it to declare themselves.
  detail::Instance& instance() const noexcept { return *instance_; }

 protected:
  /// Simulated time since the start of the run.
  Duration now() const;
  /// A log line: observable (it goes into the run's trace hash) and shown in summary.json.
  void log(LogLevel level, std::string_view message) const;
  /// The controller's error state and counters now. Throws vecu::Error for a controller
  /// that does not exist or a host that does not report them.
  CanControllerState can_state(std::uint32_t controller) const;
  /// After bus-off with `recovery = "on-request"`: start the recovery (128 x 11 recessive
  /// bits from now). No effect in any other state.
  void request_can_recovery(std::uint32_t controller);

 private:
  detail::Instance* instance_;
};

}  // namespace vecu
