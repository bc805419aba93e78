# resbed: the launcher/CLI. resbed_launcher holds the commands (run, design,
# report) and links every node library and every chapter, so that the inproc
# transport can run all nodes as threads of this one process; tests link it
# to run whole scenarios in-process.
file(GLOB RESBED_LAUNCHER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM RESBED_LAUNCHER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(resbed_launcher STATIC ${RESBED_LAUNCHER_SOURCES})
target_include_directories(resbed_launcher PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Boost.Math (header-only): the Student t quantiles of `resbed sweep`'s intervals (sweep_table.hpp).
find_package(Boost 1.74 REQUIRED CONFIG)
target_link_libraries(resbed_launcher PRIVATE Boost::headers)
target_link_libraries(resbed_launcher PUBLIC resbed_chapters resbed_plant_lib resbed_agents_lib resbed_attacker_lib
                      resbed_core CLI11::CLI11)
# `resbed report` runs tools/report.py of this source tree (report_command.hpp).
target_compile_definitions(resbed_launcher PRIVATE RESBED_TOOLS_DIR="${CMAKE_SOURCE_DIR}/tools")

add_executable(resbed main.cpp)
target_link_libraries(resbed PRIVATE resbed_launcher)

# The pure parts of `resbed sweep` (plan, resumption, progress, statistics).
if(RESBED_BUILD_TESTS)
  add_executable(test_sweep tests/test_sweep.cpp)
  target_link_libraries(test_sweep PRIVATE resbed_launcher resbed_test_main GTest::gtest)
  resbed_unit_test_label(test_sweep sweep_label)
  gtest_discover_tests(test_sweep DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${sweep_label})
  # Children before and after reaping starts, their last words, the stopped ones (process_supervisor.hpp).
  add_executable(test_process_supervisor tests/test_process_supervisor.cpp)
  target_link_libraries(test_process_supervisor PRIVATE resbed_launcher resbed_test_main GTest::gtest)
  resbed_unit_test_label(test_process_supervisor supervisor_label)
  gtest_discover_tests(test_process_supervisor DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${supervisor_label})
  # What resbed may write and empty, one writer at a time (run_directory.hpp); what
  # it reads back of an outsider's run: its ground truth and the security logs (rogue_outcome.hpp).
  add_executable(test_run_directory tests/test_run_directory.cpp tests/test_rogue_outcome.cpp
                                  tests/test_authentication_restart.cpp tests/test_domain_claim.cpp)
  target_link_libraries(test_run_directory PRIVATE resbed_launcher resbed_test_main GTest::gtest)
  target_compile_definitions(test_run_directory PRIVATE RESBED_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  resbed_unit_test_label(test_run_directory run_directory_label)
  gtest_discover_tests(test_run_directory DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${run_directory_label})
  # Where a process placed on a host is started from (host_deployment.hpp).
  add_executable(test_host_deployment tests/test_host_deployment.cpp)
  target_link_libraries(test_host_deployment PRIVATE resbed_launcher resbed_test_main GTest::gtest)
  gtest_discover_tests(test_host_deployment DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endif()
