# FMI 2.0 Co-Simulation: how vecusim meets other co-simulation masters (README.md).
#
#   vecusim_fmi (vecusim::fmi)            model descriptions, the [fmi] section, ZIP archives,
#                                         FMUs imported as plants; linked by the CLI and the FMU
#   vecusim_fmi_export (vecusim::fmi_export)  writing FMUs of scenarios and of single vECUs (CLI)
#   vecusim_fmu                           the shared object inside every exported FMU
find_package(libzip REQUIRED)
find_package(pugixml REQUIRED)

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

# The shared object of every exported FMU. It registers the same modules as the CLI (it
# compiles the CLI's builtin.cpp) and links the kernel statically; hidden visibility and
# the version script leave exactly the 34 FMI functions in its dynamic symbol table.
#
# The vECU host and the SDK are linked by their archive files, not as targets: the SDK's
# interface adds its plug-in version script (export Vecu_GetPluginApi only) to every shared
# object that links it, and a second anonymous version script cannot be combined with ours.
add_library(vecusim_fmu MODULE
  runtime/fmi2_functions.cpp
  runtime/instance.cpp
  runtime/instance_log.cpp
  ${PROJECT_SOURCE_DIR}/kernel/cli/builtin.cpp
)
set_target_properties(vecusim_fmu PROPERTIES
  PREFIX ""
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/runtime/fmi2_exports.map)
target_include_directories(vecusim_fmu PRIVATE
  ${PROJECT_SOURCE_DIR}/kernel/cli
  $<TARGET_PROPERTY:vecusim_restbus_com,INTERFACE_INCLUDE_DIRECTORIES>
  $<TARGET_PROPERTY:vecusim_vecu,INTERFACE_INCLUDE_DIRECTORIES>
  $<TARGET_PROPERTY:vecusim_sdk,INTERFACE_INCLUDE_DIRECTORIES>)
# What builtin.cpp registers; a module added there must be added here (--no-undefined
# makes a missing one a link error, not a load error in some master).
target_link_libraries(vecusim_fmu PRIVATE
  vecusim_warnings vecusim::fmi vecusim::plants
  $<TARGET_FILE:vecusim_restbus_com> vecusim::restbus
  $<TARGET_FILE:vecusim_vecu> $<TARGET_FILE:vecusim_sdk>
  vecusim::bus vecusim::dbc vecusim::trace vecusim::kernel ${CMAKE_DL_LIBS})
add_dependencies(vecusim_fmu vecusim_restbus_com vecusim_vecu vecusim_sdk)
vecusim_lto_link(vecusim_fmu)  # the simulation core it links has LTO objects (VecusimLto.cmake)
target_link_options(vecusim_fmu PRIVATE
  LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/runtime/fmi2_exports.map
  LINKER:--no-undefined)
