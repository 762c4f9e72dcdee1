vecusim_add_bench(kernel_bench SOURCES event_queue_bench.cpp LIBS vecusim::kernel vecusim_allocation_counter)
vecusim_add_bench(system_bench SOURCES system_build_bench.cpp LIBS vecusim::kernel fmt::fmt)
