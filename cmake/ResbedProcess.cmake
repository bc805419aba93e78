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
    gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
  endforeach()
endfunction()
