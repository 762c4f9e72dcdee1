// can-send: reading and checking its keys, and the frames it sends at run time.
#include "vecusim/bus/bus_stimuli.hpp"

#include <algorithm>
#include <vector>

#include <fmt/format.h>

#include "vecusim/bus/can_bus_component.hpp"
#include "vecusim/error.hpp"
#include "vecusim/system.hpp"
#include "scenario_lookup.hpp"

namespace vecusim::bus {
namespace {

using detail::find_bus;

std::string id_text(CanId id) {
  return id.extended ? fmt::format("0x{:08X}", id.value) : fmt::format("0x{:03X}", id.value);
}

// id, extended, fd, brs, dlc and data, as a message of a traffic node has them.
CanFrame read_frame(const ConfigTable& t, const CanBusComponent& bus) {
  const std::int64_t id = t.get<std::int64_t>("id");
  const bool extended = t.get_or<bool>("extended", false);
  if (id < 0 || id > (extended ? CanId::max_extended : CanId::max_standard))
    t.fail("id", fmt::format("0x{:X} does not fit {} bits{}", id, extended ? 29 : 11,
                             extended || id > CanId::max_extended ? "" : " (set extended = true for a 29-bit id)"));
  const bool fd = t.get_or<bool>("fd", false);
  if (fd && !bus.bus().config().fd) t.fail("fd", "CAN FD frames need a bus of kind \"can-fd\"");
  const bool brs = t.get_or<bool>("brs", false);
  if (brs && !fd) t.fail("brs", "bit rate switching needs fd = true");
  std::optional<std::int64_t> dlc = t.get_optional<std::int64_t>("dlc");
  if (dlc && (*dlc < 0 || *dlc > 15)) t.fail("dlc", fmt::format("is {}, not a DLC (0 to 15)", *dlc));
  std::vector<std::uint8_t> bytes;
  if (t.has("data")) {
    bytes = detail::read_hex_bytes(t, "data");
    if (dlc) {
      const std::size_t length = dlc_to_length(static_cast<std::uint8_t>(*dlc), fd);
      if (bytes.size() != length)
        t.fail("data", fmt::format("has {} bytes, but DLC {} carries {}", bytes.size(), *dlc, length));
    } else if (const auto code = length_to_dlc(bytes.size(), fd)) {
      dlc = *code;
    } else {
      t.fail("data", fmt::format("has {} bytes, which no {} DLC announces", bytes.size(), fd ? "CAN FD" : "classical"));
    }
  } else {
    dlc = dlc.value_or(0);
    bytes.assign(dlc_to_length(static_cast<std::uint8_t>(*dlc), fd), 0);  // zeros, as a message without data
  }
  CanFrame frame;
  frame.id = CanId{static_cast<std::uint32_t>(id), extended};
  frame.fd = fd;
  frame.brs = brs;
  frame.dlc = static_cast<std::uint8_t>(*dlc);
  std::copy(bytes.begin(), bytes.end(), frame.data.begin());
  if (auto why = validate(frame, bus.bus().config().fd)) t.fail(*why);
  return frame;
}

// Sends its frame at its times: events of an owner of its own, "stimulus/<name>", so that an
// error names it.
class CanSend final : public Stimulus {
 public:
  CanSend(std::string device, CanFrame frame, std::optional<Duration> period, TimeWindow window, bool triggered,
          StimulusRecord& record)
      : device_(std::move(device)),
        frame_(frame),
        period_(period),
        window_(triggered ? TimeWindow{TimePoint::max(), TimePoint::max()} : window),
        triggered_(triggered),
        record_(record) {}

  void attach(NetworkInterface& nic) { nic_ = &nic; }

  void start(ComponentContext& ctx) override {
    kernel_ = &ctx.kernel();
    owner_ = kernel_->add_owner(device_);
    if (!triggered_) schedule(window_.from);
  }

  void trigger(TimePoint start) override {
    kernel_->cancel(next_);  // what is left of the last trigger's sends
    window_ = {start, TimePoint::max()};
    schedule(start);
  }

  // A periodic one sends while its condition holds; a single frame is sent whatever comes.
  void release(TimePoint end) override {
    if (period_) window_.until = end;
  }

 private:
  void schedule(TimePoint t) {
    next_ = kernel_->schedule_at(t, Phase::ecu, Callback::member<&CanSend::send>(this), owner_);
  }

  void send() {
    const TimePoint now = kernel_->now();
    if (!window_.contains(now)) return;
    nic_->add(frame_);
    record_.applied(now);
    if (!period_) return;
    if (const TimePoint next = now + *period_; window_.contains(next)) schedule(next);
  }

  std::string device_;
  CanFrame frame_;
  std::optional<Duration> period_;
  TimeWindow window_;
  bool triggered_;
  StimulusRecord& record_;
  NetworkInterface* nic_ = nullptr;
  Kernel* kernel_ = nullptr;
  OwnerId owner_;
  EventId next_;
};

void build_can_send(StimulusSection& section, const StimulusEntry& e, BuildContext& ctx) {
  const ConfigTable& t = e.table;
  CanBusComponent& bus = find_bus(t, ctx);
  const CanFrame frame = read_frame(t, bus);
  std::optional<Duration> period;
  if (t.has("period")) {
    if (e.at) t.fail("period", "and 'at' exclude each other: 'at' sends one frame, 'period' one every period");
    period = t.get<Duration>("period");
    t.require(*period > Duration::zero(), "period", "must be above 0");
  } else if (!e.at && !e.triggered) {
    t.fail("a can-send needs 'at' (one frame), 'period' (one every period from 'from' to 'until') or 'when'");
  }
  std::string device = "stimulus/" + e.name;
  e.record.set_target(fmt::format("bus {}, id {}, from {}", bus.name(), id_text(frame.id), device));
  // Attached once every other section has attached its devices (vECUs attach in connect).
  section.when_connected([&section, t, &bus, device, frame, period, window = e.window, triggered = e.triggered,
                          &record = e.record](BuildContext&) {
    if (bus.bus().find_device(device) != nullptr)
      t.fail("name", fmt::format("makes the device '{}', which bus '{}' has already", device, bus.name()));
    auto send = std::make_unique<CanSend>(device, frame, period, window, triggered, record);
    DeviceOptions options;
    options.layer = Layer::protocol;
    send->attach(bus.attach(device, options));
    section.install(record, std::move(send));
  });
}

}  // namespace

void register_bus_stimulus_kinds(StimulusSection& section) {
  section.add_kind("can-send", "a frame on a bus from a device of its own (`at`, or `period` in a window, or `when`)",
                   [&section](const StimulusEntry& e, BuildContext& ctx) { build_can_send(section, e, ctx); });
}

}  // namespace vecusim::bus
