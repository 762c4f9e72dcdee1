#include "instance.hpp"

#include <climits>

#include "vecu/error.hpp"

namespace vecu::detail {
namespace {

constexpr const char* com_task_name = "Com_MainFunction";

std::string quoted(const char* s) { return std::string("'") + (s != nullptr ? s : "") + "'"; }

// The SDK keeps its records in declaration order and relies on the host numbering them so.
void expect_index(std::uint32_t index, std::size_t expected, const char* what) {
  if (index != expected)
    throw Error(VECU_E_STATE, std::string("the host numbered a ") + what + " " + std::to_string(index) + ", expected " +
                                  std::to_string(expected));
}

}  // namespace

void Instance::host_failed(Vecu_Status status, const std::string& what) const {
  const char* m = api_->last_error(host_);
  throw Error(status, what + ": " + (m != nullptr && *m != '\0' ? m : "refused by the host"));
}

void Instance::set_error(std::string message) noexcept {
  try {
    last_error_ = std::move(message);
  } catch (...) {
    last_error_.clear();  // out of memory: an empty message is all that is left
  }
}

// ---- declarations ----------------------------------------------------------------------------

std::uint32_t Instance::add_port(PortBase& port, const char* name, std::uint32_t type, std::uint32_t direction,
                                 std::uint64_t initial, const char* unit) {
  if (!declaring_)
    throw Error(VECU_E_STATE, "port " + quoted(name) + " declared outside the application's constructor");
  const Vecu_PortDecl decl{sizeof(Vecu_PortDecl), type, direction, 0, name, unit, initial};
  std::uint32_t index = 0;
  check(api_->declare_port(host_, &decl, &index), "port " + quoted(name));
  expect_index(index, ports_.size(), "port");
  PortRecord record;
  record.port = &port;
  record.name = name;
  record.type = type;
  record.direction = direction;
  ports_.push_back(std::move(record));
  port.local_ = initial;
  port.slot_ = &port.local_;
  port.index_ = index;
  return index;
}

std::uint32_t Instance::add_param(ParameterBase& param, const char* name, std::uint32_t type,
                                  std::uint64_t default_bits, const char* description) {
  if (!declaring_)
    throw Error(VECU_E_STATE, "parameter " + quoted(name) + " declared outside the application's constructor");
  const Vecu_ParamDecl decl{sizeof(Vecu_ParamDecl), type, name, description, default_bits};
  std::uint32_t index = 0;
  check(api_->declare_param(host_, &decl, &index), "parameter " + quoted(name));
  expect_index(index, params_.size(), "parameter");
  params_.push_back(&param);
  param.bits_ = default_bits;
  param.index_ = index;
  return index;
}

std::uint32_t Instance::add_task(const char* name, Duration period, Duration offset, std::int32_t priority) {
  if (!declaring_)
    throw Error(VECU_E_STATE, "task " + quoted(name) + " declared outside the application's constructor");
  const Vecu_TaskDecl decl{sizeof(Vecu_TaskDecl), priority, name, to_abi(period), to_abi(offset)};
  std::uint32_t index = 0;
  check(api_->declare_task(host_, &decl, &index), "task " + quoted(name));
  expect_index(index, tasks_.size(), "task");
  tasks_.push_back({name, {}, {}, {}});
  return index;
}

std::uint32_t Instance::add_runnable(std::uint32_t task, const char* name, Application* object,
                                     void (Application::*function)()) {
  if (!declaring_)
    throw Error(VECU_E_STATE, "runnable " + quoted(name) + " declared outside the application's constructor");
  if (task >= tasks_.size())
    throw Error(VECU_E_PARAM, "runnable " + quoted(name) + " names a task that does not exist");
  const Vecu_RunnableDecl decl{sizeof(Vecu_RunnableDecl), task, name};
  std::uint32_t index = 0;
  check(api_->declare_runnable(host_, &decl, &index), "runnable " + quoted(name));
  expect_index(index, runnable_count_, "runnable");
  tasks_[task].calls.push_back({object, function});
  tasks_[task].runnable_names.emplace_back(name);
  ++runnable_count_;
  return index;
}

std::uint32_t Instance::add_alarm(const char* name, std::uint32_t task) {
  if (!declaring_)
    throw Error(VECU_E_STATE, "alarm " + quoted(name) + " declared outside the application's constructor");
  const Vecu_AlarmDecl decl{sizeof(Vecu_AlarmDecl), task, name};
  std::uint32_t index = 0;
  check(api_->declare_alarm(host_, &decl, &index), "alarm " + quoted(name));
  return index;
}

std::uint32_t Instance::add_random_stream(const char* name) {
  std::uint32_t index = 0;
  check(api_->random_stream(host_, name, &index), "random stream " + quoted(name));
  return index;
}

// ---- host services ---------------------------------------------------------------------------

Duration Instance::now() const { return from_abi(api_->get_time(host_)); }

void Instance::log(LogLevel level, std::string_view message) const {
  const std::string text(message);
  api_->log(host_, static_cast<std::uint32_t>(level), text.c_str());
}

void Instance::activate_task(std::uint32_t task) { check(api_->activate_task(host_, task), "activate task"); }

void Instance::set_alarm(std::uint32_t alarm, Duration offset, Duration cycle) {
  check(api_->set_rel_alarm(host_, alarm, to_abi(offset), to_abi(cycle)), "set alarm");
}

void Instance::cancel_alarm(std::uint32_t alarm) { check(api_->cancel_alarm(host_, alarm), "cancel alarm"); }

std::uint64_t Instance::random_next(std::uint32_t stream) { return api_->random_u64(host_, stream); }
double Instance::random_uniform(std::uint32_t stream) { return api_->random_uniform(host_, stream); }
double Instance::random_normal(std::uint32_t stream, double mean, double stddev) {
  return api_->random_normal(host_, stream, mean, stddev);
}

// ---- lifecycle -------------------------------------------------------------------------------

void Instance::create(Factory factory) {
  Context context(*this);
  declaring_ = true;
  app_ = factory(context);
  // Com's main function is a task of the instance: the lowest priority, activated by its
  // alarm once init knows the Com configuration.
  com_task_ = add_task(com_task_name, Duration{0}, Duration{0}, INT32_MIN);
  com_alarm_ = add_alarm(com_task_name, com_task_);
  declaring_ = false;
}

void Instance::bind_ports(const Vecu_InitArgs& args) {
  adc_inputs_.clear();
  deferred_outputs_.clear();
  staged_outputs_.clear();
  for (std::uint32_t i = 0; i < ports_.size(); ++i) {
    const Vecu_PortBinding& b = args.ports[i];
    PortRecord& p = ports_[i];
    if (b.struct_size < sizeof(Vecu_PortBinding))
      throw Error(VECU_E_PARAM, "init: the binding of port '" + p.name + "' is smaller than this SDK's");
    if (b.kind > VECU_BIND_PWM) throw Error(VECU_E_PARAM, "init: port '" + p.name + "' has an unknown binding");
    if (b.kind != VECU_BIND_COM && b.slot == nullptr)
      throw Error(VECU_E_PARAM, "init: port '" + p.name + "' is bound to a signal without a slot");
    const bool input = p.direction == VECU_DIR_INPUT;
    if ((b.kind == VECU_BIND_ADC && !input) || (b.kind == VECU_BIND_PWM && input))
      throw Error(VECU_E_PARAM, "init: port '" + p.name + "': ADC channels are inputs, PWM channels outputs");
    p.kind = b.kind;
    p.kernel_slot = b.slot;
    p.io = {b.io_bits, b.io_min, b.io_max};
    PortBase& port = *p.port;
    port.slot_ = &port.local_;
    if (input) {
      if (b.kind == VECU_BIND_SIGNAL || b.kind == VECU_BIND_DIO) port.slot_ = b.slot;
      if (b.kind == VECU_BIND_ADC) {
        adc_inputs_.push_back(i);
        port.local_ = to_bits(p.io.quantize(from_bits<double>(*b.slot)));
      }
      continue;
    }
    if (b.kind == VECU_BIND_COM) p.published = port.local_;
    if (b.kind != VECU_BIND_COM)
      *b.slot = b.kind == VECU_BIND_PWM ? to_bits(p.io.quantize(from_bits<double>(port.local_))) : port.local_;
    if (b.staged != 0)
      staged_outputs_.push_back(i);
    else if (b.kind == VECU_BIND_SIGNAL || b.kind == VECU_BIND_DIO)
      port.slot_ = b.slot;
    else
      deferred_outputs_.push_back(i);
  }
  before_.assign(staged_outputs_.size(), 0);
  for (TaskRecord& t : tasks_) {
    t.pending.clear();
    t.pending.reserve(staged_outputs_.size());
  }
}

void Instance::init(const Vecu_InitArgs& args) {
  if (args.struct_size < sizeof(Vecu_InitArgs))
    throw Error(VECU_E_PARAM, "init: the arguments are smaller than this SDK's");
  if (args.port_count != ports_.size() || args.param_count != params_.size())
    throw Error(VECU_E_PARAM, "init: " + std::to_string(args.port_count) + " ports and " +
                                  std::to_string(args.param_count) + " parameters bound, " +
                                  std::to_string(ports_.size()) + " and " + std::to_string(params_.size()) +
                                  " declared");
  for (std::uint32_t i = 0; i < params_.size(); ++i) params_[i]->bits_ = args.params[i];
  bind_ports(args);

  can_.init(api_, host_, {args.controllers, args.controller_count});
  std::vector<ComPortLink> links(ports_.size());
  for (std::size_t i = 0; i < ports_.size(); ++i) {
    PortRecord& p = ports_[i];
    links[i] = {p.name, p.type, p.direction, p.kind == VECU_BIND_COM, &p.port->local_, &p.published};
  }
  com_.init(args, links, can_, *app_);
  if (com_.main_period() > Duration{0}) set_alarm(com_alarm_, Duration{0}, com_.main_period());
  plain_tasks_ = adc_inputs_.empty() && staged_outputs_.empty() && deferred_outputs_.empty() && !com_.has_on_change();
  initialized_ = true;
  app_->on_init();
}

void Instance::run_calls(TaskRecord& t) {
  // Pointers held locally: the loop reloads nothing between calls.
  const Call* const begin = t.calls.data();
  const Call* const end = begin + t.calls.size();
  const Call* call = begin;
  try {
    for (; call != end; ++call) (call->object->*call->function)();
  } catch (const std::exception& e) {
    throw Error(VECU_E_FAILED, "runnable '" + t.runnable_names[call - begin] + "' threw: " + e.what());
  } catch (...) {
    throw Error(VECU_E_FAILED,
                "runnable '" + t.runnable_names[call - begin] + "' threw something that is not a std::exception");
  }
}

void Instance::start_task(std::uint32_t task) {
  if (!initialized_) throw Error(VECU_E_STATE, "start_task before init");
  if (task >= tasks_.size()) throw Error(VECU_E_PARAM, "start_task: no task #" + std::to_string(task));
  TaskRecord& t = tasks_[task];
  for (std::uint32_t i : adc_inputs_) {
    PortRecord& p = ports_[i];
    p.port->local_ = to_bits(p.io.quantize(from_bits<double>(*p.kernel_slot)));
  }
  if (task == com_task_) {
    com_.main_function(now());
    return;
  }
  if (staged_outputs_.empty()) {
    run_calls(t);
    return;
  }
  for (std::size_t k = 0; k < staged_outputs_.size(); ++k) before_[k] = ports_[staged_outputs_[k]].port->local_;
  run_calls(t);
  for (std::size_t k = 0; k < staged_outputs_.size(); ++k) {
    const std::uint64_t bits = ports_[staged_outputs_[k]].port->local_;
    if (bits != before_[k]) t.pending.emplace_back(staged_outputs_[k], bits);
  }
}

void Instance::publish(PortRecord& p, std::uint64_t bits) noexcept {
  switch (p.kind) {
    case VECU_BIND_COM: p.published = bits; break;
    case VECU_BIND_PWM: *p.kernel_slot = to_bits(p.io.quantize(from_bits<double>(bits))); break;
    default: *p.kernel_slot = bits; break;
  }
}

void Instance::end_task(std::uint32_t task) {
  if (task >= tasks_.size()) throw Error(VECU_E_PARAM, "end_task: no task #" + std::to_string(task));
  TaskRecord& t = tasks_[task];
  for (const auto& [port, bits] : t.pending) publish(ports_[port], bits);
  t.pending.clear();
  for (std::uint32_t i : deferred_outputs_) publish(ports_[i], ports_[i].port->local_);
  if (com_.has_on_change()) com_.after_task(now());
}

void Instance::run_task(std::uint32_t task) {
  if (plain_tasks_ && initialized_ && task < tasks_.size() && task != com_task_) {
    run_calls(tasks_[task]);
    return;
  }
  start_task(task);
  end_task(task);
}

void Instance::rx_indication(std::uint32_t controller, const Vecu_CanFrame& frame, Duration time) {
  if (controller >= can_.controller_count())
    throw Error(VECU_E_PARAM, "rx_indication: no controller #" + std::to_string(controller));
  com_.rx_indication(controller, frame, time);
}

void Instance::tx_confirmation(std::uint32_t controller, const Vecu_CanFrame& frame) {
  if (controller >= can_.controller_count())
    throw Error(VECU_E_PARAM, "tx_confirmation: no controller #" + std::to_string(controller));
  com_.tx_confirmation(controller, frame);
}

void Instance::can_error_state_changed(std::uint32_t controller, const Vecu_CanErrorState& state, Duration /*time*/) {
  if (controller >= can_.controller_count())
    throw Error(VECU_E_PARAM, "can_error_state_changed: no controller #" + std::to_string(controller));
  app_->on_can_state(controller, {static_cast<CanState>(state.state), state.transmit_errors, state.receive_errors});
}

CanControllerState Instance::can_state(std::uint32_t controller) const {
  if (controller >= can_.controller_count())
    throw Error(VECU_E_PARAM, "can_state: no controller #" + std::to_string(controller));
  if (api_->struct_size < sizeof(Vecu_HostApi) || api_->can_get_error_state == nullptr)
    throw Error(VECU_E_UNSUPPORTED, "can_state: the host does not report CAN controller states");
  Vecu_CanErrorState s{sizeof(Vecu_CanErrorState), 0, 0, 0};
  check(api_->can_get_error_state(host_, controller, &s), "can_state");
  return {static_cast<CanState>(s.state), s.transmit_errors, s.receive_errors};
}

void Instance::request_can_recovery(std::uint32_t controller) {
  if (controller >= can_.controller_count())
    throw Error(VECU_E_PARAM, "request_can_recovery: no controller #" + std::to_string(controller));
  if (api_->struct_size < sizeof(Vecu_HostApi) || api_->can_request_recovery == nullptr)
    throw Error(VECU_E_UNSUPPORTED, "request_can_recovery: the host cannot recover CAN controllers");
  check(api_->can_request_recovery(host_, controller), "request_can_recovery");
}

bool Instance::next_message(std::uint32_t controller, const Vecu_CanSelector& selector, Vecu_CanFrame& frame,
                            Duration& queued) {
  return can_.next_message(controller, selector, frame, queued);
}

void Instance::shutdown() {
  if (app_ && initialized_) app_->on_shutdown();
  initialized_ = false;
}

}  // namespace vecu::detail
