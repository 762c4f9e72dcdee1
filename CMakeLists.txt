cmake_minimum_required(VERSION 3.25)
project(vecusim VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Deterministic software-in-the-loop simulation of distributed automotive functions")

option(VECUSIM_WERROR "Treat compiler warnings as errors" ON)
option(VECUSIM_BUILD_TESTS "Build the GoogleTest suites" ON)
option(VECUSIM_BUILD_BENCH "Build the Google Benchmark suites" ON)
option(VECUSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VECUSIM_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; the fuzz preset)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Binaries in build/bin, shared libraries and plug-ins in build/lib.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

include(GNUInstallDirs)
include(cmake/VecusimWarnings.cmake)
include(cmake/VecusimLto.cmake)
if(VECUSIM_FUZZ)
  # Coverage feedback for libFuzzer in every library the fuzz targets link.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(pugixml REQUIRED)  # FMI model descriptions, junit.xml
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
pkg_check_modules(MUPARSER REQUIRED IMPORTED_TARGET muparser)  # the expressions of checks and stimuli

# The layers, lowest first (README.md, "Source layout"); no folder uses one listed after it.
add_subdirectory(vecu-sdk)    # the plug-in ABI and the C++ SDK for vECU authors
add_subdirectory(kernel)      # time, events, signals, components, scenarios
add_subdirectory(recording)   # observers that record a run's signals; MDF 4
add_subdirectory(bus)         # CAN / CAN FD, DBC, traces, rest-bus
add_subdirectory(plants)      # native plant models and the basic models
add_subdirectory(vecu-host)   # loads vECU plug-ins and attaches them to signals and buses
add_subdirectory(fmi)         # FMI 2.0 import and export
add_subdirectory(report)      # reading runs back, report.html, compare, attribution
add_subdirectory(apps)        # the vecusim command line and the FMU binary
add_subdirectory(plugins)     # example vECUs, built against the SDK only

# Installation. Component sdk: the vECU SDK (headers, static library, CMake package with
# vecusim::sdk and vecu_add_plugin()), enough to build plug-ins out of tree. Component
# runtime: the vecusim command line and the example plug-ins (bin/ and lib/, where the CLI
# looks for plug-ins by name).
include(CMakePackageConfigHelpers)
set(VECUSIM_PACKAGE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/vecusim)
install(EXPORT vecusim-targets NAMESPACE vecusim:: DESTINATION ${VECUSIM_PACKAGE_DIR} COMPONENT sdk)
configure_package_config_file(cmake/vecusimConfig.cmake.in ${PROJECT_BINARY_DIR}/vecusimConfig.cmake
                              INSTALL_DESTINATION ${VECUSIM_PACKAGE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/vecusimConfigVersion.cmake VERSION ${PROJECT_VERSION}
                                 COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/vecusimConfig.cmake ${PROJECT_BINARY_DIR}/vecusimConfigVersion.cmake
              cmake/VecuAddPlugin.cmake
        DESTINATION ${VECUSIM_PACKAGE_DIR} COMPONENT sdk)
install(TARGETS vecusim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)

# Counts heap allocations (replaces the global operator new and delete): for the
# executables of allocation tests and benchmarks, which link it.
if(VECUSIM_BUILD_TESTS OR VECUSIM_BUILD_BENCH)
  add_library(vecusim_allocation_counter OBJECT tests/support/allocation_counter.cpp)
  target_include_directories(vecusim_allocation_counter PUBLIC ${PROJECT_SOURCE_DIR}/tests/support)
  target_link_libraries(vecusim_allocation_counter PRIVATE vecusim_warnings)
endif()
if(VECUSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VECUSIM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(VECUSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "VECUSIM_FUZZ needs clang (libFuzzer); configure with the fuzz preset")
  endif()
  add_subdirectory(tests/fuzz)
endif()
