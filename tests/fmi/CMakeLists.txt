# FMI: unit tests of the library, then FMUs under a test master, the archive, import.

vecusim_add_test(fmi_unit_tests
  SOURCES variable_rules_test.cpp model_description_test.cpp resource_uri_test.cpp scenario_interface_test.cpp
          plant_kind_test.cpp large_description_test.cpp
  LIBS vecusim::fmi vecusim::plants)

# FMUs written in C without vecusim (tiny/), in the variants the importer must take or
# refuse, each packed by CMake's own ZIP writer (not vecusim's): the tiny integrator, and an
# FMU with a variable of every type and causality.
foreach(fmu_binary tiny_integrator all_types)
  add_library(${fmu_binary} MODULE tiny/${fmu_binary}.c tiny/fmi2_common.c)
  set_target_properties(${fmu_binary} PROPERTIES
    PREFIX ""
    C_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tiny)
  target_compile_options(${fmu_binary} PRIVATE -Wall -Wextra -Wpedantic -Wshadow $<$<BOOL:${VECUSIM_WERROR}>:-Werror>)
endforeach()

set(fmi_test_fmus_dir ${CMAKE_CURRENT_BINARY_DIR}/fmus)
set(tiny_fmus)
function(tiny_fmu name xml platform suffix binary)
  set(stage ${CMAKE_CURRENT_BINARY_DIR}/tiny/${name})
  set(out ${fmi_test_fmus_dir}/${name}.fmu)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${stage} ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${stage}/binaries/${platform} ${fmi_test_fmus_dir}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/tiny/${xml} ${stage}/modelDescription.xml
    COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:${binary}> ${stage}/binaries/${platform}/${binary}.${suffix}
    COMMAND ${CMAKE_COMMAND} -E chdir ${stage} ${CMAKE_COMMAND} -E tar cf ${out} --format=zip modelDescription.xml binaries
    DEPENDS ${binary} ${CMAKE_CURRENT_SOURCE_DIR}/tiny/${xml}
    VERBATIM)
  set(tiny_fmus ${tiny_fmus} ${out} PARENT_SCOPE)
endfunction()
tiny_fmu(tiny modelDescription.xml linux64 so tiny_integrator)
tiny_fmu(tiny_model_exchange model_exchange_only.xml linux64 so tiny_integrator)
tiny_fmu(tiny_wrong_guid wrong_guid.xml linux64 so tiny_integrator)
tiny_fmu(tiny_windows_only modelDescription.xml win64 dll tiny_integrator)
tiny_fmu(all_types all_types.xml linux64 so all_types)
add_custom_target(fmi_test_fmus DEPENDS ${tiny_fmus})

vecusim_add_test(fmi_integration_tests
  SOURCES export_master_test.cpp archive_test.cpp import_test.cpp type_mapping_test.cpp vecu_export_test.cpp test_master.cpp
  LIBS vecusim::app pugixml::pugixml ${CMAKE_DL_LIBS}
  LABEL integration)
add_dependencies(fmi_integration_tests vecusim vecusim_fmu fmi_test_fmus hello_vecu recuperation_control brake_actuation)
target_compile_definitions(fmi_integration_tests PRIVATE VECUSIM_FMI_TEST_FMUS="${fmi_test_fmus_dir}")
