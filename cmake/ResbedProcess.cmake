# resbed_process(LIBRARY lib EXECUTABLE exe [PRIVATE_LIBS ...])
#
# One process folder (plant/, agents/, attacker/): every *.cpp below it
# (recursively) except main.cpp goes into the static library LIBRARY (the
# generic reference parts and the node shell, included as "<folder>/x.hpp"
# and linked into the launcher for inproc runs), and main.cpp becomes the
# process executable EXECUTABLE, which also links every chapter's kinds.
function(resbed_process)
  cmake_parse_arguments(ARG "" "LIBRARY;EXECUTABLE" "PRIVATE_LIBS" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  list(REMOVE_ITEM sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  add_library(${ARG_LIBRARY} STATIC ${sources})
  target_include_directories(${ARG_LIBRARY} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_link_libraries(${ARG_LIBRARY} PUBLIC resbed_core PRIVATE ${ARG_PRIVATE_LIBS})
  add_executable(${ARG_EXECUTABLE} main.cpp)
  target_link_libraries(${ARG_EXECUTABLE} PRIVATE ${ARG_LIBRARY} resbed_chapters CLI11::CLI11)
endfunction()

# The sanitizer subset: the unit-test executables that CI also builds and runs
# under AddressSanitizer and UndefinedBehaviorSanitizer (preset asan, target
# sanitizer_subset, tools/run-tests.sh, docs/failure-modes.md). The whole tree
# under the sanitizers does not fit CI's time; these are the tests of the
# parts that own C handles, parse input, move bytes or run the protocol
# (transports, lockstep, scenario loader, CVODE and CSDP adapters, recording,
# attacks, the shells through the toy chapter), and one agent algorithm per
# chapter (not the chapters' closed loops: minutes at -O0 under the
# sanitizers), which each chapter names in its tests/tests.cmake with
# resbed_sanitizer_unit_tests(). Their GoogleTest cases carry the label
# unit-sanitizer (one label: gtest_discover_tests cannot pass a list), which
# the label filters "unit" and "sanitizer" both match. The list is the global
# property RESBED_SANITIZER_UNIT_TESTS.
function(resbed_sanitizer_unit_tests)
  set_property(GLOBAL APPEND PROPERTY RESBED_SANITIZER_UNIT_TESTS ${ARGN})
endfunction()
resbed_sanitizer_unit_tests(
    test_transport_contract test_cyclone_process test_lockstep test_scenario test_failure_modes
    test_cvode test_lmi test_run_summary test_attacks test_dos test_network_options test_registry
    test_plant test_composite_plant test_toy_chapter test_sweep test_process_supervisor test_run_directory test_middlebox)

# The label of a unit-test executable's GoogleTest cases.
function(resbed_unit_test_label test_name out_var)
  get_property(sanitizer_tests GLOBAL PROPERTY RESBED_SANITIZER_UNIT_TESTS)
  if(test_name IN_LIST sanitizer_tests)
    set(${out_var} unit-sanitizer PARENT_SCOPE)
  else()
    set(${out_var} unit PARENT_SCOPE)
  endif()
endfunction()

# resbed_unit_tests(SOURCES...): every test_*.cpp is its own GoogleTest
# executable, run with the kinds of every chapter registered (tests/test_main.cpp).
function(resbed_unit_tests)
  foreach(test_source ${ARGN})
    get_filename_component(test_name ${test_source} NAME_WE)
    add_executable(${test_name} ${test_source})
    target_link_libraries(${test_name} PRIVATE resbed_test_main resbed_chapters resbed_plant_lib resbed_agents_lib
                          resbed_attacker_lib resbed_core GTest::gtest GTest::gmock)
    target_compile_definitions(${test_name} PRIVATE
      RESBED_SOURCE_DIR="${CMAKE_SOURCE_DIR}" RESBED_FIXTURE_DIR="${CMAKE_SOURCE_DIR}/tests/fixtures")
    resbed_unit_test_label(${test_name} label)
    # A hung test costs 5 minutes, not the whole run's --timeout (the longest takes ~60 s under ASan).
    gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label} TIMEOUT 300)
  endforeach()
endfunction()
