# vecusim_warnings(target): the project's warning set, on every target it builds.
add_library(vecusim_warnings INTERFACE)
target_compile_options(vecusim_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow $<$<COMPILE_LANGUAGE:CXX>:-Wnon-virtual-dtor>
                       $<$<BOOL:${VECUSIM_WERROR}>:-Werror>)
if(VECUSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # GCC's flow analysis sees the sanitizers' instrumentation and reports uninitialized reads
  # that are not there (std::variant and std::optional moves), and a mismatched free in the
  # allocation-counting tests' replacement operator new (malloc) and delete (free); the
  # sanitizers themselves are what checks memory in this build.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(vecusim_warnings INTERFACE -Wno-maybe-uninitialized $<$<COMPILE_LANGUAGE:CXX>:-Wno-mismatched-new-delete>)
  endif()
endif()
