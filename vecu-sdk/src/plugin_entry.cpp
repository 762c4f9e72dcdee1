// The C entry points of every SDK plug-in (plugin.hpp puts them into the descriptor). Each
// one turns every exception into a status code and a message: nothing C++ leaves the
// plug-in.
#include <new>

#include "instance.hpp"
#include "vecu/error.hpp"

namespace vecu::detail {
namespace {

Instance* self(Vecu_Instance* instance) noexcept { return reinterpret_cast<Instance*>(instance); }

template <class F>
Vecu_Status guarded(Vecu_Instance* instance, F&& f) noexcept {
  if (instance == nullptr) return VECU_E_PARAM;
  Instance& in = *self(instance);
  try {
    f(in);
    return VECU_OK;
  } catch (const Error& e) {
    in.set_error(e.what());
    return e.status() == VECU_OK ? VECU_E_FAILED : e.status();
  } catch (const std::exception& e) {
    in.set_error(e.what());
    return VECU_E_FAILED;
  } catch (...) {
    in.set_error("an exception that is not a std::exception");
    return VECU_E_FAILED;
  }
}

}  // namespace

Vecu_Status create_with(Factory factory, const Vecu_HostApi* host_api, Vecu_Host* host, Vecu_Instance** out) noexcept {
  if (out == nullptr) return VECU_E_PARAM;
  *out = nullptr;
  Instance* instance = new (std::nothrow) Instance(host_api, host);
  if (instance == nullptr) return VECU_E_FAILED;
  *out = reinterpret_cast<Vecu_Instance*>(instance);
  // A host of an earlier SDK has no CAN error state calls: the rest works with it.
  if (host_api == nullptr || host_api->struct_size < VECU_HOST_API_SIZE_BASE ||
      host_api->abi_version != VECU_ABI_VERSION) {
    instance->set_error("the host's API table (ABI version " + std::to_string(host_api ? host_api->abi_version : 0) +
                        ", " + std::to_string(host_api ? host_api->struct_size : 0) +
                        " bytes) does not fit this plug-in (ABI version " + std::to_string(VECU_ABI_VERSION) + ", " +
                        std::to_string(VECU_HOST_API_SIZE_BASE) + " bytes at least)");
    return VECU_E_UNSUPPORTED;
  }
  return guarded(*out, [&](Instance& in) { in.create(factory); });
}

void entry_destroy(Vecu_Instance* instance) noexcept { delete self(instance); }

Vecu_Status entry_init(Vecu_Instance* instance, const Vecu_InitArgs* args) noexcept {
  if (args == nullptr) return VECU_E_PARAM;
  return guarded(instance, [&](Instance& in) { in.init(*args); });
}

Vecu_Status entry_start_task(Vecu_Instance* instance, std::uint32_t task) noexcept {
  return guarded(instance, [&](Instance& in) { in.start_task(task); });
}

Vecu_Status entry_end_task(Vecu_Instance* instance, std::uint32_t task) noexcept {
  return guarded(instance, [&](Instance& in) { in.end_task(task); });
}

Vecu_Status entry_run_task(Vecu_Instance* instance, std::uint32_t task) noexcept {
  return guarded(instance, [&](Instance& in) { in.run_task(task); });
}

Vecu_Status entry_rx_indication(Vecu_Instance* instance, std::uint32_t controller, const Vecu_CanFrame* frame,
                                Vecu_TimeNs time) noexcept {
  if (frame == nullptr) return VECU_E_PARAM;
  return guarded(instance, [&](Instance& in) { in.rx_indication(controller, *frame, from_abi(time)); });
}

Vecu_Status entry_tx_confirmation(Vecu_Instance* instance, std::uint32_t controller, const Vecu_CanFrame* frame,
                                  Vecu_TimeNs /*time*/) noexcept {
  if (frame == nullptr) return VECU_E_PARAM;
  return guarded(instance, [&](Instance& in) { in.tx_confirmation(controller, *frame); });
}

Vecu_Status entry_get_next_message(Vecu_Instance* instance, std::uint32_t controller, const Vecu_CanSelector* selector,
                                   Vecu_CanFrame* frame, Vecu_TimeNs* queued, std::uint32_t* available) noexcept {
  if (selector == nullptr || frame == nullptr || queued == nullptr || available == nullptr) return VECU_E_PARAM;
  *available = 0;
  return guarded(instance, [&](Instance& in) {
    Duration q{0};
    if (in.next_message(controller, *selector, *frame, q)) {
      *queued = to_abi(q);
      *available = 1;
    }
  });
}

Vecu_Status entry_shutdown(Vecu_Instance* instance) noexcept {
  return guarded(instance, [&](Instance& in) { in.shutdown(); });
}

Vecu_Status entry_can_error_state_changed(Vecu_Instance* instance, std::uint32_t controller,
                                          const Vecu_CanErrorState* state, Vecu_TimeNs time) noexcept {
  if (state == nullptr) return VECU_E_PARAM;
  return guarded(instance, [&](Instance& in) { in.can_error_state_changed(controller, *state, from_abi(time)); });
}

const char* entry_last_error(Vecu_Instance* instance) noexcept {
  return instance == nullptr ? "no instance" : self(instance)->last_error();
}

}  // namespace vecu::detail
