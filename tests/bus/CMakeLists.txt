vecusim_add_test(bus_frame_tests SOURCES bit_timing_test.cpp can_frame_test.cpp LIBS vecusim::bus)
# Every way of counting stuff bits is checked against the reference, not only the fastest.
target_include_directories(bus_frame_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../bus/src)
vecusim_add_test(bus_tests SOURCES transmit_queue_test.cpp can_bus_test.cpp response_time_test.cpp signal_codec_test.cpp
                 traffic_generator_test.cpp arbitration_tree_test.cpp can_controller_test.cpp
                 fault_confinement_test.cpp error_frame_test.cpp error_handling_test.cpp
                 LIBS vecusim::bus)
vecusim_add_test(bus_scenario_tests SOURCES scenario_test.cpp LIBS vecusim::bus nlohmann_json::nlohmann_json)
# The frame log's number formatting is checked against the kernel's.
target_include_directories(bus_scenario_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../bus/src)
vecusim_add_test(bus_stimuli_tests SOURCES bus_stimuli_test.cpp LIBS vecusim::bus nlohmann_json::nlohmann_json)
vecusim_add_test(bus_check_tests SOURCES bus_checks_test.cpp LIBS vecusim::bus nlohmann_json::nlohmann_json)
target_include_directories(bus_check_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/kernel)  # check_run.hpp
