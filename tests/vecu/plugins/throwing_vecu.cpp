// Test plug-in: a runnable that throws once the simulated time reaches throw_at; with
// shutdown_throws 1 or 2, on_shutdown throws a std::exception or an int.
#include <stdexcept>

#include <vecu/vecu.hpp>

using namespace std::chrono_literals;

class ThrowingVecu final : public vecu::Application {
 public:
  using Application::Application;

 private:
  void on_shutdown() override {
    if (shutdown_throws_.value() == 1) throw std::runtime_error("NvM write-back failed");
    if (shutdown_throws_.value() == 2) throw 42;
  }

  void check_plausibility() {
    if (now() >= vecu::Duration{throw_at_ns_.value()}) throw std::runtime_error("brake pressure sensor implausible");
    ok_.write(ok_.value() + 1);
  }

  vecu::Parameter<std::int64_t> throw_at_ns_{this, "throw_at_ns", 3'000'000, "when the runnable starts to throw"};
  vecu::Parameter<std::int64_t> shutdown_throws_{this, "shutdown_throws", 0, "1: a std::exception, 2: an int"};
  vecu::Sender<std::int64_t> ok_{this, "ok_runs"};
  vecu::Task task_{this, "Task_1ms", {.period = 1ms, .priority = 1}};
  vecu::Runnable check_{this, task_, "check_plausibility", &ThrowingVecu::check_plausibility};
};

VECU_PLUGIN(ThrowingVecu, "throwing_vecu", "1.0.0")
