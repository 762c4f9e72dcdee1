# Link-time optimization of the simulation core (Release builds with GCC).
#
# A run crosses the kernel, bus, plant and vECU libraries millions of times (a component's
# step, the bus's calls into the event queue, the host's calls into a vECU's controller), and
# most of those calls are small functions in another library. vecusim_lto_objects(target)
# gives a library fat LTO objects: machine code as usual, plus the compiler's intermediate
# form. vecusim_lto_link(target) links a program with link-time optimization in parallel
# jobs, which inlines across those libraries. GCC's linker plugin picks up the intermediate
# form in the other links too (the tests), there in one serial job ("using serial
# compilation" is its note about that); the objects' machine code is what a compiler
# without the plugin links.
option(VECUSIM_LTO "Link the command line and the benchmarks with link-time optimization (Release, GCC)" ON)

set(vecusim_lto_active OFF)
if(VECUSIM_LTO AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT VECUSIM_SANITIZE AND NOT VECUSIM_FUZZ)
  include(CheckIPOSupported)
  check_ipo_supported(RESULT vecusim_ipo_supported OUTPUT vecusim_ipo_output LANGUAGES CXX)
  if(vecusim_ipo_supported)
    set(vecusim_lto_active ON)
  else()
    message(STATUS "vecusim: no link-time optimization (${vecusim_ipo_output})")
  endif()
endif()

function(vecusim_lto_objects target)
  if(vecusim_lto_active)
    target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:-flto -ffat-lto-objects>)
  endif()
endfunction()

function(vecusim_lto_link target)
  if(vecusim_lto_active)
    target_link_options(${target} PRIVATE $<$<CONFIG:Release>:-flto=auto>)
  endif()
endfunction()
