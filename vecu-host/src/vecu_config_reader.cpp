// read_vecu_config(): a [[vecu]] entry's keys into VecuConfig, checked key by key against
// what the plug-in declared.
#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <vecu/com_codec.hpp>

#include "vecusim/error.hpp"
#include "vecu_config_reader.hpp"

namespace vecusim::vecu {
namespace {

std::vector<ConfigTable> array_of_tables(const ConfigTable& parent, std::string_view key, const std::string& label) {
  std::vector<ConfigTable> out;
  parent.mark_used(key);
  const toml::node* n = parent.raw().get(key);
  if (n == nullptr) return out;
  const toml::array* a = n->as_array();
  if (a == nullptr) parent.fail(key, fmt::format("must be an array of tables ([[...{}]] or [{{...}}, ...])", key));
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::table* t = a->get(i)->as_table();
    if (t == nullptr)
      config_error(a->get(i)->source(), fmt::format("{}: '{}' element {} must be a table", parent.what(), key, i));
    std::string what = fmt::format("{}.{} #{}", label, key, i + 1);
    if (auto name = t->get_as<std::string>("name")) what = fmt::format("{}.{} '{}'", label, key, name->get());
    out.emplace_back(*t, std::move(what));
  }
  return out;
}

std::uint32_t get_u32(const ConfigTable& t, std::string_view key, std::int64_t low, std::int64_t high,
                      std::optional<std::int64_t> fallback = std::nullopt) {
  const std::int64_t v = fallback ? t.get_or<std::int64_t>(key, *fallback) : t.get<std::int64_t>(key);
  t.require(v >= low && v <= high, key, fmt::format("must be in {} .. {}", low, high));
  return static_cast<std::uint32_t>(v);
}

// A value of a declared type from a TOML key.
std::optional<std::uint64_t> read_typed(const ConfigTable& t, std::string_view key, SignalType type) {
  switch (type) {
    case SignalType::real:
      if (auto v = t.get_optional<double>(key)) return std::bit_cast<std::uint64_t>(*v);
      return std::nullopt;
    case SignalType::integer:
      if (auto v = t.get_optional<std::int64_t>(key)) return static_cast<std::uint64_t>(*v);
      return std::nullopt;
    case SignalType::boolean:
      if (auto v = t.get_optional<bool>(key)) return *v ? 1u : 0u;
      return std::nullopt;
  }
  return std::nullopt;
}

void read_params(const ConfigTable& entry, const PluginInterface& d, VecuConfig& c) {
  for (const auto& p : d.params) c.params.push_back(p.default_bits);
  const auto params = entry.optional_table("params");
  if (!params) return;
  for (std::size_t i = 0; i < d.params.size(); ++i)
    if (auto v = read_typed(*params, d.params[i].name, d.params[i].type)) c.params[i] = *v;
  params->finish();
}

void read_tasks(const ConfigTable& entry, const PluginInterface& d, VecuConfig& c) {
  for (const auto& t : d.tasks) c.tasks.push_back({t.period, t.offset, t.priority, Duration{0}});
  const auto tasks = entry.optional_table("tasks");
  if (!tasks) return;
  for (std::size_t i = 0; i < d.tasks.size(); ++i) {
    const auto t = tasks->optional_table(d.tasks[i].name);
    if (!t) continue;
    TaskSettings& s = c.tasks[i];
    s.period = t->get_or<Duration>("period", s.period);
    t->require(s.period >= Duration{0}, "period", "must not be negative (0: not periodic)");
    s.offset = t->get_or<Duration>("offset", s.offset);
    t->require(s.offset >= Duration{0}, "offset", "must not be negative");
    s.max_wall_time = t->get_or<Duration>("max_wall_time", s.max_wall_time);
    t->require(s.max_wall_time >= Duration{0}, "max_wall_time", "must not be negative (0: no limit)");
    const std::int64_t priority = t->get_or<std::int64_t>("priority", s.priority);
    t->require(
        priority >= std::numeric_limits<std::int32_t>::min() && priority <= std::numeric_limits<std::int32_t>::max(),
        "priority", "must fit 32 bits");
    s.priority = static_cast<std::int32_t>(priority);
    t->finish();
  }
  tasks->finish();
}

ExecutionTime read_execution_time(const ConfigTable& r) {
  ExecutionTime e;
  r.mark_used("execution_time");
  if (!r.has("execution_time")) return e;
  if (r.raw().get("execution_time")->is_string()) {
    e.kind = ExecutionTime::Kind::fixed;
    e.value = r.get<Duration>("execution_time");
    r.require(e.value >= Duration{0}, "execution_time", "must not be negative");
    return e;
  }
  const ConfigTable t = r.table("execution_time");
  const std::size_t kind = t.choice("distribution", {"uniform", "normal"});
  e.min = t.get<Duration>("min");
  e.max = t.get<Duration>("max");
  t.require(e.min >= Duration{0}, "min", "must not be negative");
  t.require(e.max >= e.min, "max", "must not be below min");
  if (kind == 0) {
    e.kind = ExecutionTime::Kind::uniform;
  } else {
    e.kind = ExecutionTime::Kind::normal;
    e.mean = t.get<Duration>("mean");
    e.stddev = t.get<Duration>("stddev");
    t.require(e.stddev >= Duration{0}, "stddev", "must not be negative");
  }
  t.finish();
  return e;
}

void read_runnables(const ConfigTable& entry, const PluginInterface& d, VecuConfig& c) {
  c.runnables.assign(d.runnables.size(), ExecutionTime{});
  const auto runnables = entry.optional_table("runnables");
  if (!runnables) return;
  for (std::size_t i = 0; i < d.runnables.size(); ++i) {
    const auto r = runnables->optional_table(d.runnables[i].name);
    if (!r) continue;
    c.runnables[i] = read_execution_time(*r);
    r->finish();
  }
  runnables->finish();
}

void read_io(const ConfigTable& entry, const PluginInterface& d, VecuConfig& c) {
  const auto io = entry.optional_table("io");
  if (!io) return;
  for (std::size_t i = 0; i < d.ports.size(); ++i) {
    const auto t = io->optional_table(d.ports[i].name);
    if (!t) continue;
    const auto& port = d.ports[i];
    PortWiring& w = c.ports[i];
    const std::size_t kind = t->choice("kind", {"signal", "adc", "dio", "pwm"});
    constexpr PortWiring::Kind kinds[] = {PortWiring::Kind::signal, PortWiring::Kind::adc, PortWiring::Kind::dio,
                                          PortWiring::Kind::pwm};
    w.kind = kinds[kind];
    if (w.kind == PortWiring::Kind::adc)
      t->require(port.direction == PortDirection::input && port.type == SignalType::real, "kind",
                 fmt::format("is 'adc', which needs a real input port; '{}' is a {} {}", port.name,
                             to_string(port.type), port.direction == PortDirection::input ? "input" : "output"));
    if (w.kind == PortWiring::Kind::pwm)
      t->require(port.direction == PortDirection::output && port.type == SignalType::real, "kind",
                 fmt::format("is 'pwm', which needs a real output port; '{}' is a {} {}", port.name,
                             to_string(port.type), port.direction == PortDirection::input ? "input" : "output"));
    if (w.kind == PortWiring::Kind::dio)
      t->require(port.type == SignalType::boolean, "kind",
                 fmt::format("is 'dio', which needs a boolean port; '{}' is {}", port.name, to_string(port.type)));
    if (w.kind == PortWiring::Kind::adc || w.kind == PortWiring::Kind::pwm) {
      w.bits = get_u32(*t, "bits", 0, 32, 0);
      w.min = t->get_or<double>("min", 0.0);
      w.max = t->get_or<double>("max", 1.0);
      t->require(std::isfinite(w.min) && std::isfinite(w.max) && w.min < w.max, "max",
                 "must be above min (both finite)");
    }
    t->finish();
  }
  io->finish();
}

void read_can(const ConfigTable& entry, VecuConfig& c, std::vector<ConfigTable>& tables) {
  tables = array_of_tables(entry, "can", entry.what());
  for (const ConfigTable& t : tables) {
    CanControllerSettings s;
    s.bus = t.get<std::string>("bus");
    for (const auto& other : c.can)
      if (other.bus == s.bus) t.fail("bus", fmt::format("'{}' has a controller of this vECU already", s.bus));
    s.layer = t.choice("layer", {"protocol", "driver"}, 0) == 0 ? CanControllerSettings::Layer::protocol
                                                                : CanControllerSettings::Layer::driver;
    const bool driver = s.layer == CanControllerSettings::Layer::driver;
    if (!driver && t.has("selector")) t.fail("selector", "only applies to layer = \"driver\"");
    s.selector =
        static_cast<CanControllerSettings::Selector>(t.choice("selector", {"any", "id", "highest", "lowest"}, 0));
    if (s.selector == CanControllerSettings::Selector::id) {
      s.selector_extended = t.get_or<bool>("selector_extended", false);
      s.selector_id = get_u32(t, "selector_id", 0, s.selector_extended ? 0x1FFF'FFFF : 0x7FF);
    } else if (t.has("selector_id")) {
      t.fail("selector_id", "only applies to selector = \"id\"");
    }
    t.mark_used("selector_extended");
    s.fifo = t.choice("queue", {"priority", "fifo"}, 0) == 1;
    s.queue_size = get_u32(t, "queue_size", 1, 1'000'000, 32);
    s.single_shot = t.get_or<bool>("single_shot", false);
    s.recovery_on_request = t.choice("recovery", {"automatic", "on-request"}, 0) == 1;
    t.finish();
    c.can.push_back(std::move(s));
  }
}

// full_resolution = true: every real signal of a PDU becomes its 64 double bits; the PDU's
// signals are then laid out one after the other from bit 0 (Intel), in the order written.
void apply_full_resolution(const ConfigTable& t, const PluginInterface& d, PduSettings& p) {
  std::uint32_t bit = 0;
  for (ComSignalSettings& s : p.signals) {
    if (d.ports[s.port].type == SignalType::real) {
      s.full_resolution = true;
      s.length = 64;
    }
    s.start_bit = bit;
    s.motorola = false;
    bit += s.length;
  }
  const std::uint32_t bytes = (bit + 7) / 8;
  const std::uint32_t limit = p.fd ? 64 : 8;
  if (bytes > limit)
    t.fail(fmt::format("with full_resolution its signals need {} bytes; a {} frame carries {}", bytes,
                       p.fd ? "CAN FD" : "classical CAN", limit));
  p.length = std::max(p.length, bytes);
}

std::uint32_t read_pdu_controller(const ConfigTable& t, const VecuConfig& c,
                                  const std::vector<std::string>& bus_names) {
  if (c.can.empty()) t.fail("needs a CAN controller: add a [[vecu.can]] with its bus");
  if (!t.has("bus") && c.can.size() == 1) return 0;
  const std::string bus = t.get<std::string>("bus");
  auto it = std::find(bus_names.begin(), bus_names.end(), bus);
  if (it == bus_names.end()) {
    std::string hint;
    if (auto near = closest_match(bus, bus_names)) hint = fmt::format("; did you mean '{}'?", *near);
    t.fail("bus", fmt::format("is '{}', which has no [[vecu.can]] of this vECU{}", bus, hint));
  }
  return static_cast<std::uint32_t>(it - bus_names.begin());
}

// A tx PDU has a transmission mode, an rx PDU a deadline: each refuses the other's keys.
void read_pdu_timing(const ConfigTable& t, PduSettings& p) {
  if (p.tx) {
    p.mode = static_cast<PduSettings::Mode>(t.choice("tx_mode", {"periodic", "on-change", "mixed"}, 0));
    if (p.mode != PduSettings::Mode::on_change) {
      p.period = t.get<Duration>("period");
      t.require(p.period > Duration{0}, "period", "must be positive");
    } else if (t.has("period")) {
      t.fail("period", "only applies to tx_mode = \"periodic\" or \"mixed\"");
    }
    p.offset = t.get_or<Duration>("offset", Duration{0});
    t.require(p.offset >= Duration{0}, "offset", "must not be negative");
    if (t.has("timeout")) t.fail("timeout", "only applies to direction = \"rx\" (deadline monitoring)");
  } else {
    for (const char* key : {"tx_mode", "period", "offset"})
      if (t.has(key)) t.fail(key, "only applies to direction = \"tx\"");
    p.timeout = t.get_or<Duration>("timeout", Duration{0});
    t.require(p.timeout >= Duration{0}, "timeout", "must not be negative (0: no deadline monitoring)");
  }
}

void read_signal_encoding(const ConfigTable& st, const PluginInterface::Port& declared, const std::string& port,
                          ComSignalSettings& s) {
  s.full_resolution = st.choice("encoding", {"scaled", "double"}, 0) == 1;
  if (s.full_resolution && declared.type != SignalType::real)
    st.fail("encoding", fmt::format("'double' needs a real port; '{}' is {}", port, to_string(declared.type)));
  if (s.full_resolution) {
    s.length = get_u32(st, "length", 64, 64, 64);
    for (const char* key : {"factor", "offset", "signed"})
      if (st.has(key)) st.fail(key, "does not apply to encoding = \"double\" (the raw value is the double)");
  } else {
    s.length = get_u32(st, "length", 1, 64);
    s.is_signed = st.get_or<bool>("signed", false);
    s.factor = st.get_or<double>("factor", 1.0);
    st.require(s.factor != 0.0 && std::isfinite(s.factor), "factor", "must be finite and non-zero");
    s.offset = st.get_or<double>("offset", 0.0);
  }
}

// `received`: the ports an rx PDU carries already, since a port can be received from one PDU only.
ComSignalSettings read_signal(const ConfigTable& st, const PluginInterface& d, VecuConfig& c, const PduSettings& p,
                              bool full_resolution, std::vector<bool>& received) {
  ComSignalSettings s;
  const std::string port = st.get<std::string>("port");
  const auto index = d.find_port(port);
  if (!index) {
    std::string hint;
    if (auto near = closest_match(port, PluginInterface::names(d.ports)))
      hint = fmt::format("; did you mean '{}'?", *near);
    st.fail("port", fmt::format("is '{}', which the plug-in does not declare{}", port, hint));
  }
  s.port = *index;
  const auto& declared = d.ports[s.port];
  if (p.tx != (declared.direction == PortDirection::output))
    st.fail("port", fmt::format("'{}' is an {} port; a PDU with direction = \"{}\" carries {}", port,
                                declared.direction == PortDirection::output ? "output" : "input", p.tx ? "tx" : "rx",
                                p.tx ? "outputs" : "inputs"));
  if (!p.tx && received[s.port]) st.fail("port", fmt::format("'{}' is received in another PDU already", port));
  received[s.port] = received[s.port] || !p.tx;
  if (c.ports[s.port].kind != PortWiring::Kind::signal && c.ports[s.port].kind != PortWiring::Kind::com)
    st.fail("port", fmt::format("'{}' is an I/O channel ([vecu.io]) and cannot also be a Com signal", port));
  c.ports[s.port].kind = PortWiring::Kind::com;
  read_signal_encoding(st, declared, port, s);
  s.start_bit = full_resolution && !st.has("start_bit") ? 0 : get_u32(st, "start_bit", 0, 511);
  s.motorola = st.choice("byte_order", {"intel", "motorola"}, 0) == 1;
  if (p.tx && st.has("timeout_value")) st.fail("timeout_value", "only applies to received signals");
  if (!p.tx && st.has("timeout_value")) {
    if (p.timeout == Duration{0}) st.fail("timeout_value", "needs a timeout on its PDU");
    s.substitute = read_typed(st, "timeout_value", declared.type);
  }
  st.mark_used("timeout_value");
  st.finish();
  return s;
}

// Each signal inside the payload, no two sharing a bit. `signal_tables[i]` is where
// p.signals[i] is written.
void check_signal_layouts(const PduSettings& p, const std::vector<ConfigTable>& signal_tables) {
  std::vector<std::uint8_t> used(p.length, 0);
  for (std::size_t i = 0; i < p.signals.size(); ++i) {
    const ComSignalSettings& s = p.signals[i];
    ::vecu::com::SignalLayout layout;
    layout.start_bit = s.start_bit;
    layout.length = s.length;
    layout.order = s.motorola ? ::vecu::com::ByteOrder::motorola : ::vecu::com::ByteOrder::intel;
    layout.is_signed = s.is_signed;
    layout.factor = s.factor;
    layout.offset = s.offset;
    layout.encoding = s.full_resolution ? ::vecu::com::Encoding::full_resolution : ::vecu::com::Encoding::scaled;
    if (const std::string why = ::vecu::com::check(layout, p.length); !why.empty())
      signal_tables[i].fail("start_bit", why);
    std::vector<std::uint8_t> mine(p.length, 0);
    ::vecu::com::insert_raw(mine, layout, ~std::uint64_t{0});
    for (std::size_t k = 0; k < mine.size(); ++k) {
      if ((mine[k] & used[k]) != 0) signal_tables[i].fail("start_bit", "overlaps another signal of the PDU");
      used[k] = static_cast<std::uint8_t>(used[k] | mine[k]);
    }
  }
}

PduSettings read_pdu(const ConfigTable& t, const PluginInterface& d, VecuConfig& c, bool full_resolution,
                     const std::vector<std::string>& bus_names, std::vector<bool>& received) {
  PduSettings p;
  p.name = t.get<std::string>("name");
  for (const auto& other : c.pdus)
    if (other.name == p.name) t.fail("name", fmt::format("'{}' is the name of another PDU of this vECU", p.name));
  p.controller = read_pdu_controller(t, c, bus_names);
  p.extended = t.get_or<bool>("extended", false);
  p.id = get_u32(t, "id", 0, p.extended ? 0x1FFF'FFFF : 0x7FF);
  p.fd = t.get_or<bool>("fd", false);
  p.brs = t.get_or<bool>("brs", false);
  t.require(!p.brs || p.fd, "brs", "needs fd = true");
  p.tx = t.choice("direction", {"tx", "rx"}) == 0;
  p.length = get_u32(t, "length", 0, p.fd ? 64 : 8, 8);
  read_pdu_timing(t, p);

  const auto signals = array_of_tables(t, "signals", t.what());
  if (signals.empty()) t.fail("signals", "must list at least one signal: signals = [{ port = \"...\", ... }]");
  for (const ConfigTable& st : signals) p.signals.push_back(read_signal(st, d, c, p, full_resolution, received));
  if (full_resolution) apply_full_resolution(t, d, p);
  check_signal_layouts(p, signals);
  t.finish();
  return p;
}

// Identifiers are compared last, so that each PDU's own errors come first.
void check_pdu_identifiers(const VecuConfig& c, const std::vector<ConfigTable>& tables) {
  for (std::size_t i = 0; i < c.pdus.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (c.pdus[i].tx == c.pdus[j].tx && c.pdus[i].controller == c.pdus[j].controller &&
          c.pdus[i].id == c.pdus[j].id && c.pdus[i].extended == c.pdus[j].extended)
        tables[i].fail("id", fmt::format("0x{:X} is the identifier of PDU '{}' on the same bus and direction",
                                         c.pdus[i].id, c.pdus[j].name));
}

void read_pdus(const ConfigTable& entry, const PluginInterface& d, VecuConfig& c, bool full_resolution,
               std::vector<ConfigTable>& tables) {
  tables = array_of_tables(entry, "pdu", entry.what());
  std::vector<bool> received(d.ports.size(), false);
  std::vector<std::string> bus_names;
  for (const auto& s : c.can) bus_names.push_back(s.bus);
  for (const ConfigTable& t : tables) {
    PduSettings p = read_pdu(t, d, c, full_resolution, bus_names, received);
    c.pdus.push_back(std::move(p));
  }
  check_pdu_identifiers(c, tables);
}

}  // namespace

VecuConfig read_vecu_config_with(const ConfigTable& entry, const PluginInterface& d,
                                 std::vector<ConfigTable>& can_tables, std::vector<ConfigTable>& pdu_tables) {
  VecuConfig c;
  c.name = entry.get<std::string>("name");
  entry.mark_used("plugin");
  const std::int64_t category = entry.get_or<std::int64_t>("category", 1);
  entry.require(category == 1 || category == 2, "category",
                "must be 1 (direct signals) or 2 (Com, CAN and I/O channels)");
  c.category = static_cast<int>(category);
  read_params(entry, d, c);
  read_tasks(entry, d, c);
  read_runnables(entry, d, c);
  c.ports.assign(d.ports.size(), PortWiring{});
  if (c.category == 1) {
    for (const char* key : {"io", "can", "pdu", "full_resolution", "exact_values"}) {
      entry.mark_used(key);
      if (entry.has(key)) entry.fail(key, "only applies to category = 2 (in category 1 every port is a kernel signal)");
    }
    return c;
  }
  const bool full_resolution = entry.get_or<bool>("full_resolution", false);
  const bool exact_values = entry.get_or<bool>("exact_values", false);
  if (full_resolution && exact_values)
    entry.fail("exact_values", "excludes full_resolution (one changes the frames, the other keeps them as configured)");
  read_io(entry, d, c);
  read_can(entry, c, can_tables);
  read_pdus(entry, d, c, full_resolution, pdu_tables);
  // exact_values = true: every scaled real Com signal keeps its place and bits on the wire,
  // and its exact value travels beside the frame to receivers that have it set too.
  if (exact_values)
    for (PduSettings& p : c.pdus)
      for (ComSignalSettings& s : p.signals)
        if (!s.full_resolution && d.ports[s.port].type == SignalType::real) s.exact = true;
  return c;
}

VecuConfig read_vecu_config(const ConfigTable& entry, const PluginInterface& declared) {
  std::vector<ConfigTable> can, pdu;
  return read_vecu_config_with(entry, declared, can, pdu);
}

}  // namespace vecusim::vecu
