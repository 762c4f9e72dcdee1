// One instance of a plug-in: the application object, everything it declared, how its ports
// are bound, its Com and CAN stack, and the dispatch of its tasks. Each instance owns all of
// its state; the plug-in has no global variable.
//
// Port binding (at init), per port:
//   input  signal/DIO   slot = the kernel's slot (read directly)
//   input  ADC          slot = local; sampled and quantized at the start of every task
//   input  Com          slot = local; written by Com on reception
//   output signal/DIO   slot = the kernel's slot, or local when staged
//   output PWM, Com     slot = local; published at the end of every task (quantized for PWM)
// Staged outputs (execution times configured): a task's runnables write local slots; the
// ports whose value the task changed are published at that task's end_task, not before.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "can_interface.hpp"
#include "com.hpp"
#include "io_channel.hpp"
#include "vecu/abi.h"
#include "vecu/application.hpp"
#include "vecu/parameter.hpp"
#include "vecu/plugin.hpp"
#include "vecu/ports.hpp"

namespace vecu::detail {

class Instance {
 public:
  Instance(const Vecu_HostApi* api, Vecu_Host* host) noexcept : api_(api), host_(host) {}
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;

  // ---- declarations, while the application is being constructed -------------------------
  std::uint32_t add_port(PortBase& port, const char* name, std::uint32_t type, std::uint32_t direction,
                         std::uint64_t initial, const char* unit);
  std::uint32_t add_param(ParameterBase& param, const char* name, std::uint32_t type, std::uint64_t default_bits,
                          const char* description);
  std::uint32_t add_task(const char* name, Duration period, Duration offset, std::int32_t priority);
  std::uint32_t add_runnable(std::uint32_t task, const char* name, Application* object,
                             void (Application::*function)());
  std::uint32_t add_alarm(const char* name, std::uint32_t task);
  std::uint32_t add_random_stream(const char* name);

  // ---- host services for the application --------------------------------------------------
  Duration now() const;
  void log(LogLevel level, std::string_view message) const;
  void activate_task(std::uint32_t task);
  void set_alarm(std::uint32_t alarm, Duration offset, Duration cycle);
  void cancel_alarm(std::uint32_t alarm);
  std::uint64_t random_next(std::uint32_t stream);
  double random_uniform(std::uint32_t stream);
  double random_normal(std::uint32_t stream, double mean, double stddev);

  // ---- the entry points (plugin_entry.cpp guards them) ------------------------------------
  void create(Factory factory);
  void init(const Vecu_InitArgs& args);
  void start_task(std::uint32_t task);
  void end_task(std::uint32_t task);
  /// start_task and end_task at once; a plain loop over the runnables when nothing else
  /// happens at a task's start and end (no ADC, no staging, no PWM or Com output).
  void run_task(std::uint32_t task);
  void rx_indication(std::uint32_t controller, const Vecu_CanFrame& frame, Duration time);
  void tx_confirmation(std::uint32_t controller, const Vecu_CanFrame& frame);
  void can_error_state_changed(std::uint32_t controller, const Vecu_CanErrorState& state, Duration time);
  CanControllerState can_state(std::uint32_t controller) const;
  void request_can_recovery(std::uint32_t controller);
  bool next_message(std::uint32_t controller, const Vecu_CanSelector& selector, Vecu_CanFrame& frame, Duration& queued);
  void shutdown();

  void set_error(std::string message) noexcept;
  const char* last_error() const noexcept { return last_error_.c_str(); }

 private:
  struct Call {
    Application* object;
    void (Application::*function)();
  };
  struct TaskRecord {
    std::string name;
    std::vector<Call> calls;
    std::vector<std::string> runnable_names;
    std::vector<std::pair<std::uint32_t, std::uint64_t>> pending;  // staged outputs to publish at its end
  };
  struct PortRecord {
    PortBase* port = nullptr;
    std::string name;
    std::uint32_t type = VECU_TYPE_REAL;
    std::uint32_t direction = VECU_DIR_INPUT;
    std::uint32_t kind = VECU_BIND_SIGNAL;
    std::uint64_t* kernel_slot = nullptr;
    IoChannel io;
    std::uint64_t published = 0;  // Com outputs: what Com sends
  };

  [[noreturn]] void host_failed(Vecu_Status status, const std::string& what) const;
  void check(Vecu_Status status, const std::string& what) const {
    if (status != VECU_OK) host_failed(status, what);
  }
  void bind_ports(const Vecu_InitArgs& args);
  void publish(PortRecord& p, std::uint64_t bits) noexcept;
  void run_calls(TaskRecord& t);

  const Vecu_HostApi* api_;
  Vecu_Host* host_;
  std::unique_ptr<Application> app_;
  std::vector<PortRecord> ports_;
  std::vector<ParameterBase*> params_;
  std::vector<TaskRecord> tasks_;
  std::uint32_t runnable_count_ = 0;
  std::uint32_t com_task_ = UINT32_MAX;
  std::uint32_t com_alarm_ = UINT32_MAX;
  bool declaring_ = false;
  bool initialized_ = false;
  bool plain_tasks_ = false;  // run_task needs nothing but the runnables

  std::vector<std::uint32_t> adc_inputs_;        // sampled at every task start
  std::vector<std::uint32_t> deferred_outputs_;  // unstaged PWM and Com outputs, published at every task end
  std::vector<std::uint32_t> staged_outputs_;
  std::vector<std::uint64_t> before_;  // staged outputs' values when the running task started

  CanInterface can_;
  Com com_;
  std::string last_error_;
};

}  // namespace vecu::detail
