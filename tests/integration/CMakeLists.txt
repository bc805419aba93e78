# Multi-process tests: each runs tests/integration/multiprocess.py CASE
# inside its own network namespace (tools/netns-run.sh).
set(RESBED_PY /usr/bin/python3)
set(RESBED_MP ${CMAKE_CURRENT_SOURCE_DIR}/multiprocess.py)
foreach(case flagship_transports repeat_identical by_hand kill_agent hang_agent interrupt bad_scenario attack_gallery
             ch4_transports ch4_set design_on_the_fly ch3_transports ch3_set sweep full_length_dds
             ch6_transports ch6_failure)
  add_test(NAME mp_${case}
           COMMAND ${CMAKE_SOURCE_DIR}/tools/netns-run.sh ${RESBED_PY} ${RESBED_MP} ${case}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(mp_${case} PROPERTIES LABELS multiprocess TIMEOUT 600
                       ENVIRONMENT "RESBED_BIN=${CMAKE_BINARY_DIR}/bin;RESBED_TMP=${CMAKE_BINARY_DIR}/test-runs")
endforeach()
# The full flagship on four transports takes several minutes on 2 cores.
set_tests_properties(mp_flagship_transports PROPERTIES TIMEOUT 1500)
set_tests_properties(mp_ch4_set PROPERTIES TIMEOUT 1500)
set_tests_properties(mp_ch3_set PROPERTIES TIMEOUT 1500)
set_tests_properties(mp_sweep mp_full_length_dds PROPERTIES TIMEOUT 1500)
