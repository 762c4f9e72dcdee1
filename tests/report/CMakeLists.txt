vecusim_add_test(report_tests SOURCES csv_table_test.cpp svg_chart_test.cpp compare_test.cpp run_report_test.cpp attribution_test.cpp
                         column_reducer_test.cpp streaming_readers_test.cpp checks_section_test.cpp
                 LIBS vecusim::report nlohmann_json::nlohmann_json)
vecusim_add_test(report_check_tests SOURCES reference_checks_test.cpp LIBS vecusim::modules vecusim::report nlohmann_json::nlohmann_json)
target_include_directories(report_check_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/kernel)  # check_run.hpp
