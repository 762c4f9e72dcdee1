# vecusim_app: everything the CLI does, as a library the integration tests link too.
add_library(vecusim_app
  run_commands.cpp
  run_scenario.cpp
  interrupt.cpp
  supervisor.cpp
  can_commands.cpp
  dbc_commands.cpp
  trace_commands.cpp
  signals_commands.cpp
  compare_commands.cpp
  attribute_commands.cpp
  fmu_commands.cpp
  hex_text.cpp
  # vecusim test
  test_commands.cpp
  test_collect.cpp
  test_runner.cpp
  test_suite.cpp
  test_golden.cpp
  test_junit.cpp
  test_index.cpp
  test_console.cpp
)
add_library(vecusim::app ALIAS vecusim_app)
target_include_directories(vecusim_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vecusim_app
  PUBLIC vecusim::modules vecusim::kernel vecusim::recording vecusim::bus vecusim::dbc vecusim::trace vecusim::restbus vecusim::plants vecusim::report vecusim::vecu vecusim::fmi vecusim::fmi_export CLI11::CLI11
  PRIVATE vecusim_warnings nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus pugixml::pugixml)
target_compile_definitions(vecusim_app PRIVATE VECUSIM_VERSION="${PROJECT_VERSION}")

add_executable(vecusim main.cpp)
target_link_libraries(vecusim PRIVATE vecusim_app vecusim_warnings)
vecusim_lto_link(vecusim)
add_dependencies(vecusim vecusim_fmu)  # `vecusim fmu export` copies it into every FMU
target_compile_definitions(vecusim PRIVATE VECUSIM_VERSION="${PROJECT_VERSION}")
