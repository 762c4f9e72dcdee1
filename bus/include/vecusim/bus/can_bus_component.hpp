// A CAN bus as a component of a System: the bus engine (can_bus.hpp), the traffic nodes
// configured under it, its frame log and its results.
//
// How a vECU (or any other component) attaches: find the bus by name in the System (for
// example in its section builder, through BuildContext::system, which runs after the bus
// section) and attach a device at the layer it needs, before its first frame:
//
//   auto* can = dynamic_cast<vecusim::bus::CanBusComponent*>(system.find("chassis_can"));
//   if (can == nullptr) ... // not a CAN bus
//   vecusim::bus::DeviceOptions o;
//   o.layer = vecusim::bus::Layer::driver;
//   o.source = vecusim::bus::FrameSource::member<&MyEcu::next_frame>(this);
//   o.on_receive = vecusim::bus::FrameHandler::member<&MyEcu::rx_indication>(this);
//   o.on_confirm = vecusim::bus::FrameHandler::member<&MyEcu::tx_confirmation>(this);
//   vecusim::bus::NetworkInterface& nic = can->attach("brake_ecu", o);
//   ... nic.request_transmission();   // driver layer; nic.add(frame) for the protocol layer
//
// Periodic messages of other devices (for example cycle times from a DBC) can be declared
// with declare_periodic() so that the schedulability check covers them.
//
// Results: can_frames.csv (one line per frame, when frames_csv and the run writes files),
// summary.json "buses" -> name -> frames, load, per identifier statistics and the Davis
// et al. worst-case response time next to the observed maximum; a short console table.
#pragma once

#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "vecusim/bus/can_bus.hpp"
#include "vecusim/bus/rta.hpp"
#include "vecusim/bus/traffic_generator.hpp"
#include "vecusim/bus/traffic_schedule.hpp"
#include "vecusim/component.hpp"

namespace vecusim::bus {

struct BusComponentConfig {
  BusConfig bus;
  std::vector<TrafficNodeConfig> nodes;
  bool frames_csv = true;
  /// Ends the run (Kernel::stop) once this many frames ended on the bus; 0 = never.
  std::uint64_t stop_after_frames = 0;
};

/// A periodic message with the device that sends it, for the schedulability check.
struct DeclaredMessage {
  std::string sender;
  PeriodicMessage message;
};

class BusFaults;
class FrameLog;
class FrameLogFile;

class CanBusComponent : public Component {
 public:
  /// Throws vecusim::Error (bad_value) for an invalid bus or traffic node.
  explicit CanBusComponent(BusComponentConfig config);
  ~CanBusComponent() override;

  std::string kind() const override { return bus_.config().fd ? "can-fd bus" : "can bus"; }
  void configure(ComponentContext& ctx) override;
  void initialize(ComponentContext& ctx) override;
  void finish(ComponentContext& ctx) noexcept override;
  void report(nlohmann::json& summary) const override;
  std::string summary_text() const override;

  CanBus& bus() noexcept { return bus_; }
  const CanBus& bus() const noexcept { return bus_; }
  /// Attaches a device (see the file comment and device.hpp).
  NetworkInterface& attach(std::string device, DeviceOptions options) {
    return bus_.attach(std::move(device), std::move(options));
  }

  /// Writes this bus's frames into the same can_frames.csv as `first` (the scenario does
  /// this for all its buses; without it each bus would open the file itself).
  void share_frame_log(CanBusComponent& first);

  /// The bus's injected faults ([[fault]] kinds of bus_faults.hpp), made on first use.
  BusFaults& faults();

  void declare_periodic(std::string sender, PeriodicMessage message);
  /// Every periodic message of the bus: periodic traffic nodes and declared ones.
  std::vector<DeclaredMessage> periodic_messages() const;
  /// The analysis for periodic_messages() (C from the stuffing bound at the bus's rates).
  std::vector<RtaResult> schedulability() const;

 private:
  void check_stop(const Transmission&);

  BusComponentConfig config_;
  Kernel* kernel_ = nullptr;
  CanBus bus_;
  std::vector<std::unique_ptr<TrafficGenerator>> generators_;
  TrafficSchedule traffic_;
  std::vector<DeclaredMessage> declared_;
  std::shared_ptr<FrameLogFile> file_;
  std::unique_ptr<FrameLog> log_;
  std::unique_ptr<BusFaults> faults_;
  TimePoint end_{};
};

/// The schedulability of a bus's periodic messages (used by `vecusim can rta` and by the
/// summary): analysis of davis_rta() with C = worst_case_transmission().
std::vector<RtaResult> analyse(const std::vector<DeclaredMessage>& messages, BitRates rates);

}  // namespace vecusim::bus
