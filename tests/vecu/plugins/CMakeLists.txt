# Plug-ins the vECU tests load: correct ones that make behaviour visible, and deliberately
# broken ones that the loader must refuse. They go to their own folder, not to the lib
# folder that scenarios search.
set(VECU_TEST_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR} PARENT_SCOPE)
set(test_plugin_dir ${CMAKE_CURRENT_BINARY_DIR})

foreach(plugin counter_vecu task_order_vecu throwing_vecu com_probe two_rates misbehaving_vecu load_marker_vecu
               can_state_vecu)
  vecu_add_plugin(vecu_test_${plugin} SOURCES ${plugin}.cpp OUTPUT_NAME ${plugin} OUTPUT_DIRECTORY ${test_plugin_dir})
  target_link_libraries(vecu_test_${plugin} PRIVATE vecusim_warnings)
endforeach()

vecu_add_plugin(vecu_test_global_counter SOURCES global_counter.c OUTPUT_NAME global_counter
                OUTPUT_DIRECTORY ${test_plugin_dir})
target_link_libraries(vecu_test_global_counter PRIVATE vecusim_warnings)

# One source, one defect per library.
foreach(defect NONE NO_ENTRY NULL_DESCRIPTOR WRONG_VERSION SMALL_STRUCT MISSING_FUNCTION NO_NAME CREATE_FAILS
               BAD_DECLARATION MISSING_DEPENDENCY)
  string(TOLOWER ${defect} name)
  vecu_add_plugin(vecu_test_broken_${name} SOURCES broken.c OUTPUT_NAME broken_${name} OUTPUT_DIRECTORY ${test_plugin_dir})
  target_compile_definitions(vecu_test_broken_${name} PRIVATE BROKEN_${defect})
  target_link_libraries(vecu_test_broken_${name} PRIVATE vecusim_warnings)
endforeach()
# The dependency lives in a folder of its own, and the plug-in gets no RUNPATH to it, so the
# dynamic loader cannot find it.
add_library(vecu_test_missing_dep SHARED missing_dependency.c)
set_target_properties(vecu_test_missing_dep PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/hidden)
target_link_libraries(vecu_test_broken_missing_dependency PRIVATE vecu_test_missing_dep)
set_target_properties(vecu_test_broken_missing_dependency PROPERTIES SKIP_BUILD_RPATH ON)

add_custom_target(vecu_test_plugins)
foreach(t counter_vecu task_order_vecu throwing_vecu com_probe two_rates global_counter misbehaving_vecu load_marker_vecu)
  add_dependencies(vecu_test_plugins vecu_test_${t})
endforeach()
foreach(defect none no_entry null_descriptor wrong_version small_struct missing_function no_name create_fails
               bad_declaration missing_dependency)
  add_dependencies(vecu_test_plugins vecu_test_broken_${defect})
endforeach()
