// Test plug-in: a category-2 vECU that sends a counter on its CAN controller 0 and follows
// the controller's error state as CanIf would: `can_state` is 0 (error-active), 1
// (error-passive) or 2 (bus-off) from the moment of each state change, `changes` counts
// them, and with `recover` it asks for bus-off recovery as soon as it hears of bus-off
// (recovery = "on-request" in the scenario). A log line per change names the counters.
#include <string>

#include <vecu/vecu.hpp>

using namespace std::chrono_literals;

class CanStateVecu final : public vecu::Application {
 public:
  using Application::Application;

  void on_can_state(std::uint32_t controller, const vecu::CanControllerState& s) override {
    state_.write(static_cast<double>(s.state));
    changes_.write(changes_.value() + 1.0);
    // What the host reports now is what the notification said.
    const vecu::CanControllerState now = can_state(controller);
    log(vecu::LogLevel::info, "controller " + std::to_string(controller) + " state " +
                                  std::to_string(static_cast<int>(s.state)) + " tec " +
                                  std::to_string(s.transmit_errors) + " rec " + std::to_string(s.receive_errors) +
                                  (now.transmit_errors == s.transmit_errors ? "" : " (differs)"));
    if (s.state == vecu::CanState::bus_off && recover_.value()) request_can_recovery(controller);
  }

 private:
  void send() {
    counter_ += 1.0;
    value_.write(counter_);
  }

  double counter_ = 0;
  vecu::Parameter<bool> recover_{this, "recover", false, "ask for recovery from bus-off at once"};
  vecu::Sender<double> value_{this, "value"};
  vecu::Sender<double> state_{this, "can_state"};
  vecu::Sender<double> changes_{this, "changes"};
  vecu::Task task_{this, "Task_1ms", {.period = 1ms, .priority = 1}};
  vecu::Runnable send_{this, task_, "send", &CanStateVecu::send};
};

VECU_PLUGIN(CanStateVecu, "can_state_vecu", "1.0.0")
