add_library(bus_workloads STATIC w1_workload.cpp w2_workload.cpp)
target_link_libraries(bus_workloads PUBLIC vecusim::bus vecusim_allocation_counter PRIVATE vecusim_warnings)

vecusim_add_bench(bus_bench SOURCES w1_saturated.cpp w2_periodic.cpp arbitration_scaling.cpp bench_main.cpp
                  LIBS bus_workloads vecusim::bus)

# One workload, once (for callgrind): bus_run w1 8 [frames] | bus_run w2 [seconds].
add_executable(bus_run bus_run.cpp)
target_link_libraries(bus_run PRIVATE bus_workloads vecusim_warnings)
