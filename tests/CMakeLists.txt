find_package(GTest REQUIRED)
include(GoogleTest)

# Test data shipped with the project and the shared reference material next to the checkout.
set(VECUSIM_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(VECUSIM_SHARED_DIR ${PROJECT_SOURCE_DIR}/../shared)

# vecusim_add_test(NAME SOURCES... LIBS... [LABEL l]): one GoogleTest executable, each TEST a CTest test.
function(vecusim_add_test name)
  cmake_parse_arguments(arg "" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE ${arg_LIBS} GTest::gtest_main GTest::gmock vecusim_warnings)
  target_compile_definitions(${name} PRIVATE
    VECUSIM_TEST_DATA_DIR="${VECUSIM_TEST_DATA_DIR}"
    VECUSIM_SHARED_DIR="${VECUSIM_SHARED_DIR}"
    VECUSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    VECUSIM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(NOT arg_LABEL)
    set(arg_LABEL unit)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS ${arg_LABEL} DISCOVERY_TIMEOUT 60)
endfunction()

file(GLOB test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${test_dirs})
  # tests/fuzz belongs to the fuzz preset (clang, libFuzzer), not to the test suites.
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND NOT dir MATCHES "/fuzz$")
    add_subdirectory(${dir})
  endif()
endforeach()
