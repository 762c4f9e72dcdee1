add_library(vecusim_kernel
  src/config.cpp
  src/csv_text.cpp
  src/models/basic_models.cpp
  src/error.cpp
  src/event_queue.cpp
  src/kernel.cpp
  src/mf4_reader.cpp
  src/mf4_writer.cpp
  src/random.cpp
  src/results.cpp
  src/sample_recorder.cpp
  src/scenario.cpp
  src/shared_object.cpp
  src/signal.cpp
  src/system.cpp
  src/time.cpp
  src/trace_hash.cpp
)
add_library(vecusim::kernel ALIAS vecusim_kernel)
target_include_directories(vecusim_kernel PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(vecusim_kernel
  PUBLIC fmt::fmt tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
  PRIVATE vecusim_warnings PkgConfig::XXHASH)
# The file history of signals.mf4 names the tool's version.
set_source_files_properties(src/mf4_writer.cpp PROPERTIES COMPILE_DEFINITIONS VECUSIM_VERSION="${PROJECT_VERSION}")

add_subdirectory(report)
add_subdirectory(fmi)
vecusim_lto_objects(vecusim_kernel)
