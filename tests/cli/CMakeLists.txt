vecusim_add_test(cli_tests SOURCES cli_test.cpp determinism_test.cpp bus_faults_test.cpp result_folder_test.cpp interrupt_test.cpp report_time_test.cpp test_command_test.cpp LIBS vecusim::app LABEL integration)
add_dependencies(cli_tests vecusim)
