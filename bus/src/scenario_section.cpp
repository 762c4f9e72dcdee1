#include "vecusim/bus/scenario_section.hpp"

#include <fmt/format.h>

#include "vecusim/error.hpp"
#include "scenario_lookup.hpp"

namespace vecusim::bus {
namespace {

PeriodicMessage read_message(const ConfigTable& m, bool bus_fd, bool periodic) {
  PeriodicMessage out;
  out.name = m.get_or<std::string>("name", "");
  const std::int64_t id = m.get<std::int64_t>("id");
  out.id.extended = m.get_or<bool>("extended", false);
  if (id < 0 || id > (out.id.extended ? CanId::max_extended : CanId::max_standard))
    m.fail("id",
           fmt::format("0x{:X} does not fit {} bits{}", id, out.id.extended ? 29 : 11,
                       out.id.extended || id > CanId::max_extended ? "" : " (set extended = true for a 29-bit id)"));
  out.id.value = static_cast<std::uint32_t>(id);
  out.fd = m.get_or<bool>("fd", false);
  if (out.fd && !bus_fd) m.fail("fd", "CAN FD frames need a bus of kind \"can-fd\"");
  out.brs = m.get_or<bool>("brs", false);
  if (out.brs && !out.fd) m.fail("brs", "bit rate switching needs fd = true");
  if (periodic) {
    out.period = m.get<Duration>("period");
    m.require(out.period > Duration{0}, "period", "must be above 0");
    out.offset = m.get_or<Duration>("offset", Duration{0});
    m.require(out.offset >= Duration{0}, "offset", "must not be negative");
    out.jitter = m.get_or<Duration>("jitter", Duration{0});
    m.require(out.jitter >= Duration{0} && out.jitter <= out.period, "jitter", "must be between 0 and the period");
    if (m.has("deadline")) {
      out.deadline = m.get<Duration>("deadline");
      m.require(*out.deadline > Duration{0}, "deadline", "must be above 0");
    }
  } else {
    for (const char* key : {"period", "offset", "jitter", "deadline"})
      if (m.has(key)) m.fail(key, "is not used by a node with mode = \"rounds\"");
  }
  const bool counter = m.get_or<bool>("counter", false);
  std::optional<std::int64_t> dlc = m.get_optional<std::int64_t>("dlc");
  if (dlc && (*dlc < 0 || *dlc > 15)) m.fail("dlc", fmt::format("is {}, not a DLC (0 to 15)", *dlc));
  if (m.has("data")) {
    if (counter) m.fail("counter", "a message has either data or counter = true, not both");
    const auto bytes = detail::read_hex_bytes(m, "data");
    if (dlc) {
      const std::size_t length = dlc_to_length(static_cast<std::uint8_t>(*dlc), out.fd);
      if (bytes.size() != length)
        m.fail("data", fmt::format("has {} bytes, but DLC {} carries {}", bytes.size(), *dlc, length));
    } else {
      const auto code = length_to_dlc(bytes.size(), out.fd);
      if (!code)
        m.fail("data",
               fmt::format("has {} bytes, which no {} DLC announces", bytes.size(), out.fd ? "CAN FD" : "classical"));
      dlc = *code;
    }
    std::copy(bytes.begin(), bytes.end(), out.pattern.begin());
  }
  out.payload = counter ? PeriodicMessage::Payload::counter : PeriodicMessage::Payload::pattern;
  out.dlc = static_cast<std::uint8_t>(dlc.value_or(8));
  if (auto why = validate(out.frame(0), bus_fd)) m.fail(why->c_str());
  m.finish();
  return out;
}

// Nested tables named for messages by their full path and their parent:
// "[[bus.node.message]] #2 of node 'door'".
std::vector<ConfigTable> labelled(const std::vector<ConfigTable>& tables, std::string_view path,
                                  const std::string& parent) {
  std::vector<ConfigTable> out;
  for (std::size_t i = 0; i < tables.size(); ++i) {
    const auto name = tables[i].raw().get_as<std::string>("name");
    out.emplace_back(tables[i].raw(), name ? fmt::format("[[{}]] '{}' of {}", path, name->get(), parent)
                                           : fmt::format("[[{}]] #{} of {}", path, i + 1, parent));
  }
  return out;
}

TrafficNodeConfig read_node(const ConfigTable& n, bool bus_fd) {
  TrafficNodeConfig out;
  out.name = n.get<std::string>("name");
  out.queue.order = static_cast<QueueOrder>(n.choice("queue", {"priority", "fifo", "overwrite"}, 0));
  const std::int64_t size = n.get_or<std::int64_t>("queue_size", 64);
  n.require(size >= 1 && size <= 1'000'000, "queue_size", "must be between 1 and 1000000");
  out.queue.capacity = static_cast<std::uint32_t>(size);
  out.queue.overflow = static_cast<OverflowPolicy>(n.choice("overflow", {"drop-newest", "drop-oldest", "error"}, 0));
  const bool rounds = n.choice("mode", {"periodic", "rounds"}, 0) == 1;
  if (rounds) {
    const std::int64_t frames = n.get<std::int64_t>("round_frames");
    n.require(frames >= 1 && frames <= 1'000'000'000, "round_frames", "must be at least 1");
    out.round_frames = static_cast<std::uint32_t>(frames);
  } else if (n.has("round_frames")) {
    n.fail("round_frames", "needs mode = \"rounds\"");
  }
  for (const ConfigTable& m : labelled(n.tables("message"), "bus.node.message", "node '" + out.name + "'")) {
    PeriodicMessage message = read_message(m, bus_fd, !rounds);
    for (const PeriodicMessage& other : out.messages)
      if (other.id == message.id)
        m.fail("id", fmt::format("0x{:X} is sent by another message of node '{}'", message.id.value, out.name));
    out.messages.push_back(std::move(message));
  }
  n.finish();
  return out;
}

}  // namespace

BusComponentConfig read_bus_entry(const ConfigTable& entry) {
  BusComponentConfig out;
  BusConfig& bus = out.bus;
  bus.name = entry.get<std::string>("name");
  entry.require(!bus.name.empty(), "name", "must not be empty");
  bus.fd = entry.choice("kind", {"can", "can-fd"}, 0) == 1;
  const std::int64_t bitrate = entry.get_or<std::int64_t>("bitrate", 500'000);
  entry.require(bitrate >= 1'000 && bitrate <= 1'000'000, "bitrate",
                fmt::format("is {} bit/s; a nominal CAN bit rate is between 1000 and 1000000", bitrate));
  bus.rates.nominal = static_cast<std::uint32_t>(bitrate);
  if (entry.has("data_bitrate")) {
    if (!bus.fd) entry.fail("data_bitrate", "needs kind = \"can-fd\"");
    const std::int64_t data = entry.get<std::int64_t>("data_bitrate");
    entry.require(data >= bitrate && data <= 20'000'000, "data_bitrate",
                  fmt::format("is {} bit/s; it must be between the bit rate ({}) and 20000000", data, bitrate));
    bus.rates.data = static_cast<std::uint32_t>(data);
  }
  bus.stuffing = static_cast<StuffingMode>(entry.choice("stuffing", {"exact", "worst-case", "none"}, 0));
  bus.timing = static_cast<BusTiming>(entry.choice("timing", {"exact", "ideal"}, 0));
  bus.ideal_acknowledge = entry.get_or<bool>("ideal_ack", false);
  out.frames_csv = entry.get_or<bool>("frames_csv", true);
  if (entry.has("stop_after_frames")) {
    const std::int64_t frames = entry.get<std::int64_t>("stop_after_frames");
    entry.require(frames >= 1, "stop_after_frames", "must be at least 1");
    out.stop_after_frames = static_cast<std::uint64_t>(frames);
  }
  for (const ConfigTable& n : labelled(entry.tables("node"), "bus.node", "bus '" + bus.name + "'")) {
    TrafficNodeConfig node = read_node(n, bus.fd);
    for (const TrafficNodeConfig& other : out.nodes)
      if (other.name == node.name)
        n.fail("name", fmt::format("'{}' is the name of another node of this bus", node.name));
    out.nodes.push_back(std::move(node));
  }
  return out;
}

std::vector<BusComponentConfig> read_buses(const Scenario& scenario) {
  std::vector<BusComponentConfig> out;
  const ConfigTable root = scenario.root();
  // Keys of other modules in a [[bus]] entry (dbc, ...) are left alone: nothing is finished here.
  for (const ConfigTable& entry : root.tables("bus")) out.push_back(read_bus_entry(entry));
  return out;
}

void BusSection::begin(BuildContext&) { first_ = nullptr; }

void BusSection::build(const ConfigTable& entry, BuildContext& ctx) {
  BusComponentConfig config = read_bus_entry(entry);
  const std::string name = config.bus.name;
  if (ctx.system.find(name) != nullptr) entry.fail("name", fmt::format("'{}' is the name of another component", name));
  std::unique_ptr<CanBusComponent> component;
  try {
    component = std::make_unique<CanBusComponent>(std::move(config));
  } catch (const Error& e) {
    entry.fail(e.what());
  }
  auto& bus = static_cast<CanBusComponent&>(ctx.system.add(std::move(component)));
  if (first_ == nullptr)
    first_ = &bus;
  else
    bus.share_frame_log(*first_);
  for (const BusKeyExtension& x : extensions_) {
    entry.mark_used(x.key);
    if (entry.has(x.key)) x.handler(entry, bus, ctx);
  }
}

void register_sections(ScenarioBuilder& builder) { register_sections(builder, {}); }

void register_sections(ScenarioBuilder& builder, std::vector<BusKeyExtension> extensions) {
  builder.add_section(std::make_unique<BusSection>(std::move(extensions)));
}

}  // namespace vecusim::bus
