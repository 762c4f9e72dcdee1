// VECU_PLUGIN(Class, "name", "version"): the one macro that turns an Application class into
// a plug-in. It defines the only exported symbol, Vecu_GetPluginApi, which returns the
// descriptor of the C ABI (abi.h) with the SDK's entry points. Every entry point catches
// every exception and turns it into a status code and a message for the host: nothing C++
// crosses the boundary. Use it once per plug-in, at namespace scope, in one source file.
#pragma once

#include <memory>
#include <type_traits>

#include "vecu/abi.h"
#include "vecu/application.hpp"

namespace vecu::detail {

using Factory = std::unique_ptr<Application> (*)(Context& context);

/// The SDK's entry points; create_with builds the instance and then the application.
Vecu_Status create_with(Factory factory, const Vecu_HostApi* host_api, Vecu_Host* host, Vecu_Instance** out) noexcept;
void entry_destroy(Vecu_Instance* instance) noexcept;
Vecu_Status entry_init(Vecu_Instance* instance, const Vecu_InitArgs* args) noexcept;
Vecu_Status entry_start_task(Vecu_Instance* instance, std::uint32_t task) noexcept;
Vecu_Status entry_end_task(Vecu_Instance* instance, std::uint32_t task) noexcept;
Vecu_Status entry_run_task(Vecu_Instance* instance, std::uint32_t task) noexcept;
Vecu_Status entry_rx_indication(Vecu_Instance* instance, std::uint32_t controller, const Vecu_CanFrame* frame,
                                Vecu_TimeNs time) noexcept;
Vecu_Status entry_tx_confirmation(Vecu_Instance* instance, std::uint32_t controller, const Vecu_CanFrame* frame,
                                  Vecu_TimeNs time) noexcept;
Vecu_Status entry_get_next_message(Vecu_Instance* instance, std::uint32_t controller, const Vecu_CanSelector* selector,
                                   Vecu_CanFrame* frame, Vecu_TimeNs* queued, std::uint32_t* available) noexcept;
Vecu_Status entry_shutdown(Vecu_Instance* instance) noexcept;
const char* entry_last_error(Vecu_Instance* instance) noexcept;
Vecu_Status entry_can_error_state_changed(Vecu_Instance* instance, std::uint32_t controller,
                                          const Vecu_CanErrorState* state, Vecu_TimeNs time) noexcept;

template <class App>
Vecu_Status create(const Vecu_HostApi* host_api, Vecu_Host* host, Vecu_Instance** out) noexcept {
  return create_with([](Context& context) -> std::unique_ptr<Application> { return std::make_unique<App>(context); },
                     host_api, host, out);
}

template <class App>
constexpr Vecu_PluginApi descriptor(const char* name, const char* version) noexcept {
  return Vecu_PluginApi{sizeof(Vecu_PluginApi),
                        VECU_ABI_VERSION,
                        name,
                        version,
                        &create<App>,
                        &entry_destroy,
                        &entry_init,
                        &entry_start_task,
                        &entry_end_task,
                        &entry_run_task,
                        &entry_rx_indication,
                        &entry_tx_confirmation,
                        &entry_get_next_message,
                        &entry_shutdown,
                        &entry_last_error,
                        &entry_can_error_state_changed};
}

}  // namespace vecu::detail

// The descriptor is constant data: it holds no state, so instances share nothing through it.
#define VECU_PLUGIN(AppClass, PluginName, PluginVersion)                                                    \
  static_assert(std::is_base_of_v<::vecu::Application, AppClass>, "VECU_PLUGIN needs a vecu::Application"); \
  VECU_EXTERN_C VECU_EXPORT const Vecu_PluginApi* Vecu_GetPluginApi(std::uint32_t /*host_abi_version*/) {   \
    static constexpr Vecu_PluginApi api = ::vecu::detail::descriptor<AppClass>(PluginName, PluginVersion);  \
    return &api;                                                                                            \
  }
