#include "vecusim/bus/can_bus_component.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "frame_log.hpp"
#include "vecusim/bus/bus_faults.hpp"
#include "vecusim/error.hpp"
#include "vecusim/results.hpp"
#include "scenario_lookup.hpp"

namespace vecusim::bus {
namespace {

using detail::id_text;
double ms(Duration d) { return static_cast<double>(d.count()) / 1e6; }
const char* to_string(StuffingMode m) {
  return m == StuffingMode::exact ? "exact" : m == StuffingMode::worst_case ? "worst-case" : "none";
}

}  // namespace

std::vector<RtaResult> analyse(const std::vector<DeclaredMessage>& messages, BitRates rates) {
  std::vector<RtaMessage> in;
  in.reserve(messages.size());
  for (const DeclaredMessage& d : messages) {
    const PeriodicMessage& m = d.message;
    const CanFrame f = m.frame(0);
    in.push_back({m.name, f, m.period, m.jitter, m.effective_deadline(), worst_case_transmission(f, rates)});
  }
  return davis_rta(in, bits_duration(1, rates.nominal));
}

CanBusComponent::CanBusComponent(BusComponentConfig config)
    : Component(config.bus.name),
      config_(std::move(config)),
      bus_(config_.bus),
      file_(std::make_shared<FrameLogFile>()) {
  for (const TrafficNodeConfig& node : config_.nodes) {
    generators_.push_back(std::make_unique<TrafficGenerator>(node, config_.bus.fd));
    generators_.back()->attach(bus_);
  }
}

CanBusComponent::~CanBusComponent() = default;

void CanBusComponent::configure(ComponentContext& ctx) {
  bus_.bind(ctx.kernel());
  kernel_ = &ctx.kernel();
  if (config_.stop_after_frames > 0) bus_.add_observer(FrameHandler::member<&CanBusComponent::check_stop>(this));
}

void CanBusComponent::check_stop(const Transmission&) {
  if (bus_.frames() >= config_.stop_after_frames) kernel_->stop();
}

void CanBusComponent::initialize(ComponentContext& ctx) {
  if (config_.frames_csv && ctx.results() != nullptr) {
    // One file for every bus that shares it; the first bus to start opens it.
    file_->open(*ctx.results());
    log_ = std::make_unique<FrameLog>(*file_, bus_);
    bus_.add_observer(FrameHandler::member<&FrameLog::on_frame>(log_.get()));
    bus_.medium().add_error_observer(ErrorHandler::member<&FrameLog::on_error>(log_.get()));
  }
  // The bus's traffic nodes start together: those that repeat share their release events.
  std::vector<TrafficSchedule::Node> nodes;
  for (auto& g : generators_) {
    RandomStream* jitter = nullptr;
    for (const PeriodicMessage& m : g->config().messages)
      if (m.jitter.count() > 0) jitter = &ctx.random(g->config().name + "/jitter");
    nodes.push_back({g.get(), ctx.kernel().add_owner(name() + "." + g->config().name), jitter});
  }
  if (!nodes.empty()) traffic_.start(ctx.kernel(), ctx.kernel().add_owner(name() + " traffic"), nodes);
  if (faults_) faults_->start(ctx.kernel());
}

BusFaults& CanBusComponent::faults() {
  if (!faults_) faults_ = std::make_unique<BusFaults>(*this);
  return *faults_;
}

void CanBusComponent::finish(ComponentContext& ctx) noexcept {
  end_ = ctx.now();
  if (file_->is_open()) file_->flush();
}

void CanBusComponent::share_frame_log(CanBusComponent& first) { file_ = first.file_; }

void CanBusComponent::declare_periodic(std::string sender, PeriodicMessage message) {
  declared_.push_back({std::move(sender), std::move(message)});
}

std::vector<DeclaredMessage> CanBusComponent::periodic_messages() const {
  std::vector<DeclaredMessage> out;
  for (const TrafficNodeConfig& node : config_.nodes)
    if (node.round_frames == 0)
      for (const PeriodicMessage& m : node.messages) out.push_back({node.name, m});
  out.insert(out.end(), declared_.begin(), declared_.end());
  return out;
}

std::vector<RtaResult> CanBusComponent::schedulability() const {
  return analyse(periodic_messages(), config_.bus.rates);
}

void CanBusComponent::report(nlohmann::json& summary) const {
  const BusConfig& c = config_.bus;
  nlohmann::json bus;
  bus["kind"] = c.fd ? "can-fd" : "can";
  bus["bitrate"] = c.rates.nominal;
  if (c.fd) bus["data_bitrate"] = c.rates.data_or_nominal();
  bus["timing"] = c.timing == BusTiming::exact ? "exact" : "ideal";
  bus["stuffing"] = to_string(c.stuffing);
  bus["frames"] = bus_.frames();
  bus["busy_s"] = to_seconds(bus_.busy_time());
  bus["load"] = bus_.statistics().load(end_.time_since_epoch());
  bus["dropped"] = bus_.dropped();

  const auto periodic = periodic_messages();
  const auto rta = analyse(periodic, c.rates);
  nlohmann::json ids = nlohmann::json::array();
  std::vector<std::string> misses;
  for (const IdStatistics& s : bus_.id_statistics()) {
    nlohmann::json j;
    j["id"] = id_text(s.id);
    j["extended"] = s.id.extended;
    j["frames"] = s.frames;
    j["dropped"] = s.dropped;
    j["overwritten"] = s.overwritten;
    if (s.frames > 0) {
      j["response_min_s"] = to_seconds(s.min_response);
      j["response_mean_s"] = to_seconds(s.mean_response());
      j["response_max_s"] = to_seconds(s.max_response);
      j["queueing_max_s"] = to_seconds(s.max_queueing);
    }
    for (std::size_t k = 0; k < periodic.size(); ++k) {
      if (periodic[k].message.id != s.id) continue;
      const RtaResult& r = rta[k];
      nlohmann::json a;
      a["sender"] = periodic[k].sender;
      a["period_s"] = to_seconds(periodic[k].message.period);
      a["deadline_s"] = to_seconds(r.deadline);
      a["wcrt_s"] = r.converged ? nlohmann::json(to_seconds(r.response)) : nlohmann::json(nullptr);
      a["schedulable"] = r.schedulable;
      const bool observed_miss = s.frames > 0 && s.max_response > r.deadline;
      a["observed_deadline_miss"] = observed_miss;
      if (r.converged && s.frames > 0)
        a["observed_over_wcrt"] = static_cast<double>(s.max_response.count()) / static_cast<double>(r.response.count());
      if (!r.schedulable || observed_miss) misses.push_back(id_text(s.id));
      j["rta"] = std::move(a);
    }
    ids.push_back(std::move(j));
  }
  bus["ids"] = std::move(ids);
  bus["deadline_misses"] = misses;
  // Only for a bus on which frames could fail (bus/README.md, "Error handling"): the summary
  // of every other bus stays as it was.
  const BusErrorCounts& errors = bus_.medium().error_counts();
  if (!errors.nodes.empty()) {
    nlohmann::json e;
    e["error_frames"] = errors.error_frames;
    e["busy_s"] = to_seconds(errors.busy);  // destroyed attempts; the bus's busy_s and load are the good frames'
    e["load"] =
        end_.time_since_epoch().count() > 0 ? to_seconds(errors.busy) / to_seconds(end_.time_since_epoch()) : 0.0;
    nlohmann::json by_kind;
    for (ErrorKind k : {ErrorKind::bit, ErrorKind::stuff, ErrorKind::crc, ErrorKind::form, ErrorKind::ack})
      by_kind[to_string(k)] = errors.by_kind[static_cast<int>(k)];
    e["by_kind"] = std::move(by_kind);
    e["silent_errors"] = errors.silent_errors;
    e["lost_deliveries"] = errors.dropped;
    e["delayed_deliveries"] = errors.delayed;
    nlohmann::json nodes;
    for (std::size_t i = 0; i < errors.nodes.size() && i < bus_.device_count(); ++i) {
      const NetworkInterface& d = const_cast<CanBus&>(bus_).device(NodeIndex{static_cast<std::uint32_t>(i)});
      const NodeErrorHistory& h = errors.nodes[i];
      auto at = [&](std::uint32_t count, TimePoint t) {
        return count > 0 ? nlohmann::json(to_seconds(t)) : nlohmann::json(nullptr);
      };
      nodes[d.name()] = {{"state", to_string(d.error_state())},
                         {"tec", d.transmit_error_count()},
                         {"rec", d.receive_error_count()},
                         {"max_tec", h.max_transmit_errors},
                         {"max_rec", h.max_receive_errors},
                         {"error_passive", h.error_passive},
                         {"first_error_passive_s", at(h.error_passive, h.first_error_passive)},
                         {"bus_off", h.bus_off},
                         {"first_bus_off_s", at(h.bus_off, h.first_bus_off)},
                         {"recovered", h.recovered},
                         {"last_recovered_s", at(h.recovered, h.last_recovered)},
                         {"abandoned_frames", d.controller().frames_abandoned()}};
    }
    e["nodes"] = std::move(nodes);
    bus["errors"] = std::move(e);
  }
  summary["buses"][name()] = std::move(bus);
}

std::string CanBusComponent::summary_text() const {
  const BusConfig& c = config_.bus;
  const double load = bus_.statistics().load(end_.time_since_epoch());
  std::string out = fmt::format(
      "bus '{}' ({}, {} kbit/s{}, {}): {} frames, load {:.1f} %, {} dropped\n", name(), c.fd ? "can-fd" : "can",
      c.rates.nominal / 1000, c.fd ? fmt::format(" / {} kbit/s", c.rates.data_or_nominal() / 1000) : "",
      c.timing == BusTiming::exact ? "exact" : "ideal", bus_.frames(), 100 * load, bus_.dropped());
  const auto periodic = periodic_messages();
  const auto rta = analyse(periodic, c.rates);
  out += fmt::format("  {:<12} {:>9} {:>28} {:>10} {:>10}\n", "id", "frames", "response min/mean/max [ms]", "WCRT [ms]",
                     "deadline");
  for (const IdStatistics& s : bus_.id_statistics()) {
    std::string wcrt = "-", deadline = "-";
    for (std::size_t k = 0; k < periodic.size(); ++k) {
      if (periodic[k].message.id != s.id) continue;
      wcrt = rta[k].converged ? fmt::format("{:.3f}", ms(rta[k].response)) : "unbounded";
      deadline = fmt::format("{:.3f}{}", ms(rta[k].deadline), rta[k].schedulable ? "" : " MISS");
    }
    const std::string resp = s.frames == 0 ? "-"
                                           : fmt::format("{:.3f} / {:.3f} / {:.3f}", ms(s.min_response),
                                                         ms(s.mean_response()), ms(s.max_response));
    out += fmt::format("  {:<12} {:>9} {:>28} {:>10} {:>10}{}\n", id_text(s.id), s.frames, resp, wcrt, deadline,
                       s.dropped ? fmt::format("  ({} dropped)", s.dropped) : "");
  }
  const BusErrorCounts& errors = bus_.medium().error_counts();
  if (errors.error_frames > 0 || errors.dropped > 0 || errors.delayed > 0 || errors.silent_errors > 0) {
    out += fmt::format("  errors: {} error frames (bit {}, stuff {}, crc {}, form {}, ack {}), {} lost, {} delayed\n",
                       errors.error_frames, errors.by_kind[0], errors.by_kind[1], errors.by_kind[2], errors.by_kind[3],
                       errors.by_kind[4], errors.dropped, errors.delayed);
    for (std::size_t i = 0; i < errors.nodes.size() && i < bus_.device_count(); ++i) {
      const NodeErrorHistory& h = errors.nodes[i];
      if (h.error_passive == 0 && h.bus_off == 0) continue;
      const NetworkInterface& d = const_cast<CanBus&>(bus_).device(NodeIndex{static_cast<std::uint32_t>(i)});
      out += fmt::format("  node '{}': error-passive {}x, bus-off {}x{}, now {} (TEC {}, REC {})\n", d.name(),
                         h.error_passive, h.bus_off,
                         h.bus_off > 0 ? fmt::format(" (first at {})", format(h.first_bus_off)) : "",
                         to_string(d.error_state()), d.transmit_error_count(), d.receive_error_count());
    }
  }
  return out;
}

}  // namespace vecusim::bus
