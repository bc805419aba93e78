# Chapter 6 tests beyond the GoogleTest executables (included by chapters/CMakeLists.txt).
# The chapter's agent algorithm in CI's sanitizer pass (cmake/ResbedProcess.cmake).
resbed_sanitizer_unit_tests(test_ch6_law)
# The shells (resbed run --transport inproc) and the sample-free reference
# (resbed reference) on shortened runs of scenarios/ch6_*.yaml.
add_executable(ch6_runs ${CMAKE_CURRENT_LIST_DIR}/shell_and_reference_runs.cpp)
target_link_libraries(ch6_runs PRIVATE resbed_launcher resbed_test_main GTest::gtest)
target_compile_definitions(ch6_runs PRIVATE RESBED_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# COST: the reversal check takes about 50 s on the 2-core CI machine, the others 3-10 s; CTest starts the costliest first.
gtest_discover_tests(ch6_runs DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit TIMEOUT 900 COST 10)
# The results script's acceptance checks on synthetic summaries (they must be able to fail).
add_test(NAME ch6_results_selftest COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/chapters/ch6/ch6_results.py --self-test)
set_tests_properties(ch6_results_selftest PROPERTIES LABELS unit TIMEOUT 60)
# report_figures.py through tools/report.py on a synthetic chapter-6 run (77: numpy/matplotlib missing).
add_test(NAME ch6_report_figures COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/test_report_figures.py)
set_tests_properties(ch6_report_figures PROPERTIES LABELS unit TIMEOUT 300 SKIP_RETURN_CODE 77)
