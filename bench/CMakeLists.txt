find_package(benchmark REQUIRED)

# vecusim_add_bench(NAME SOURCES... LIBS...): one Google Benchmark executable in build/bin.
function(vecusim_add_bench name)
  cmake_parse_arguments(arg "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE ${arg_LIBS} benchmark::benchmark vecusim_warnings)
  vecusim_lto_link(${name})
  target_compile_definitions(${name} PRIVATE VECUSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             VECUSIM_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
endfunction()

file(GLOB bench_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${bench_dirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
