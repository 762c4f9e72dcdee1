// The host API table: C functions a plug-in calls, each forwarding to the instance's
// HostState. None of them lets an exception out; a refusal returns a status and leaves its
// reason for last_error.
#include <algorithm>
#include <cctype>
#include <exception>

#include <fmt/format.h>

#include "can_attachment.hpp"
#include "host_state.hpp"
#include "vecusim/vecu/task_scheduler.hpp"

namespace vecusim::vecu {
namespace {

HostState* state_of(Vecu_Host* host) noexcept { return host != nullptr ? host->state : nullptr; }

// Runs `f` (which returns a status, or throws), turning exceptions into VECU_E_PARAM.
template <class F>
Vecu_Status guarded(Vecu_Host* host, F&& f) noexcept {
  HostState* s = state_of(host);
  if (s == nullptr) return VECU_E_PARAM;
  try {
    return f(*s);
  } catch (const std::exception& e) {
    try {
      s->last_error = e.what();
    } catch (...) {
    }
    return VECU_E_PARAM;
  } catch (...) {
    return VECU_E_PARAM;
  }
}

Vecu_Status refuse(HostState& s, Vecu_Status status, std::string why) {
  s.last_error = std::move(why);
  return status;
}

// A declaration that is wrong refuses the whole plug-in later; the first reason is kept.
Vecu_Status refuse_declaration(HostState& s, std::string why) {
  if (s.declaration_error.empty()) s.declaration_error = why;
  return refuse(s, VECU_E_PARAM, std::move(why));
}

bool is_identifier(const char* name) {
  if (name == nullptr || *name == '\0') return false;
  if (!(std::isalpha(static_cast<unsigned char>(*name)) || *name == '_')) return false;
  for (const char* c = name; *c != '\0'; ++c)
    if (!(std::isalnum(static_cast<unsigned char>(*c)) || *c == '_')) return false;
  return true;
}

std::optional<SignalType> type_of(std::uint32_t code) {
  switch (code) {
    case VECU_TYPE_REAL: return SignalType::real;
    case VECU_TYPE_INTEGER: return SignalType::integer;
    case VECU_TYPE_BOOLEAN: return SignalType::boolean;
    default: return std::nullopt;
  }
}

// The checks every declaration shares: the stage, the struct, a valid and unique name.
template <class Decl, class Items>
std::optional<Vecu_Status> check_declaration(HostState& s, const Decl* d, const char* what, const Items& items) {
  if (s.stage != HostState::Stage::create)
    return refuse(s, VECU_E_STATE, fmt::format("declare_{}: declarations are only allowed during create", what));
  if (d == nullptr || d->struct_size < sizeof(Decl))
    return refuse_declaration(
        s, fmt::format("declare_{}: missing declaration or struct_size smaller than {} bytes", what, sizeof(Decl)));
  if (!is_identifier(d->name))
    return refuse_declaration(s, fmt::format("declare_{}: name '{}' is not an identifier (letters, digits, '_')", what,
                                             d->name != nullptr ? d->name : ""));
  for (const auto& item : items)
    if (item.name == d->name)
      return refuse_declaration(s, fmt::format("{} name '{}' is declared twice", what, d->name));
  return std::nullopt;
}

Vecu_Status declare_param(Vecu_Host* host, const Vecu_ParamDecl* d, std::uint32_t* index) {
  return guarded(host, [&](HostState& s) {
    if (auto refused = check_declaration(s, d, "param", s.declared.params)) return *refused;
    const auto type = type_of(d->type);
    if (!type) return refuse_declaration(s, fmt::format("parameter '{}' has an unknown type {}", d->name, d->type));
    s.declared.params.push_back({d->name, d->description != nullptr ? d->description : "", *type, d->default_bits});
    if (index != nullptr) *index = static_cast<std::uint32_t>(s.declared.params.size() - 1);
    return VECU_OK;
  });
}

Vecu_Status declare_port(Vecu_Host* host, const Vecu_PortDecl* d, std::uint32_t* index) {
  return guarded(host, [&](HostState& s) {
    if (auto refused = check_declaration(s, d, "port", s.declared.ports)) return *refused;
    const auto type = type_of(d->type);
    if (!type) return refuse_declaration(s, fmt::format("port '{}' has an unknown type {}", d->name, d->type));
    if (d->direction != VECU_DIR_INPUT && d->direction != VECU_DIR_OUTPUT)
      return refuse_declaration(s, fmt::format("port '{}' has an unknown direction {}", d->name, d->direction));
    s.declared.ports.push_back({d->name, d->unit != nullptr ? d->unit : "", *type,
                                d->direction == VECU_DIR_INPUT ? PortDirection::input : PortDirection::output,
                                d->initial_bits});
    if (index != nullptr) *index = static_cast<std::uint32_t>(s.declared.ports.size() - 1);
    return VECU_OK;
  });
}

Vecu_Status declare_task(Vecu_Host* host, const Vecu_TaskDecl* d, std::uint32_t* index) {
  return guarded(host, [&](HostState& s) {
    if (auto refused = check_declaration(s, d, "task", s.declared.tasks)) return *refused;
    if (d->period < 0 || d->offset < 0)
      return refuse_declaration(s, fmt::format("task '{}' has a negative period or offset", d->name));
    s.declared.tasks.push_back({d->name, Duration{d->period}, Duration{d->offset}, d->priority, {}});
    if (index != nullptr) *index = static_cast<std::uint32_t>(s.declared.tasks.size() - 1);
    return VECU_OK;
  });
}

Vecu_Status declare_runnable(Vecu_Host* host, const Vecu_RunnableDecl* d, std::uint32_t* index) {
  return guarded(host, [&](HostState& s) {
    if (auto refused = check_declaration(s, d, "runnable", s.declared.runnables)) return *refused;
    if (d->task >= s.declared.tasks.size())
      return refuse_declaration(s,
                                fmt::format("runnable '{}' names task #{}, which is not declared", d->name, d->task));
    const auto i = static_cast<std::uint32_t>(s.declared.runnables.size());
    s.declared.runnables.push_back({d->name, d->task});
    s.declared.tasks[d->task].runnables.push_back(i);
    if (index != nullptr) *index = i;
    return VECU_OK;
  });
}

Vecu_Status declare_alarm(Vecu_Host* host, const Vecu_AlarmDecl* d, std::uint32_t* index) {
  return guarded(host, [&](HostState& s) {
    if (auto refused = check_declaration(s, d, "alarm", s.declared.alarms)) return *refused;
    if (d->task >= s.declared.tasks.size())
      return refuse_declaration(s, fmt::format("alarm '{}' names task #{}, which is not declared", d->name, d->task));
    s.declared.alarms.push_back({d->name, d->task});
    if (index != nullptr) *index = static_cast<std::uint32_t>(s.declared.alarms.size() - 1);
    return VECU_OK;
  });
}

const char* last_error(Vecu_Host* host) {
  HostState* s = state_of(host);
  return s != nullptr ? s->last_error.c_str() : "no host";
}

Vecu_TimeNs get_time(Vecu_Host* host) {
  HostState* s = state_of(host);
  return s != nullptr && s->ctx != nullptr ? s->ctx->now().time_since_epoch().count() : 0;
}

void log(Vecu_Host* host, std::uint32_t level, const char* message) {
  guarded(host, [&](HostState& s) {
    const std::string text = message != nullptr ? message : "";
    const TimePoint t = s.ctx != nullptr ? s.ctx->now() : time_zero;
    ++s.log_count;
    if (s.log.size() < HostState::max_log_lines) s.log.push_back({t, level, text});
    if (s.ctx != nullptr) s.ctx->trace(fmt::format("log {}: {}", level, text));
    return VECU_OK;
  });
}

Vecu_Status check_signal_port(HostState& s, std::uint32_t port) {
  if (port >= s.signals.size() || !s.signals[port].valid())
    return refuse(s, VECU_E_PARAM, fmt::format("port #{} is not bound to a kernel signal", port));
  if (s.ctx == nullptr) return refuse(s, VECU_E_STATE, "signals are reachable from init on");
  return VECU_OK;
}

Vecu_Status read_signal(Vecu_Host* host, std::uint32_t port, std::uint64_t* bits) {
  return guarded(host, [&](HostState& s) {
    if (const Vecu_Status st = check_signal_port(s, port); st != VECU_OK) return st;
    if (bits == nullptr) return refuse(s, VECU_E_PARAM, "read_signal: no place for the value");
    *bits = s.ctx->signals().bits(s.signals[port]);
    return VECU_OK;
  });
}

Vecu_Status write_signal(Vecu_Host* host, std::uint32_t port, std::uint64_t bits) {
  return guarded(host, [&](HostState& s) {
    if (const Vecu_Status st = check_signal_port(s, port); st != VECU_OK) return st;
    if (s.declared.ports[port].direction != PortDirection::output)
      return refuse(s, VECU_E_PARAM, fmt::format("write_signal: port '{}' is an input", s.declared.ports[port].name));
    s.ctx->signals().write_bits(s.signals[port], bits);
    return VECU_OK;
  });
}

Vecu_Status activate_task(Vecu_Host* host, std::uint32_t task) {
  return guarded(host, [&](HostState& s) {
    if (s.scheduler == nullptr) return refuse(s, VECU_E_STATE, "activate_task: the OS is not running yet");
    return s.scheduler->activate(task, s.last_error);
  });
}

Vecu_Status set_rel_alarm(Vecu_Host* host, std::uint32_t alarm, Vecu_TimeNs offset, Vecu_TimeNs cycle) {
  return guarded(host, [&](HostState& s) {
    if (s.scheduler == nullptr) return refuse(s, VECU_E_STATE, "set_rel_alarm: alarms can be set from init on");
    return s.scheduler->set_alarm(alarm, Duration{offset}, Duration{cycle}, s.last_error);
  });
}

Vecu_Status cancel_alarm(Vecu_Host* host, std::uint32_t alarm) {
  return guarded(host, [&](HostState& s) {
    if (s.scheduler == nullptr) return refuse(s, VECU_E_STATE, "cancel_alarm: alarms can be cancelled from init on");
    return s.scheduler->cancel_alarm(alarm, s.last_error);
  });
}

Vecu_Status can_write(Vecu_Host* host, std::uint32_t controller, const Vecu_CanFrame* frame) {
  return guarded(host, [&](HostState& s) {
    if (controller >= s.controllers.size())
      return refuse(s, VECU_E_PARAM, fmt::format("can_write: no controller #{}", controller));
    if (frame == nullptr) return refuse(s, VECU_E_PARAM, "can_write: no frame");
    return s.controllers[controller]->write(*frame, s.last_error);
  });
}

Vecu_Status can_request_transmission(Vecu_Host* host, std::uint32_t controller) {
  return guarded(host, [&](HostState& s) {
    if (controller >= s.controllers.size())
      return refuse(s, VECU_E_PARAM, fmt::format("can_request_transmission: no controller #{}", controller));
    return s.controllers[controller]->request_transmission(s.last_error);
  });
}

Vecu_Status can_get_error_state(Vecu_Host* host, std::uint32_t controller, Vecu_CanErrorState* state) {
  return guarded(host, [&](HostState& s) {
    if (controller >= s.controllers.size())
      return refuse(s, VECU_E_PARAM, fmt::format("can_get_error_state: no controller #{}", controller));
    if (state == nullptr || state->struct_size < sizeof(Vecu_CanErrorState))
      return refuse(s, VECU_E_PARAM, "can_get_error_state: no state to fill in");
    return s.controllers[controller]->error_state(*state, s.last_error);
  });
}

Vecu_Status can_request_recovery(Vecu_Host* host, std::uint32_t controller) {
  return guarded(host, [&](HostState& s) {
    if (controller >= s.controllers.size())
      return refuse(s, VECU_E_PARAM, fmt::format("can_request_recovery: no controller #{}", controller));
    return s.controllers[controller]->request_recovery(s.last_error);
  });
}

Vecu_Status random_stream(Vecu_Host* host, const char* name, std::uint32_t* stream) {
  return guarded(host, [&](HostState& s) {
    if (!is_identifier(name) || stream == nullptr)
      return refuse(s, VECU_E_PARAM, "random_stream: the name must be an identifier");
    auto it = std::find(s.random_names.begin(), s.random_names.end(), name);
    if (it == s.random_names.end()) {
      s.random_names.emplace_back(name);
      s.random.push_back(s.ctx != nullptr ? &s.ctx->random(name) : nullptr);
      it = s.random_names.end() - 1;
    }
    *stream = static_cast<std::uint32_t>(it - s.random_names.begin());
    return VECU_OK;
  });
}

// Draws before init (when the kernel's streams are not reachable yet) give 0.
RandomStream* stream_of(Vecu_Host* host, std::uint32_t stream) {
  HostState* s = state_of(host);
  if (s == nullptr || stream >= s->random.size()) return nullptr;
  return s->random[stream];
}

std::uint64_t random_u64(Vecu_Host* host, std::uint32_t stream) {
  RandomStream* r = stream_of(host, stream);
  return r != nullptr ? (*r)() : 0;
}

double random_uniform(Vecu_Host* host, std::uint32_t stream) {
  RandomStream* r = stream_of(host, stream);
  return r != nullptr ? r->uniform() : 0.0;
}

double random_normal(Vecu_Host* host, std::uint32_t stream, double mean, double stddev) {
  RandomStream* r = stream_of(host, stream);
  return r != nullptr ? r->normal(mean, stddev) : mean;
}

}  // namespace

const Vecu_HostApi& host_api() noexcept {
  static constexpr Vecu_HostApi api{sizeof(Vecu_HostApi),
                                    VECU_ABI_VERSION,
                                    &declare_param,
                                    &declare_port,
                                    &declare_task,
                                    &declare_runnable,
                                    &declare_alarm,
                                    &last_error,
                                    &get_time,
                                    &log,
                                    &read_signal,
                                    &write_signal,
                                    &activate_task,
                                    &set_rel_alarm,
                                    &cancel_alarm,
                                    &can_write,
                                    &can_request_transmission,
                                    &random_stream,
                                    &random_u64,
                                    &random_uniform,
                                    &random_normal,
                                    &can_get_error_state,
                                    &can_request_recovery};
  return api;
}

}  // namespace vecusim::vecu
