vecusim_add_test(kernel_tests
  SOURCES time_test.cpp event_queue_test.cpp kernel_test.cpp coupling_test.cpp scenario_errors_test.cpp scenario_all_errors_test.cpp trace_hash_test.cpp observer_test.cpp
  LIBS vecusim::kernel vecusim::plants PkgConfig::XXHASH)
vecusim_add_test(fault_tests
  SOURCES fault_section_test.cpp signal_faults_test.cpp check_test.cpp expression_test.cpp
  LIBS vecusim::kernel vecusim::plants)
vecusim_add_test(stimulus_tests SOURCES stimulus_test.cpp LIBS vecusim::kernel vecusim::plants)
