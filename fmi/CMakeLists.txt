# FMI 2.0 Co-Simulation: how vecusim meets other co-simulation masters (README.md).
#
#   vecusim_fmi (vecusim::fmi)                model descriptions, the [fmi] section, ZIP
#                                             archives, FMUs imported as plants
#   vecusim_fmi_export (vecusim::fmi_export)  writing FMUs of scenarios and of single vECUs
#
# The shared object inside every exported FMU is an application of its own: apps/fmu.
find_package(libzip REQUIRED)

add_library(vecusim_fmi STATIC
  src/elf_needed.cpp
  src/fmu_binary.cpp
  src/fmu_manifest.cpp
  src/fmu_plant.cpp
  src/model_description.cpp
  src/resource_uri.cpp
  src/scenario_interface.cpp
  src/scenario_section.cpp
  src/variable.cpp
  src/zip_archive.cpp
)
add_library(vecusim::fmi ALIAS vecusim_fmi)
target_include_directories(vecusim_fmi PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(vecusim_fmi
  PUBLIC vecusim::kernel
  PRIVATE vecusim_warnings libzip::zip pugixml::pugixml PkgConfig::XXHASH nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
target_compile_definitions(vecusim_fmi PRIVATE VECUSIM_VERSION="${PROJECT_VERSION}")
# Writing FMUs: needs the vECU host to find the plug-ins a scenario loads.
add_library(vecusim_fmi_export STATIC
  src/scenario_export.cpp
  src/vecu_export.cpp
)
add_library(vecusim::fmi_export ALIAS vecusim_fmi_export)
target_link_libraries(vecusim_fmi_export
  PUBLIC vecusim::fmi
  PRIVATE vecusim_warnings vecusim::vecu)
