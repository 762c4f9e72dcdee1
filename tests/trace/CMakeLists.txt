vecusim_add_test(trace_tests
  SOURCES support.cpp candump_test.cpp asc_test.cpp blf_test.cpp robustness_test.cpp round_trip_test.cpp
  LIBS vecusim::trace fmt::fmt)

# Every trace this project writes, read back by python-can and by can-utils' log2asc and
# asc2log; both must be installed (CI installs them), a missing tool is a failure.
vecusim_add_test(trace_interop_tests
  SOURCES support.cpp interop_test.cpp
  LIBS vecusim::trace fmt::fmt nlohmann_json::nlohmann_json
  LABEL integration)

# The trace commands of the vecusim executable.
vecusim_add_test(trace_cli_tests SOURCES support.cpp cli_test.cpp LIBS vecusim::trace fmt::fmt LABEL integration)
add_dependencies(trace_cli_tests vecusim)
