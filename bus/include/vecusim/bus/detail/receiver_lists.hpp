// Who receives a frame: per identifier a flat run of calls (a device's on_receive, its
// on_pdu, or just a count), worked out from the devices' acceptance filters when the
// identifier is first sent, and again after a device attached.
//
// The sender's own calls (receivers never get their own frames) are skipped as a range
// found once per change of sender, so the loop over the receivers has no test at all; a
// device that attaches meanwhile changes the lists only after the loop. Receptions are
// counted in the calls themselves (one increment next to the pointer that is loaded anyway)
// and added up per device only when asked.
#pragma once

#include <cstdint>
#include <vector>

#include "vecusim/bus/device.hpp"

namespace vecusim::bus {
class NetworkInterface;
}

namespace vecusim::bus::detail {

class ReceiverLists {
 public:
  /// A device attached: the lists are built again as identifiers are sent; during a
  /// delivery, once it is over (the device joins after the frame being delivered).
  void node_attached();

  /// Calls every device of `nodes` but the sender that accepts the frame's identifier;
  /// `slot` is the identifier's slot (BusStatistics::slot). A callback that throws ends the
  /// delivery.
  void deliver(std::uint32_t slot, const Transmission& t, const std::vector<NetworkInterface*>& nodes) {
    deliver_unless(slot, t, nodes, [](std::uint32_t) { return false; });
  }
  /// deliver() but for the devices whose node index `skip` says true (off the bus, a frame
  /// lost or delayed for them by a disturbance).
  template <class Skip>
  void deliver_unless(std::uint32_t slot, const Transmission& t, const std::vector<NetworkInterface*>& nodes,
                      Skip&& skip) {
    if (slot >= route_count_) [[unlikely]]
      add_routes(slot);
    Route& route = routes_[slot];
    if (!route.known) resolve(route, t.frame.id, nodes);
    if (route.count == 0) return;
    if (route.sender != t.sender.value) find_sender(route, t.sender.value);
    // Two runs of calls: before the sender's and after them.
    const std::uint32_t begin = route.begin;
    const std::uint32_t sender_begin = route.sender_begin;
    const std::uint32_t sender_end = route.sender_end;
    const std::uint32_t end = route.begin + route.count;
    const Delivering delivering(*this);
    // Nothing moves calls_ until the delivery is over: the calls are walked by pointer, not
    // looked up in the vector again after every call.
    Call* const calls = calls_.data();
    for (Call* c = calls + begin; c != calls + sender_begin; ++c)
      if (!skip(c->node)) call(*c, t);
    for (Call* c = calls + sender_end; c != calls + end; ++c)
      if (!skip(c->node)) call(*c, t);
  }
  /// Frames the device received since it attached.
  std::uint64_t receptions(NodeIndex node) const noexcept;

 private:
  // One call of a delivery list: a device's callback, copied out of the device so that
  // delivering touches one contiguous array and not every device object. A device with
  // both on_receive and on_pdu has two calls, of which the first counts the receptions.
  struct Call {
    void (*function)(void* context, const Transmission& transmission);
    void* context;
    std::uint64_t delivered;  // receptions through this call since the lists were built
    std::uint32_t node;
    bool counts;
  };
  // An identifier's run of calls_, and where the calls of the last device that sent it sit
  // in that run (looked for again when another device sends the identifier).
  struct Route {
    std::uint32_t begin = 0;
    std::uint32_t count = 0;
    std::uint32_t sender = UINT32_MAX;
    std::uint32_t sender_begin = 0;
    std::uint32_t sender_end = 0;
    bool known = false;
  };
  // While a frame is being delivered; a callback that throws ends it too.
  class Delivering {
   public:
    explicit Delivering(ReceiverLists& lists) noexcept : lists_(lists) { lists_.delivering_ = true; }
    ~Delivering() {
      lists_.delivering_ = false;
      if (lists_.stale_) lists_.forget();
    }
    Delivering(const Delivering&) = delete;
    Delivering& operator=(const Delivering&) = delete;

   private:
    ReceiverLists& lists_;
  };

  static void call(Call& c, const Transmission& t) {
    ++c.delivered;
    c.function(c.context, t);
  }
  void add_routes(std::uint32_t slot);  // up to `slot`
  void resolve(Route& route, CanId id, const std::vector<NetworkInterface*>& nodes);
  void find_sender(Route& route, std::uint32_t sender) const noexcept;
  void forget() noexcept;  // the lists are built again as identifiers are sent

  std::vector<Call> calls_;
  std::vector<Route> routes_;            // by identifier slot
  std::uint32_t route_count_ = 0;        // routes_.size(), in the form the check per frame takes
  std::vector<std::uint64_t> received_;  // per device, receptions before the lists were last built
  bool delivering_ = false;              // callbacks are running: calls_ stays as it is
  bool stale_ = false;                   // a device attached during the delivery
};

}  // namespace vecusim::bus::detail
