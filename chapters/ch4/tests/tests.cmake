# Chapter 4 tests beyond the GoogleTest executables (included by chapters/CMakeLists.txt).
# The chapter's agent algorithm in CI's sanitizer pass (cmake/ResbedProcess.cmake).
resbed_sanitizer_unit_tests(test_event_resilient)
# The same cross-check for the chapter-4 design (Theorem 4.5.1, kind event_resilient).
add_test(NAME lmi_crosscheck_cvxopt_event_resilient
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/lmi_crosscheck.py --resbed $<TARGET_FILE:resbed>
                 --kind event_resilient --scenario ${CMAKE_SOURCE_DIR}/chapters/ch4/tests/fixtures/good/ch4_grid_design.yaml)
# COST: about its seconds on the 2-core CI machine (CTest starts the costliest first: tests/integration/mp_support.py).
set_tests_properties(lmi_crosscheck_cvxopt_event_resilient PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS "unit;lmi" COST 75)

