# The test FMUs (tests/fmu/README.md): built from the C sources here, zipped
# with their generated modelDescription.xml into build/fmu/<name>.fmu. The
# scenario scenarios/fmu_grid_luenberger.yaml runs build/fmu/linear_exosystem.fmu
# (target test_fmus, part of the default build).
set(RESBED_FMU_DIR ${CMAKE_BINARY_DIR}/fmu)
set(RESBED_TEST_FMUS)

# resbed_test_fmu(NAME MODEL INTERFACES [NO_BINARY] [NO_DESCRIPTION] [NEEDS_TOOL] [FMI_VERSION v])
function(resbed_test_fmu name model interfaces)
  cmake_parse_arguments(ARG "NO_BINARY;NO_DESCRIPTION;NEEDS_TOOL" "FMI_VERSION" "" ${ARGN})
  set(needs_tool)
  if(ARG_NEEDS_TOOL)
    set(needs_tool --needs-tool)
  endif()
  if(NOT ARG_FMI_VERSION)
    set(ARG_FMI_VERSION 2.0)
  endif()
  set(stage ${RESBED_FMU_DIR}/${name})
  set(entries)
  set(commands COMMAND ${CMAKE_COMMAND} -E rm -rf ${stage} COMMAND ${CMAKE_COMMAND} -E make_directory ${stage})
  if(NOT ARG_NO_DESCRIPTION)
    list(APPEND commands COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/make_model_description.py
         ${model} ${interfaces} ${stage}/modelDescription.xml --fmi-version ${ARG_FMI_VERSION} ${needs_tool})
    list(APPEND entries modelDescription.xml)
  endif()
  if(NOT ARG_NO_BINARY)
    list(APPEND commands COMMAND ${CMAKE_COMMAND} -E make_directory ${stage}/binaries/linux64
         COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:resbed_fmu_${model}> ${stage}/binaries/linux64/${model}.so)
    list(APPEND entries binaries)
  endif()
  add_custom_command(OUTPUT ${RESBED_FMU_DIR}/${name}.fmu ${commands}
                     COMMAND ${CMAKE_COMMAND} -E chdir ${stage} ${CMAKE_COMMAND} -E tar cf ${RESBED_FMU_DIR}/${name}.fmu --format=zip ${entries}
                     DEPENDS resbed_fmu_${model} ${CMAKE_CURRENT_SOURCE_DIR}/make_model_description.py
                     COMMENT "test FMU ${name}.fmu" VERBATIM)
  set(RESBED_TEST_FMUS ${RESBED_TEST_FMUS} ${RESBED_FMU_DIR}/${name}.fmu PARENT_SCOPE)
endfunction()

foreach(model linear_exosystem double_pendulum bouncing_ball)
  add_library(resbed_fmu_${model} MODULE ${model}.c)
  set_target_properties(resbed_fmu_${model} PROPERTIES PREFIX "" OUTPUT_NAME ${model} C_VISIBILITY_PRESET hidden
                        LIBRARY_OUTPUT_DIRECTORY ${RESBED_FMU_DIR}/lib)
  target_include_directories(resbed_fmu_${model} PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(resbed_fmu_${model} PRIVATE m)
endforeach()

resbed_test_fmu(linear_exosystem linear_exosystem me,cs)
resbed_test_fmu(double_pendulum double_pendulum me,cs)
# the Model Exchange event handling: a state event (event indicator) and a time event
resbed_test_fmu(bouncing_ball bouncing_ball me)
# the bad ones of plant/fmu's validation (tests/unit/fmu/, fixtures in tests/fixtures/fmu/)
resbed_test_fmu(linear_exosystem_cs_only linear_exosystem cs)
resbed_test_fmu(linear_exosystem_fmi3 linear_exosystem me,cs FMI_VERSION 3.0)
resbed_test_fmu(linear_exosystem_no_binary linear_exosystem me,cs NO_BINARY)
resbed_test_fmu(linear_exosystem_no_description linear_exosystem me,cs NO_DESCRIPTION)
resbed_test_fmu(linear_exosystem_needs_tool linear_exosystem me NEEDS_TOOL)
add_custom_command(OUTPUT ${RESBED_FMU_DIR}/not_a_zip.fmu
                   COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/linear_exosystem.c ${RESBED_FMU_DIR}/not_a_zip.fmu
                   DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/linear_exosystem.c VERBATIM)
add_custom_target(test_fmus ALL DEPENDS ${RESBED_TEST_FMUS} ${RESBED_FMU_DIR}/not_a_zip.fmu)
