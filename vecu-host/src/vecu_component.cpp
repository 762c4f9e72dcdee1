#include "vecusim/vecu/vecu_component.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "can_attachment.hpp"
#include "host_state.hpp"
#include "vecu_fault_plan.hpp"
#include "vecusim/error.hpp"
#include "vecusim/vecu/task_scheduler.hpp"

namespace vecusim::vecu {
namespace {

std::uint32_t binding_of(PortWiring::Kind k) {
  switch (k) {
    case PortWiring::Kind::adc: return VECU_BIND_ADC;
    case PortWiring::Kind::dio: return VECU_BIND_DIO;
    case PortWiring::Kind::pwm: return VECU_BIND_PWM;
    case PortWiring::Kind::com: return VECU_BIND_COM;
    default: return VECU_BIND_SIGNAL;
  }
}

// The kernel's slot of a signal, for the plug-in to read and write directly. The store
// hands out its values only as a read-only span; its slots are not const objects and stay
// where they are once every port is declared (after configure), so writing through the
// pointer is well defined.
std::uint64_t* slot_of(SignalStore& store, SignalId id) {
  return const_cast<std::uint64_t*>(store.all_bits().data()) + id.index;
}

// The plug-in's create, its declarations going into host.declared; what went wrong, if
// anything (then `instance` is destroyed and null).
std::string create_instance(const Vecu_PluginApi& api, HostState& host, Vecu_Instance*& instance) {
  host.stage = HostState::Stage::create;
  const Vecu_Status status = api.create(&host_api(), host.handle(), &instance);
  host.stage = HostState::Stage::configured;
  std::string problem;
  if (status != VECU_OK) {
    const char* why = instance != nullptr ? api.last_error(instance) : nullptr;
    problem = fmt::format("create failed (status {}): {}", status,
                          why != nullptr && *why != '\0' ? why : host.declaration_error);
  } else if (instance == nullptr) {
    problem = "create returned no instance";
  } else if (!host.declaration_error.empty()) {
    problem = fmt::format("declared an invalid interface: {}", host.declaration_error);
  }
  if (!problem.empty()) {
    if (instance != nullptr) api.destroy(instance);
    instance = nullptr;
  }
  return problem;
}

// What a crashed vECU's CAN controllers call instead of its plug-in (CanAttachment calls no
// other function): frames to it and confirmations are dropped, it has nothing to send.
Vecu_Status drop_frame(Vecu_Instance*, std::uint32_t, const Vecu_CanFrame*, Vecu_TimeNs) { return VECU_OK; }
Vecu_Status nothing_to_send(Vecu_Instance*, std::uint32_t, const Vecu_CanSelector*, Vecu_CanFrame*, Vecu_TimeNs*,
                            std::uint32_t* available) {
  *available = 0;
  return VECU_OK;
}
const char* no_error(Vecu_Instance*) { return ""; }

const Vecu_PluginApi& crashed_api() noexcept {
  static const Vecu_PluginApi api = [] {
    Vecu_PluginApi a{};
    a.struct_size = sizeof(Vecu_PluginApi);
    a.abi_version = VECU_ABI_VERSION;
    a.rx_indication = &drop_frame;
    a.tx_confirmation = &drop_frame;
    a.get_next_message = &nothing_to_send;
    a.last_error = &no_error;
    return a;
  }();
  return api;
}

}  // namespace

VecuComponent::VecuComponent(std::string name, PluginLibrary library)
    : Component(name), library_(std::move(library)), host_(std::make_unique<HostState>(std::move(name))) {
  if (std::string problem = create_instance(library_.api(), *host_, instance_); !problem.empty())
    throw Error(errc::plugin_load, fmt::format("plug-in '{}': {}", library_.file().string(), problem));
}

VecuComponent::~VecuComponent() {
  if (instance_ != nullptr) library_.api().destroy(instance_);
}

const PluginInterface& VecuComponent::interface() const noexcept { return host_->declared; }
const std::vector<LogLine>& VecuComponent::log() const noexcept { return host_->log; }
std::uint64_t VecuComponent::log_count() const noexcept { return host_->log_count; }

std::string VecuComponent::kind() const {
  return fmt::format("vecu ({} {}, category {})", library_.name(), library_.version(), config_.category);
}

void VecuComponent::set_config(VecuConfig config) {
  config_ = std::move(config);
  const PluginInterface& d = host_->declared;
  std::vector<TaskScheduler::Task> tasks;
  for (std::uint32_t t = 0; t < d.tasks.size(); ++t) {
    TaskScheduler::Task task{d.tasks[t].name, config_.tasks.at(t), {}};
    for (std::uint32_t r : d.tasks[t].runnables) task.runnables.push_back(config_.runnables.at(r));
    tasks.push_back(std::move(task));
  }
  std::vector<std::uint32_t> alarm_tasks;
  for (const auto& a : d.alarms) alarm_tasks.push_back(a.task);
  scheduler_ = std::make_unique<TaskScheduler>(std::move(tasks), std::move(alarm_tasks));
  scheduler_->bind(library_.api(), instance_);
  host_->scheduler = scheduler_.get();

  controllers_.clear();
  host_->controllers.clear();
  for (std::uint32_t c = 0; c < config_.can.size(); ++c) {
    controllers_.push_back(std::make_unique<CanAttachment>(*host_, c, config_.can[c]));
    controllers_.back()->bind(library_.api(), instance_);
    host_->controllers.push_back(controllers_.back().get());
  }
}

void VecuComponent::attach(std::uint32_t controller, bus::CanBusComponent& bus,
                           std::shared_ptr<ExactValueStore> exact_values) {
  std::vector<bus::CanId> accepted;
  for (const PduSettings& p : config_.pdus)
    if (!p.tx && p.controller == controller) accepted.push_back({p.id, p.extended});
  controllers_.at(controller)->attach(bus, accepted, std::move(exact_values));
}

const ExactValueStore* VecuComponent::exact_values(std::uint32_t controller) const {
  return controllers_.at(controller)->exact_values();
}

void VecuComponent::configure(ComponentContext& ctx) {
  if (!scheduler_) throw Error(errc::model_failed, "vECU has no configuration (set_config)");
  const PluginInterface& d = host_->declared;
  host_->signals.assign(d.ports.size(), SignalId{});
  for (std::uint32_t i = 0; i < d.ports.size(); ++i) {
    if (config_.ports.at(i).kind == PortWiring::Kind::com) continue;
    const auto& p = d.ports[i];
    host_->signals[i] = ctx.add_port(p.name, p.type, p.direction, p.initial, p.unit);
  }
}

void VecuComponent::initialize(ComponentContext& ctx) {
  host_->ctx = &ctx;
  host_->stage = HostState::Stage::initializing;
  for (std::size_t i = 0; i < host_->random_names.size(); ++i)
    if (host_->random[i] == nullptr) host_->random[i] = &ctx.random(host_->random_names[i]);
  init_plugin(ctx);

  if (ctx.signals().coupling() == Coupling::gauss_seidel) {
    std::vector<SignalId> outputs;
    for (std::uint32_t i = 0; i < host_->declared.ports.size(); ++i)
      if (host_->signals[i].valid() && host_->declared.ports[i].direction == PortDirection::output)
        outputs.push_back(host_->signals[i]);
    scheduler_->propagate_outputs(ctx.signals(), std::move(outputs));
  }
  // A stream of the OS's own: plug-in stream names are identifiers, so "os.*" cannot clash.
  RandomStream* execution = config_.has_execution_times() ? &ctx.random("os.execution_time") : nullptr;
  scheduler_->start(ctx, execution);
  host_->stage = HostState::Stage::running;
}

void VecuComponent::init_plugin(ComponentContext& ctx) {
  const PluginInterface& d = host_->declared;
  const bool staged = config_.has_execution_times();

  std::vector<Vecu_PortBinding> ports(d.ports.size());
  for (std::uint32_t i = 0; i < d.ports.size(); ++i) {
    const PortWiring& w = config_.ports.at(i);
    Vecu_PortBinding& b = ports[i];
    b.struct_size = sizeof(Vecu_PortBinding);
    b.kind = binding_of(w.kind);
    b.slot = host_->signals[i].valid() ? slot_of(ctx.signals(), host_->signals[i]) : nullptr;
    b.staged = staged && d.ports[i].direction == PortDirection::output ? 1u : 0u;
    b.io_bits = w.bits;
    b.io_min = w.min;
    b.io_max = w.max;
  }

  std::vector<Vecu_CanController> controllers;
  for (const auto& c : controllers_) {
    const CanControllerSettings& s = c->settings();
    controllers.push_back(
        {sizeof(Vecu_CanController),
         s.layer == CanControllerSettings::Layer::driver ? VECU_CAN_LAYER_DRIVER : VECU_CAN_LAYER_PROTOCOL,
         c->bus_is_fd() ? 1u : 0u, s.queue_size, s.fifo ? VECU_QUEUE_FIFO : VECU_QUEUE_PRIORITY, 0, s.bus.c_str()});
  }

  std::vector<Vecu_ComPdu> pdus;
  std::vector<Vecu_ComSignal> signals;
  for (std::uint32_t i = 0; i < config_.pdus.size(); ++i) {
    const PduSettings& p = config_.pdus[i];
    Vecu_ComPdu c{};
    c.struct_size = sizeof(Vecu_ComPdu);
    c.controller = p.controller;
    c.can_id = p.id;
    c.can_flags = (p.extended ? VECU_CAN_EXTENDED : 0u) | (p.fd ? VECU_CAN_FD : 0u) | (p.brs ? VECU_CAN_BRS : 0u);
    c.length = p.length;
    c.direction = p.tx ? VECU_COM_TX : VECU_COM_RX;
    c.tx_mode = p.mode == PduSettings::Mode::periodic    ? VECU_TX_PERIODIC
                : p.mode == PduSettings::Mode::on_change ? VECU_TX_ON_CHANGE
                                                         : VECU_TX_MIXED;
    c.name = p.name.c_str();
    c.period = p.period.count();
    c.offset = p.offset.count();
    c.timeout = p.timeout.count();
    pdus.push_back(c);
    for (const ComSignalSettings& s : p.signals) {
      Vecu_ComSignal g{};
      g.struct_size = sizeof(Vecu_ComSignal);
      g.pdu = i;
      g.port = s.port;
      g.encoding = s.full_resolution ? VECU_ENCODING_DOUBLE
                   : s.exact         ? VECU_ENCODING_SCALED_EXACT
                                     : VECU_ENCODING_SCALED;
      g.start_bit = s.start_bit;
      g.bit_length = s.length;
      g.byte_order = s.motorola ? VECU_ORDER_MOTOROLA : VECU_ORDER_INTEL;
      g.is_signed = s.is_signed ? 1u : 0u;
      g.factor = s.factor;
      g.offset = s.offset;
      g.has_substitute = s.substitute ? 1u : 0u;
      g.substitute_bits = s.substitute.value_or(0);
      signals.push_back(g);
    }
  }

  Vecu_InitArgs args{};
  args.struct_size = sizeof(Vecu_InitArgs);
  args.port_count = static_cast<std::uint32_t>(ports.size());
  args.ports = ports.data();
  args.param_count = static_cast<std::uint32_t>(config_.params.size());
  args.params = config_.params.data();
  args.controller_count = static_cast<std::uint32_t>(controllers.size());
  args.controllers = controllers.data();
  args.pdu_count = static_cast<std::uint32_t>(pdus.size());
  args.pdus = pdus.data();
  args.signal_count = static_cast<std::uint32_t>(signals.size());
  args.signals = signals.data();

  const Vecu_Status status = library_.api().init(instance_, &args);
  if (status != VECU_OK) {
    const char* why = library_.api().last_error(instance_);
    throw Error(errc::model_failed,
                fmt::format("init of plug-in '{}' failed: {}", library_.name(),
                            why != nullptr && *why != '\0' ? why : fmt::format("status {}", status)));
  }
}

VecuFaultPlan& VecuComponent::faults() {
  if (!scheduler_) throw Error(errc::model_failed, "vECU has no configuration (set_config)");
  if (!faults_) {
    faults_ = std::make_unique<VecuFaultPlan>(*this, *scheduler_);
    scheduler_->set_faults(*faults_);
  }
  return *faults_;
}

void VecuComponent::stop_code() {
  scheduler_->stop();
  for (const auto& c : controllers_) c->bind(crashed_api(), nullptr);
  host_->ctx->trace("crashed: its code stopped");
}

void VecuComponent::recreate(std::optional<PluginLibrary> library) {
  ComponentContext& ctx = *host_->ctx;
  scheduler_->stop();
  library_.api().destroy(instance_);
  instance_ = nullptr;
  if (library) library_ = std::move(*library);  // after the destroy: the old copy goes now

  const PluginInterface declared = std::move(host_->declared);
  host_->declared = {};
  host_->declaration_error.clear();
  std::string problem = create_instance(library_.api(), *host_, instance_);
  if (problem.empty() && !(host_->declared == declared)) {
    library_.api().destroy(instance_);
    instance_ = nullptr;
    problem = "the new instance declared another interface than the first";
  }
  host_->declared = declared;
  if (!problem.empty())
    throw Error(errc::model_failed, fmt::format("reset of plug-in '{}': {}", library_.name(), problem));

  scheduler_->bind(library_.api(), instance_);
  for (const auto& c : controllers_) c->bind(library_.api(), instance_);
  // The outputs start from their declared values, as at the start of the run, also for a
  // plug-in whose init does not write them.
  for (std::uint32_t i = 0; i < declared.ports.size(); ++i)
    if (host_->signals[i].valid() && declared.ports[i].direction == PortDirection::output)
      ctx.signals().write_bits(host_->signals[i], declared.ports[i].initial);
  host_->stage = HostState::Stage::initializing;
  scheduler_->begin_restart();
  init_plugin(ctx);
  scheduler_->end_restart();
  host_->stage = HostState::Stage::running;
  ctx.trace("reset: its plug-in was created and initialized again");
}

void VecuComponent::finish(ComponentContext& ctx) noexcept {
  if (host_->stage == HostState::Stage::done || instance_ == nullptr) return;
  const bool was_initialized = host_->stage == HostState::Stage::running;
  host_->stage = HostState::Stage::done;
  if (!was_initialized) return;
  if (library_.api().shutdown(instance_) != VECU_OK) {
    const char* why = library_.api().last_error(instance_);
    shutdown_error_ = why != nullptr && *why != '\0' ? why : "shutdown failed";
    try {
      ctx.fail_at_finish(fmt::format("vECU '{}' (plug-in '{}') at t={}: on_shutdown failed: {}", name(),
                                     library_.name(), format(ctx.now()), shutdown_error_));
    } catch (...) {
      // Out of memory for the message: the summary still has shutdown_error.
    }
  }
}

void VecuComponent::report(nlohmann::json& summary) const {
  nlohmann::json v;
  v["plugin"] = library_.name();
  v["version"] = library_.version();
  v["file"] = library_.file().string();
  v["category"] = config_.category;
  nlohmann::json tasks = nlohmann::json::array();
  const auto& stats = scheduler_->stats();
  for (std::size_t t = 0; t < stats.size(); ++t) {
    const TaskScheduler::Task& task = scheduler_->tasks()[t];
    nlohmann::json j;
    j["name"] = task.name;
    j["period_s"] = to_seconds(task.settings.period);
    j["offset_s"] = to_seconds(task.settings.offset);
    j["priority"] = task.settings.priority;
    j["activations"] = stats[t].activations;
    j["completions"] = stats[t].completions;
    j["overruns"] = stats[t].overruns;
    nlohmann::json times = nlohmann::json::array();
    for (TimePoint at : stats[t].overrun_times) times.push_back(to_seconds(at));
    j["overrun_times_s"] = times;
    j["max_response_s"] = to_seconds(stats[t].max_response);
    tasks.push_back(j);
  }
  v["tasks"] = tasks;
  v["overruns"] = scheduler_->overruns();
  nlohmann::json can = nlohmann::json::array();
  for (const auto& c : controllers_)
    can.push_back({{"bus", c->settings().bus},
                   {"layer", c->settings().layer == CanControllerSettings::Layer::driver ? "driver" : "protocol"},
                   {"frames_sent", c->frames_sent()},
                   {"frames_received", c->frames_received()},
                   {"frames_dropped", c->frames_dropped()}});
  v["can"] = can;
  v["log_lines"] = host_->log_count;
  nlohmann::json log = nlohmann::json::array();
  for (std::size_t i = 0; i < host_->log.size() && i < 100; ++i)
    log.push_back(
        {{"time_s", to_seconds(host_->log[i].time)}, {"level", host_->log[i].level}, {"text", host_->log[i].text}});
  v["log"] = log;
  if (!shutdown_error_.empty()) v["shutdown_error"] = shutdown_error_;
  if (faults_) faults_->report(v);
  summary["vecus"][name()] = v;
}

std::string VecuComponent::summary_text() const {
  std::uint64_t activations = 0;
  for (const auto& s : scheduler_->stats()) activations += s.activations;
  std::string text =
      fmt::format("{:<16} {} {} (category {}): {} task activations, {} overruns\n", "vecu " + name(), library_.name(),
                  library_.version(), config_.category, activations, scheduler_->overruns());
  for (std::size_t t = 0; t < scheduler_->stats().size(); ++t) {
    const auto& s = scheduler_->stats()[t];
    if (s.overruns > 0)
      text += fmt::format("{:<16}   task '{}' overran {} times, first at t={}\n", "", scheduler_->tasks()[t].name,
                          s.overruns, format(s.overrun_times.front()));
  }
  if (faults_) text += faults_->summary_text(fmt::format("{:<16}   ", ""));
  return text;
}

}  // namespace vecusim::vecu
