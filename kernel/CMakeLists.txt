find_package(Threads REQUIRED)  # the wall-clock watchdog's thread

add_library(vecusim_kernel
  src/activity_record.cpp
  src/check_section.cpp
  src/config.cpp
  src/csv_text.cpp
  src/error.cpp
  src/event_queue.cpp
  src/expression.cpp
  src/fault_section.cpp
  src/kernel.cpp
  src/kind_section.cpp
  src/plain_condition.cpp
  src/random.cpp
  src/results.cpp
  src/scenario.cpp
  src/shared_object.cpp
  src/signal.cpp
  src/signal_checks.cpp
  src/signal_faults.cpp
  src/signal_stimuli.cpp
  src/stimulus_section.cpp
  src/system.cpp
  src/time.cpp
  src/trace_hash.cpp
  src/wall_clock_watchdog.cpp
)
add_library(vecusim::kernel ALIAS vecusim_kernel)
target_include_directories(vecusim_kernel PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(vecusim_kernel
  PUBLIC fmt::fmt tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
  PRIVATE vecusim_warnings PkgConfig::XXHASH Threads::Threads PkgConfig::MUPARSER)

vecusim_lto_objects(vecusim_kernel)
