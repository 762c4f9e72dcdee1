# The case study as shipped (configs/recuperation_{mil,sil}.toml), run through the CLI.
vecusim_add_test(case_study_tests SOURCES case_study_test.cpp brake_demand_lost_test.cpp test_cases_test.cpp LIBS nlohmann_json::nlohmann_json LABEL integration)
target_include_directories(case_study_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
add_dependencies(case_study_tests vecusim recuperation_control brake_actuation)
