add_library(vecusim_bus
  src/can_frame.cpp
  src/crc.cpp
  src/stuffing.cpp
  src/classical_stuffing.cpp
  src/bit_timing.cpp
  src/wire_bits.cpp
  src/transmit_queue.cpp
  src/bus_statistics.cpp
  src/can_controller.cpp
  src/network_interface.cpp
  src/medium.cpp
  src/receiver_lists.cpp
  src/frame_end.cpp
  src/fault_confinement.cpp
  src/error_frame.cpp
  src/error_signalling.cpp
  src/error_handling.cpp
  src/stuck_dominant.cpp
  src/bus_checks.cpp
  src/bus_faults.cpp
  src/bus_stimuli.cpp
  src/can_bus.cpp
  src/release_cycle.cpp
  src/traffic_generator.cpp
  src/traffic_schedule.cpp
  src/rta.cpp
  src/frame_log.cpp
  src/can_bus_component.cpp
  src/scenario_lookup.cpp
  src/scenario_section.cpp
  src/signal_codec.cpp
)
add_library(vecusim::bus ALIAS vecusim_bus)
target_include_directories(vecusim_bus PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(vecusim_bus PUBLIC vecusim::kernel vecusim::sdk_abi PRIVATE vecusim_warnings nlohmann_json::nlohmann_json)

add_subdirectory(dbc)
add_subdirectory(trace)
add_subdirectory(restbus)
vecusim_lto_objects(vecusim_bus)
