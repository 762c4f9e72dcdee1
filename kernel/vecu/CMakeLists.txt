# vecusim_vecu (vecusim::vecu): the host side of vECUs. Loads plug-ins (private copies,
# checked C ABI), runs their tasks on the kernel, wires their ports to kernel signals or
# through Com onto a virtual CAN bus, and reads the [[vecu]] scenario section.
add_library(vecusim_vecu
  src/can_controller.cpp
  src/exact_values.cpp
  src/host_api.cpp
  src/plugin_library.cpp
  src/plugin_search.cpp
  src/scenario_section.cpp
  src/task_scheduler.cpp
  src/vecu_component.cpp
  src/vecu_config_reader.cpp
)
add_library(vecusim::vecu ALIAS vecusim_vecu)
target_include_directories(vecusim_vecu PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# The SDK for the ABI header and for its pure Com codec, with which the scenario's signal
# layouts are checked exactly as the plug-in will pack them.
target_link_libraries(vecusim_vecu
  PUBLIC vecusim::kernel vecusim::bus vecusim::sdk
  PRIVATE vecusim_warnings nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
vecusim_lto_objects(vecusim_vecu)
