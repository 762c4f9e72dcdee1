// CanAttachment: one CAN controller of a vECU attached to a virtual bus, the glue between
// the plug-in's CanIf / CAN driver and its device on the bus (whose NetworkInterface is the
// node's transmit queue and MAC). The layer comes from the scenario ([[vecu.can]] layer):
//   protocol  can_write() puts the frame into the device's transmit queue (NetworkInterface::add);
//   driver    can_request_transmission() tells the MAC; the MAC asks the plug-in's
//             get_next_message(selector) whenever its transmit buffer is empty.
// Receptions (only the identifiers of the vECU's rx PDUs pass the acceptance filters) and
// confirmations go to the plug-in as rx_indication / tx_confirmation, at the frame's end.
// A failure of the plug-in in one of these stops the run, naming the vECU.
// Exact values (VECU_ENCODING_SCALED_EXACT) of a sent frame go into the ExactValueStore
// that every vECU on the bus shares, under the frame's tag; receivers get them with the frame.
// Error state changes of the controller (bus/README.md, "Error handling") go to the plug-in's
// can_error_state_changed, when its descriptor has it; it reads the counters and asks for
// recovery through the host API.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <vecu/abi.h>

#include "vecusim/bus/can_bus_component.hpp"
#include "vecusim/vecu/exact_value_store.hpp"
#include "vecusim/vecu/vecu_config.hpp"

namespace vecusim::vecu {

class HostState;

class CanAttachment {
 public:
  CanAttachment(HostState& host, std::uint32_t index, CanControllerSettings settings);
  CanAttachment(const CanAttachment&) = delete;
  CanAttachment& operator=(const CanAttachment&) = delete;

  const CanControllerSettings& settings() const noexcept { return settings_; }
  void bind(const Vecu_PluginApi& api, Vecu_Instance* instance) noexcept {
    api_ = &api;
    instance_ = instance;
  }
  /// Attaches the vECU's device to the bus; only `accepted` identifiers are received.
  /// `exact_values` is the bus's store, the same for every vECU on it.
  void attach(bus::CanBusComponent& bus, const std::vector<bus::CanId>& accepted,
              std::shared_ptr<ExactValueStore> exact_values);
  const ExactValueStore* exact_values() const noexcept { return exact_.get(); }
  bool attached() const noexcept { return nic_ != nullptr; }
  bool bus_is_fd() const noexcept { return fd_; }

  // Requests of the plug-in.
  Vecu_Status write(const Vecu_CanFrame& frame, std::string& why);
  Vecu_Status request_transmission(std::string& why);
  /// The controller's error state and counters (before attach: error-active, 0, 0).
  Vecu_Status error_state(Vecu_CanErrorState& state, std::string& why) const;
  Vecu_Status request_recovery(std::string& why);

  std::uint64_t frames_sent() const noexcept { return nic_ ? nic_->frames_sent() : 0; }
  std::uint64_t frames_received() const noexcept { return nic_ ? nic_->frames_received() : 0; }
  std::uint64_t frames_dropped() const noexcept { return dropped_; }

 private:
  void on_receive(const bus::Transmission& t);
  void on_confirm(const bus::Transmission& t);
  void on_error_state(const bus::ErrorStateChange& change);
  bool next_frame(bus::MessageSelector selector, bus::CanFrame& frame, TimePoint& queued, std::uint64_t& user);
  std::uint64_t keep_exact(const Vecu_CanFrame& frame);
  [[noreturn]] void plugin_failed(const char* what, Vecu_Status status) const;

  HostState* host_;
  std::uint32_t index_;
  CanControllerSettings settings_;
  const Vecu_PluginApi* api_ = nullptr;
  Vecu_Instance* instance_ = nullptr;
  bus::NetworkInterface* nic_ = nullptr;
  std::shared_ptr<ExactValueStore> exact_;  // the bus's, shared with the other vECUs on it
  bool fd_ = false;
  std::uint64_t dropped_ = 0;
};

}  // namespace vecusim::vecu
