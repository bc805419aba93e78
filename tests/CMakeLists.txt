# Unit tests: every tests/unit/test_*.cpp is its own GoogleTest executable.
include(GoogleTest)
file(GLOB RESBED_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp)
foreach(test_source ${RESBED_UNIT_TESTS})
  get_filename_component(test_name ${test_source} NAME_WE)
  add_executable(${test_name} ${test_source})
  target_link_libraries(${test_name} PRIVATE resbed_plant_lib resbed_agents_lib resbed_attacker_lib
                        resbed_core GTest::gtest_main GTest::gmock)
  target_compile_definitions(${test_name} PRIVATE
    RESBED_SOURCE_DIR="${CMAKE_SOURCE_DIR}" RESBED_FIXTURE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
  gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endforeach()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/integration/CMakeLists.txt)
  add_subdirectory(integration)
endif()

# CVXOPT cross-check of the LMI designs (tools/lmi_crosscheck.py, docs/lmi.md);
# exit code 77 (CVXOPT not installed) is reported by CTest as skipped.
add_test(NAME lmi_crosscheck_cvxopt
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/lmi_crosscheck.py --resbed $<TARGET_FILE:resbed>
                 --scenario ${CMAKE_SOURCE_DIR}/scenarios/grid_luenberger.yaml)
set_tests_properties(lmi_crosscheck_cvxopt PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS "unit;lmi")

# tools/report.py on synthetic run directories (chapter 3 and 4 internals, a
# partial and a broken run), directly and through `resbed report`
# (docs/report.md); exit code 77 (numpy/matplotlib missing) is a skip.
add_test(NAME report_py
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/test_report.py --resbed $<TARGET_FILE:resbed>)
set_tests_properties(report_py PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS unit)
# The same cross-check for the chapter-4 design (Theorem 4.5.1, kind event_resilient).
add_test(NAME lmi_crosscheck_cvxopt_event_resilient
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/lmi_crosscheck.py --resbed $<TARGET_FILE:resbed>
                 --kind event_resilient --scenario ${CMAKE_SOURCE_DIR}/tests/fixtures/good/ch4_grid_design.yaml)
set_tests_properties(lmi_crosscheck_cvxopt_event_resilient PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS "unit;lmi")

# Chapter 3 designs (Omega, Omega_1, Omega_2, baseline): CVXOPT reaches the
# same optima as CSDP to 1e-6 (tools/bench_lmi.py exits 1 otherwise, 77 without CVXOPT).
add_test(NAME lmi_crosscheck_cvxopt_ch3
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/bench_lmi.py --resbed $<TARGET_FILE:resbed> --repeat 1
                 --ch3-scenario ${CMAKE_SOURCE_DIR}/scenarios/ch3_fdi.yaml
                 --ch3-scenario ${CMAKE_SOURCE_DIR}/scenarios/ch3_hinf_baseline.yaml)
set_tests_properties(lmi_crosscheck_cvxopt_ch3 PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS "unit;lmi")
