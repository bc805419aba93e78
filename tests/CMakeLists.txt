# Unit tests of the generic parts: every tests/unit/test_*.cpp is its own
# GoogleTest executable (chapter tests live in chapters/chN/tests/, see
# chapters/CMakeLists.txt); resbed_unit_tests() is in cmake/ResbedProcess.cmake.
file(GLOB RESBED_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp)
resbed_unit_tests(${RESBED_UNIT_TESTS})

add_subdirectory(fmu)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/integration/CMakeLists.txt)
  add_subdirectory(integration)
endif()

# The fuzz regression corpus of issue 15 (tests/fixtures/fuzz/, docs/failure-modes.md):
# every entry ends in its expected exit code and file:line: key message, under
# RLIMIT_AS and a wall-time limit per entry, never in a signal, an uncaught
# exception, a hang or memory exhaustion. A fixed build takes a few seconds.
add_test(NAME fuzz_corpus
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/fuzz_corpus.py --resbed $<TARGET_FILE:resbed>)
set_tests_properties(fuzz_corpus PROPERTIES TIMEOUT 300 LABELS "unit;fuzz;sanitizer" COST 15)

# CVXOPT cross-check of the LMI designs (tools/lmi_crosscheck.py, docs/lmi.md);
# exit code 77 (CVXOPT not installed) is reported by CTest as skipped.
add_test(NAME lmi_crosscheck_cvxopt
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/lmi_crosscheck.py --resbed $<TARGET_FILE:resbed>
                 --scenario ${CMAKE_SOURCE_DIR}/scenarios/grid_luenberger.yaml)
# COST (here and below): about its seconds on the 2-core CI machine; CTest
# starts the costliest tests first (tests/integration/mp_support.py, `cost`).
set_tests_properties(lmi_crosscheck_cvxopt PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS "unit;lmi" COST 35)

# tools/report.py on synthetic run directories (chapter 3 and 4 internals, a
# partial and a broken run), directly and through `resbed report`
# (docs/report.md); exit code 77 (numpy/matplotlib missing) is a skip.
add_test(NAME report_py
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/test_report.py --resbed $<TARGET_FILE:resbed>)
set_tests_properties(report_py PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS unit COST 120)

# docs/results.md's index is what the chapters' RESULTS.md claims tables say
# (tools/results_index.py); tools/runreader on its own (tools/test_runreader.py).
add_test(NAME results_index COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/results_index.py --check)
set_tests_properties(results_index PROPERTIES LABELS unit TIMEOUT 60)
add_test(NAME runreader_py COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/test_runreader.py)
set_tests_properties(runreader_py PROPERTIES LABELS unit TIMEOUT 60)

# Deliberate defects for the sanitizer pass (tests/sanitizer_canary.cpp, mp_asan_smoke).
add_executable(sanitizer_canary ${CMAKE_CURRENT_SOURCE_DIR}/sanitizer_canary.cpp)

# The toy chapter (tests/toy_chapter/toy_kinds.hpp): kinds registered by the
# test itself, run through the real shells on the inproc bus.
add_library(resbed_toy_chapter STATIC ${CMAKE_CURRENT_SOURCE_DIR}/toy_chapter/toy_kinds.cpp)
target_include_directories(resbed_toy_chapter PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(resbed_toy_chapter PUBLIC resbed_core)
add_executable(test_toy_chapter ${CMAKE_CURRENT_SOURCE_DIR}/toy_chapter/test_toy_chapter.cpp)
target_link_libraries(test_toy_chapter PRIVATE resbed_toy_chapter resbed_launcher resbed_test_main GTest::gtest)
target_compile_definitions(test_toy_chapter PRIVATE RESBED_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
resbed_unit_test_label(test_toy_chapter toy_label)
gtest_discover_tests(test_toy_chapter DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${toy_label})

# Plant kind fmu (plant/fmu/): its tests are part of test_plant and use the
# test FMUs of tests/fmu/.
target_sources(test_plant PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/unit/fmu/test_fmu_plant.cpp)
target_compile_definitions(test_plant PRIVATE RESBED_FMU_DIR="${CMAKE_BINARY_DIR}/fmu")
add_dependencies(test_plant test_fmus)
