# vecusim_modules (vecusim::modules): a scenario builder with every module of this build
# registered (basic and native models, bus, rest-bus and vECU sections, FMI). The command
# line and the FMU binary both link it, so that a scenario means the same in both.
add_library(vecusim_modules STATIC src/modules.cpp)
add_library(vecusim::modules ALIAS vecusim_modules)
target_include_directories(vecusim_modules PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(vecusim_modules
  PUBLIC vecusim::kernel
  PRIVATE vecusim_warnings vecusim::plants vecusim::bus vecusim::restbus vecusim::vecu vecusim::fmi vecusim::report)
