// Test devices for bus tests: record what a device receives and what it gets confirmed.
#pragma once

#include <string>
#include <vector>

#include "vecusim/bus/can_bus.hpp"

namespace vecusim::bus::testing {

struct Seen {
  std::uint32_t id;
  std::uint8_t first_byte;
  TimePoint start;
  TimePoint end;
  std::uint32_t attempts;
  std::uint32_t sender;
  std::uint64_t user;
};

struct Recorder {
  std::vector<Seen> received;
  std::vector<Seen> confirmed;
  static Seen of(const Transmission& t) {
    return {t.frame.id.value, t.frame.data[0], t.arbitration_start, t.end, t.attempts, t.sender.value, t.user};
  }
  void on_receive(const Transmission& t) { received.push_back(of(t)); }
  void on_confirm(const Transmission& t) { confirmed.push_back(of(t)); }

  DeviceOptions options(Layer layer = Layer::protocol) {
    DeviceOptions o;
    o.layer = layer;
    o.on_receive = FrameHandler::member<&Recorder::on_receive>(this);
    o.on_confirm = FrameHandler::member<&Recorder::on_confirm>(this);
    return o;
  }
  std::vector<std::uint32_t> received_ids() const {
    std::vector<std::uint32_t> out;
    for (const auto& s : received) out.push_back(s.id);
    return out;
  }
};

inline CanFrame frame8(std::uint32_t id, std::uint8_t first = 0) {
  std::uint8_t data[8] = {first, 0, 0, 0, 0, 0, 0, 0};
  return CanFrame::make(CanId::standard(id), data);
}

/// Calls f() from an event at (t, phase).
template <class F>
void at(Kernel& k, TimePoint t, Phase phase, F& f) {
  k.schedule_at(t, phase, Callback{[](void* c, std::uint64_t) { (*static_cast<F*>(c))(); }, &f, 0});
}

}  // namespace vecusim::bus::testing
