# vecusim_vecu (vecusim::vecu): the host side of vECUs. Loads plug-ins (private copies,
# checked C ABI), runs their tasks on the kernel, attaches their CAN controllers to a
# virtual bus, wires their ports to kernel signals or through Com onto that bus, builds a
# category-2 vECU's Com from its bus's DBC, reads the [[vecu]] scenario section and carries
# out the vecu-* [[fault]] kinds.
add_library(vecusim_vecu
  src/can_attachment.cpp
  src/dbc_com.cpp
  src/exact_value_store.cpp
  src/host_api.cpp
  src/plugin_library.cpp
  src/plugin_search.cpp
  src/scenario_section.cpp
  src/task_scheduler.cpp
  src/vecu_component.cpp
  src/vecu_config_reader.cpp
  src/vecu_fault_plan.cpp
  src/vecu_checks.cpp
  src/vecu_faults.cpp
  src/vecu_lookup.cpp
)
add_library(vecusim::vecu ALIAS vecusim_vecu)
target_include_directories(vecusim_vecu PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# The plug-in ABI header and the SDK's pure Com codec, never the plug-in library itself.
target_link_libraries(vecusim_vecu
  PUBLIC vecusim::kernel vecusim::bus vecusim::dbc vecusim::restbus vecusim::sdk_abi
  PRIVATE vecusim_warnings vecusim::com_codec fmt::fmt nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
vecusim_lto_objects(vecusim_vecu)
