# vecusim_report: reading a run's files back, report.html, and comparisons of runs.
find_library(CSV_LIBRARY csv REQUIRED)
find_path(CSV_INCLUDE_DIR csv.h REQUIRED)

add_library(vecusim_report
  src/attribution.cpp
  src/bus_load.cpp
  src/checks_section.cpp
  src/column_reducer.cpp
  src/compare.cpp
  src/csv_reader.cpp
  src/csv_table.cpp
  src/frames_section.cpp
  src/golden_settings.cpp
  src/faults_section.cpp
  src/html_page.cpp
  src/reference_checks.cpp
  src/run_report.cpp
  src/run_signals.cpp
  src/signal_stream.cpp
  src/signals_section.cpp
  src/svg_chart.cpp
)
add_library(vecusim::report ALIAS vecusim_report)
target_include_directories(vecusim_report PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           PRIVATE ${CSV_INCLUDE_DIR})
target_link_libraries(vecusim_report PUBLIC vecusim::kernel vecusim::recording PRIVATE vecusim_warnings ${CSV_LIBRARY})
