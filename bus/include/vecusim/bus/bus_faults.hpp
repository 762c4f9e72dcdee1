// The bus module's [[fault]] kinds (fault_section.hpp): errors and losses of matching frames,
// a node that leaves the bus, a babbling node. Each kind's keys are in bus/README.md,
// "Fault injection".
//
//   [[fault]]
//   name = "brake demand lost"
//   kind = "can-loss"       # can-bit-error, can-stuff-error, can-crc-error, can-loss,
//                           # can-delay, can-node-off, can-disconnected, can-stuck-dominant,
//                           # can-babbling
//   bus = "chassis"
//   id = 0x101              # which frames: id, sender, every n-th, count, probability
//   from = "2s"
//   until = "2.05s"
//
// Frame faults decide at the SOF of every frame on the wire (each attempt is one instance):
// a frame matches when its SOF is in the window and it has the id and sender asked for;
// `every` = n takes every n-th matching instance, `count` stops after that many firings,
// `probability` draws from the fault's own stream. When several faults of a bus fire on one
// frame, the first in the scenario takes it (the others still count the instance and make
// their draws, so that each fault's stream stays its own).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vecusim/bus/disturbance.hpp"
#include "vecusim/fault_section.hpp"
#include "vecusim/random.hpp"

namespace vecusim::bus {

class CanBusComponent;

/// The bus kinds, for the scenario's FaultSection.
void register_bus_fault_kinds(FaultSection& section);

/// The faults of one bus: its medium's DisturbanceSource, and the timed faults (a node off
/// the bus, a babbling node), started with the bus.
class BusFaults {
 public:
  struct FrameRule {
    FaultWindow window;
    std::optional<CanId> id;
    std::optional<NodeIndex> sender;
    std::uint64_t every = 1;
    std::optional<std::uint64_t> count;
    double probability = 1.0;
    Disturbance disturbance;  ///< its kind, receiver, delay; `bit` < 0: drawn per frame
    RandomStream* stream = nullptr;
    FaultRecord* record = nullptr;
    std::uint64_t instances = 0;
    std::uint64_t fired = 0;
  };
  /// A node off the bus for the window, or (no node) the whole medium cut or, with
  /// `stuck_dominant`, stuck dominant.
  struct NodeOff {
    FaultWindow window;
    std::optional<NodeIndex> node;
    FaultRecord* record = nullptr;
    bool stuck_dominant = false;
  };
  struct Babbler {
    FaultWindow window;
    NodeIndex node;
    CanFrame frame;
    Duration period;
    FaultRecord* record = nullptr;
  };

  explicit BusFaults(CanBusComponent& bus) : bus_(&bus) {}

  void add(FrameRule rule);
  void add(NodeOff fault) { node_off_.push_back(fault); }
  void add(Babbler fault) { babblers_.push_back(std::move(fault)); }

  /// At the bus's initialize(): the timed faults' first events.
  void start(Kernel& kernel);

 private:
  bool on_frame(const Transmission& t, Disturbance& out);
  void on_node_event(std::uint64_t index);
  void on_babble(std::uint64_t index);

  CanBusComponent* bus_;
  Kernel* kernel_ = nullptr;
  std::vector<FrameRule> rules_;
  std::vector<NodeOff> node_off_;
  std::vector<Babbler> babblers_;
};

}  // namespace vecusim::bus
