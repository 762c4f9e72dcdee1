// The bus's [[fault]] kinds: reading and checking their keys, and the faults at run time.
#include "vecusim/bus/bus_faults.hpp"

#include <algorithm>
#include <set>

#include <fmt/format.h>

#include "vecusim/bus/can_bus_component.hpp"
#include "vecusim/error.hpp"
#include "vecusim/system.hpp"
#include "scenario_lookup.hpp"

namespace vecusim::bus {
namespace {

using detail::device_names;
using detail::find_bus;
using detail::find_node;
using detail::id_text;

// The identifier, checked against what the bus's nodes are known to send: when every node
// of the bus (or the sender asked for) has its messages declared (traffic nodes, rest-bus
// nodes), an identifier none of them sends can never match. A vECU's frames are known only
// to its code: with a vECU among the possible senders the identifier is taken as it is.
CanId check_id(const ConfigTable& t, CanBusComponent& bus, CanId id, std::optional<NodeIndex> sender) {
  std::set<std::string> declared_senders;
  bool sent = false;
  for (const DeclaredMessage& m : bus.periodic_messages()) {
    declared_senders.insert(m.sender);
    if (m.message.id == id && (!sender || bus.bus().device(*sender).name() == m.sender)) sent = true;
  }
  bool all_known = true;
  for (const std::string& name : device_names(bus))
    if ((!sender || bus.bus().device(*sender).name() == name) && !declared_senders.contains(name)) all_known = false;
  if (!sent && all_known)
    t.fail("id", fmt::format("{}: no node {}of bus '{}' sends this identifier, the fault could never fire", id_text(id),
                             sender ? fmt::format("('{}') ", bus.bus().device(*sender).name()) : "", bus.name()));
  return id;
}

std::string target_text(CanBusComponent& bus, const BusFaults::FrameRule& r) {
  std::string text = "bus " + bus.name();
  if (r.id) text += ", id " + id_text(*r.id);
  if (r.sender) text += ", sender " + bus.bus().device(*r.sender).name();
  return text;
}

// What a frame fault names, read at build time (so that its keys count as read) and resolved
// once every section has connected: vECUs attach their controllers to the bus only then.
struct FrameNames {
  std::optional<std::string> sender;
  std::optional<std::string> receiver;  // the kinds with a receiver
  std::optional<std::int64_t> id;
  bool extended = false;
};

BusFaults::FrameRule read_rule(const FaultEntry& e, BuildContext& ctx, FrameNames& names) {
  const ConfigTable& t = e.table;
  BusFaults::FrameRule r;
  r.window = e.window;
  names.sender = t.get_optional<std::string>("sender");
  names.id = t.get_optional<std::int64_t>("id");
  names.extended = t.get_or<bool>("extended", false);
  if (names.id && (*names.id < 0 || *names.id > (names.extended ? CanId::max_extended : CanId::max_standard)))
    t.fail("id", fmt::format("0x{:X} does not fit {} bits", *names.id, names.extended ? 29 : 11));
  const std::int64_t every = t.get_or<std::int64_t>("every", 1);
  t.require(every >= 1, "every", "must be 1 or more (1: every matching frame)");
  r.every = static_cast<std::uint64_t>(every);
  if (const auto count = t.get_optional<std::int64_t>("count")) {
    t.require(*count >= 1, "count", "must be 1 or more");
    r.count = static_cast<std::uint64_t>(*count);
  }
  r.probability = t.get_or<double>("probability", 1.0);
  t.require(r.probability > 0.0 && r.probability <= 1.0, "probability", "must be in (0, 1]");
  r.stream = &ctx.system.kernel().random(e.stream);
  r.record = &e.record;
  return r;
}

// Bit-level errors need the bits of every frame: exact timing and exact stuffing.
void require_bits(const ConfigTable& t, CanBusComponent& bus) {
  if (bus.bus().config().timing != BusTiming::exact)
    t.fail("bus", fmt::format("bus '{}' has timing = \"ideal\": bit-level errors need timing = \"exact\"", bus.name()));
  if (bus.bus().config().stuffing != StuffingMode::exact)
    t.fail("bus", fmt::format("bus '{}' does not count stuff bits exactly: bit-level errors need stuffing = \"exact\"",
                              bus.name()));
}

int read_bit(const ConfigTable& t) {
  if (!t.has("bit")) return -1;
  const std::int64_t bit = t.get<std::int64_t>("bit");
  t.require(bit >= 0 && bit < 700, "bit", "must be a bit position from SOF (0 to 699)");
  return static_cast<int>(bit);
}

void build_frame_fault(FaultSection& section, const FaultEntry& e, BuildContext& ctx, Disturbance::Kind kind) {
  const ConfigTable& t = e.table;
  CanBusComponent& bus = find_bus(t, ctx);
  using Kind = Disturbance::Kind;
  const bool bit_level = kind == Kind::bit_flip || kind == Kind::stuff_error || kind == Kind::crc_error;
  if (bit_level) require_bits(t, bus);
  if (!bit_level && bus.bus().config().timing != BusTiming::exact)
    t.fail("bus", fmt::format("bus '{}' has timing = \"ideal\": frame faults need timing = \"exact\"", bus.name()));
  FrameNames names;
  BusFaults::FrameRule r = read_rule(e, ctx, names);
  r.disturbance.kind = kind;
  if (kind == Kind::bit_flip || kind == Kind::stuff_error) r.disturbance.bit = read_bit(t);
  if (kind == Kind::stuff_error || kind == Kind::crc_error)
    names.receiver = t.get<std::string>("receiver");
  else if (kind == Kind::drop || kind == Kind::delay)
    names.receiver = t.get_optional<std::string>("receiver");
  r.disturbance.all_receivers = (kind == Kind::drop || kind == Kind::delay) && !names.receiver;
  if (kind == Kind::delay) {
    r.disturbance.delay = t.get<Duration>("delay");
    t.require(r.disturbance.delay > Duration{0}, "delay", "must be above 0");
  }
  section.when_connected([t, &bus, r, names](BuildContext& c) mutable {
    // A component left out (`vecusim check --no-load`) may be a node of the bus, whose
    // frames only its code knows: what the fault names cannot be checked then.
    if (!c.left_out.empty()) return;
    if (names.sender) r.sender = find_node(t, "sender", bus);
    if (names.receiver) r.disturbance.receiver = find_node(t, "receiver", bus);
    if (r.sender && names.receiver && r.disturbance.receiver == *r.sender)
      t.fail("receiver", "is the sender: a node never receives its own frames");
    if (names.id) r.id = check_id(t, bus, CanId{static_cast<std::uint32_t>(*names.id), names.extended}, r.sender);
    r.record->set_target(target_text(bus, r));
    bus.faults().add(std::move(r));
  });
}

}  // namespace

void register_bus_fault_kinds(FaultSection& section) {
  using Kind = Disturbance::Kind;
  auto frame_kind = [&](const char* name, const char* description, Kind kind) {
    section.add_kind(name, description, [&section, kind](const FaultEntry& e, BuildContext& ctx) {
      build_frame_fault(section, e, ctx, kind);
    });
  };
  frame_kind("can-bit-error", "a bit of matching frames flips for every node (bit errors, error frames)",
             Kind::bit_flip);
  frame_kind("can-stuff-error", "one receiver sees a stuff error in matching frames (a local error)",
             Kind::stuff_error);
  frame_kind("can-crc-error", "one receiver finds a CRC error in matching frames (a local error)", Kind::crc_error);
  frame_kind("can-loss", "matching frames do not reach their receivers (no error frame)", Kind::drop);
  frame_kind("can-delay", "matching frames reach their receivers late (no error frame)", Kind::delay);
  section.add_kind(
      "can-node-off", "a node leaves the bus for the window", [&section](const FaultEntry& e, BuildContext& ctx) {
        CanBusComponent& bus = find_bus(e.table, ctx);
        if (bus.bus().config().timing != BusTiming::exact)
          e.table.fail("bus", fmt::format("bus '{}' has timing = \"ideal\": a node off the bus needs "
                                          "timing = \"exact\"",
                                          bus.name()));
        e.table.get<std::string>("node");  // read now, resolved once the vECUs are on the bus
        section.when_connected([t = e.table, &bus, window = e.window, record = &e.record](BuildContext& c) {
          if (!c.left_out.empty()) return;  // the node may be a vECU not loaded
          const NodeIndex node = find_node(t, "node", bus);
          record->set_target("bus " + bus.name() + ", node " + bus.bus().device(node).name());
          bus.faults().add(BusFaults::NodeOff{window, node, record});
        });
      });
  section.add_kind("can-stuck-dominant", "the bus is stuck dominant for the window: error flags, rule f, bus-off",
                   [](const FaultEntry& e, BuildContext& ctx) {
                     CanBusComponent& bus = find_bus(e.table, ctx);
                     require_bits(e.table, bus);
                     e.record.set_target("bus " + bus.name());
                     bus.faults().add(BusFaults::NodeOff{e.window, std::nullopt, &e.record, true});
                   });
  section.add_kind(
      "can-disconnected", "the bus is cut for the window: every sender is alone (ACK errors)",
      [](const FaultEntry& e, BuildContext& ctx) {
        CanBusComponent& bus = find_bus(e.table, ctx);
        if (bus.bus().config().timing != BusTiming::exact)
          e.table.fail("bus",
                       fmt::format("bus '{}' has timing = \"ideal\": a cut bus needs timing = \"exact\"", bus.name()));
        e.record.set_target("bus " + bus.name());
        bus.faults().add(BusFaults::NodeOff{e.window, std::nullopt, &e.record});
      });
  section.add_kind(
      "can-babbling", "a node floods the bus with one identifier", [](const FaultEntry& e, BuildContext& ctx) {
        const ConfigTable& t = e.table;
        CanBusComponent& bus = find_bus(t, ctx);
        const std::string name = t.get<std::string>("node");
        if (bus.bus().find_device(name) != nullptr)
          t.fail("node",
                 fmt::format("'{}' is a node of bus '{}' already: a babbling node is a new one", name, bus.name()));
        const std::int64_t id = t.get<std::int64_t>("id");
        const bool extended = t.get_or<bool>("extended", false);
        if (id < 0 || id > (extended ? CanId::max_extended : CanId::max_standard))
          t.fail("id", fmt::format("0x{:X} does not fit {} bits", id, extended ? 29 : 11));
        const Duration period = t.get<Duration>("period");
        t.require(period > Duration{0}, "period", "must be above 0");
        const std::int64_t dlc = t.get_or<std::int64_t>("dlc", 8);
        t.require(dlc >= 0 && dlc <= 8, "dlc", "must be 0 to 8 (a classical frame of zeros)");
        std::vector<std::uint8_t> zeros(static_cast<std::size_t>(dlc), 0);
        const CanFrame frame = CanFrame::make(CanId{static_cast<std::uint32_t>(id), extended}, zeros);
        DeviceOptions options;
        options.layer = Layer::protocol;
        NetworkInterface& nic = bus.attach(name, options);
        e.record.set_target("bus " + bus.name() + ", node " + name + ", id " + id_text(frame.id));
        bus.faults().add(BusFaults::Babbler{e.window, nic.index(), frame, period, &e.record});
      });
}

// ---- at run time ----------------------------------------------------------------------------

void BusFaults::add(FrameRule rule) {
  rules_.push_back(std::move(rule));
  bus_->bus().medium().set_disturbance(DisturbanceSource::member<&BusFaults::on_frame>(this));
}

void BusFaults::start(Kernel& kernel) {
  kernel_ = &kernel;
  const OwnerId owner = kernel.add_owner(bus_->name() + " faults");
  for (std::size_t i = 0; i < node_off_.size(); ++i) {
    kernel.schedule_at(node_off_[i].window.from, Phase::bus, Callback::member<&BusFaults::on_node_event>(this, 2 * i),
                       owner);
    if (node_off_[i].window.until != TimePoint::max())
      kernel.schedule_at(node_off_[i].window.until, Phase::bus,
                         Callback::member<&BusFaults::on_node_event>(this, 2 * i + 1), owner);
  }
  for (std::size_t i = 0; i < babblers_.size(); ++i)
    kernel.schedule_at(babblers_[i].window.from, Phase::ecu, Callback::member<&BusFaults::on_babble>(this, i), owner);
}

bool BusFaults::on_frame(const Transmission& t, Disturbance& out) {
  const TimePoint sof = t.arbitration_start;
  bool taken = false;
  for (std::size_t i = 0; i < rules_.size(); ++i) {
    FrameRule& r = rules_[i];
    if (!r.window.contains(sof)) continue;
    if (r.id && !(t.frame.id == *r.id)) continue;
    if (r.sender && !(t.sender == *r.sender)) continue;
    if (r.count && r.fired >= *r.count) continue;
    if (++r.instances % r.every != 0) continue;
    if (r.probability < 1.0 && r.stream->uniform() >= r.probability) continue;
    if (taken) continue;
    Disturbance d = r.disturbance;
    if (d.kind == Disturbance::Kind::bit_flip || d.kind == Disturbance::Kind::stuff_error) {
      const std::optional<BitRange> range = corruptible_bits(t.frame);
      if (!range) continue;  // too short a frame: nothing to hit
      if (d.bit < 0)
        d.bit = static_cast<int>(r.stream->uniform_int(range->first, range->last));
      else if (d.bit < range->first || d.bit > range->last)
        continue;  // not a bit of this frame that the fault can hit (bus/README.md)
    }
    if ((d.kind == Disturbance::Kind::stuff_error || d.kind == Disturbance::Kind::crc_error ||
         d.kind == Disturbance::Kind::drop || d.kind == Disturbance::Kind::delay) &&
        !d.all_receivers && d.receiver == t.sender)
      continue;  // a node never receives its own frame
    d.fault = static_cast<std::uint32_t>(i + 1);
    out = d;
    ++r.fired;
    r.record->fired(sof);
    taken = true;
  }
  return taken;
}

void BusFaults::on_node_event(std::uint64_t arg) {
  const NodeOff& f = node_off_[arg / 2];
  const bool leaves = arg % 2 == 0;
  if (leaves) f.record->fired(kernel_->now());
  if (f.node)
    bus_->bus().medium().set_off_bus(*f.node, leaves);
  else if (f.stuck_dominant)
    bus_->bus().medium().set_stuck_dominant(leaves);
  else
    bus_->bus().medium().set_disconnected(leaves);
}

void BusFaults::on_babble(std::uint64_t index) {
  const Babbler& b = babblers_[index];
  const TimePoint now = kernel_->now();
  if (!b.window.contains(now)) return;
  bus_->bus().device(b.node).add(b.frame);
  b.record->fired(now);
  const TimePoint next = now + b.period;
  if (b.window.contains(next))
    kernel_->schedule_at(next, Phase::ecu, Callback::member<&BusFaults::on_babble>(this, index));
}

}  // namespace vecusim::bus
