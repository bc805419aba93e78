# Chapter 5 tests beyond the GoogleTest executables (included by chapters/CMakeLists.txt).
# The chapter's agent algorithm in CI's sanitizer pass (cmake/ResbedProcess.cmake).
resbed_sanitizer_unit_tests(test_ch5_secure_arm_agent)
# The report figure plugin on two short inproc runs (no network: inproc transport).
add_test(NAME ch5_report_figures
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/chapters/ch5/tests/check_report_figures.py
                 --resbed $<TARGET_FILE:resbed>)
set_tests_properties(ch5_report_figures PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS unit COST 20)
# The results script's acceptance checks and claims on synthetic summaries: each must fail on its own mutation.
add_test(NAME ch5_results_selftest COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/chapters/ch5/ch5_results.py --self-test)
set_tests_properties(ch5_results_selftest PROPERTIES LABELS unit TIMEOUT 60)
# The shells (resbed run --transport inproc) and the sample-free reference
# (resbed reference) on shortened runs of scenarios/ch5_*.yaml over several seeds.
add_executable(ch5_runs ${CMAKE_CURRENT_LIST_DIR}/shell_and_reference_runs.cpp)
target_link_libraries(ch5_runs PRIVATE resbed_launcher resbed_test_main GTest::gtest)
target_compile_definitions(ch5_runs PRIVATE RESBED_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# COST: every case runs whole scenarios (10-25 s on the 2-core CI machine); CTest starts the costliest first.
gtest_discover_tests(ch5_runs DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit TIMEOUT 900 COST 15)
