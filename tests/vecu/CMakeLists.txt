add_subdirectory(plugins)

set(vecu_test_definitions VECU_TEST_PLUGIN_DIR="${VECU_TEST_PLUGIN_DIR}")

# The SDK alone: Com packing, the CAN driver queue, I/O channel conversion.
vecusim_add_test(vecu_sdk_tests SOURCES com_codec_test.cpp sdk_internals_test.cpp LIBS vecusim::sdk vecusim::bus)
target_include_directories(vecu_sdk_tests PRIVATE ${PROJECT_SOURCE_DIR}/vecu-sdk/src)

# The host with real plug-ins: loading and refusals, instances, tasks, Com over a bus,
# execution times, scenario keys, MiL/SiL equivalence.
vecusim_add_test(vecu_host_tests
  SOURCES
    abi_refusal_test.cpp
    instances_test.cpp
    task_order_test.cpp
    execution_time_test.cpp
    com_bus_test.cpp
    io_channel_test.cpp
    scenario_keys_test.cpp
    category_equivalence_test.cpp
    coupling_test.cpp
    exact_values_test.cpp
  LIBS vecusim::vecu vecusim::plants vecusim::bus
  LABEL integration)
target_compile_definitions(vecu_host_tests PRIVATE ${vecu_test_definitions})
target_include_directories(vecu_host_tests PRIVATE ${PROJECT_SOURCE_DIR}/vecu-host/src)
add_dependencies(vecu_host_tests vecu_test_plugins hello_vecu recuperation_control brake_actuation)

# The vecu-* [[fault]] kinds, run in scenarios with the [[fault]] section.
vecusim_add_test(vecu_fault_tests SOURCES vecu_faults_test.cpp LIBS vecusim::vecu vecusim::plants vecusim::bus nlohmann_json::nlohmann_json LABEL integration)
target_compile_definitions(vecu_fault_tests PRIVATE ${vecu_test_definitions})
add_dependencies(vecu_fault_tests vecu_test_plugins)
target_sources(vecu_fault_tests PRIVATE vecu_checks_test.cpp)
target_include_directories(vecu_fault_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/kernel)  # check_run.hpp

# A category-2 vECU's Com configuration from the bus's DBC; the run uses the example plug-in
# brake_actuation from the build's lib folder.
vecusim_add_test(vecu_dbc_com_tests SOURCES dbc_com_test.cpp LIBS vecusim::vecu vecusim::restbus vecusim::plants fmt::fmt nlohmann_json::nlohmann_json)
add_dependencies(vecu_dbc_com_tests brake_actuation)

# Replaces the global operator new to count allocations: an executable of its own.
vecusim_add_test(vecu_allocation_tests SOURCES no_allocation_test.cpp LIBS vecusim::vecu vecusim::plants vecusim::bus vecusim_allocation_counter)
target_compile_definitions(vecu_allocation_tests PRIVATE ${vecu_test_definitions})
add_dependencies(vecu_allocation_tests vecu_test_plugins hello_vecu)

# The vecusim command line with plug-ins, and a plug-in built out of tree against the
# installed SDK.
vecusim_add_test(vecu_cli_tests SOURCES cli_test.cpp check_no_load_test.cpp can_state_test.cpp vecu_faults_cli_test.cpp out_of_tree_test.cpp supervision_test.cpp LIBS nlohmann_json::nlohmann_json LABEL integration)
target_compile_definitions(vecu_cli_tests PRIVATE ${vecu_test_definitions} VECUSIM_CMAKE_COMMAND="${CMAKE_COMMAND}"
                                                  VECUSIM_CXX_COMPILER="${CMAKE_CXX_COMPILER}")
target_include_directories(vecu_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
add_dependencies(vecu_cli_tests vecusim vecu_test_plugins vecusim_sdk hello_vecu recuperation_control brake_actuation)
