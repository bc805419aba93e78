# Multi-process tests: each runs tests/integration/multiprocess.py CASE
# inside its own network namespace (tools/netns-run.sh).
set(RESBED_PY /usr/bin/python3)
set(RESBED_MP ${CMAKE_CURRENT_SOURCE_DIR}/multiprocess.py)
# The fault tests (docs/failure-modes.md): kill_plant kill_attacker kill_agent
# stop_agent interrupt full_disk concurrent_runs startup_failure; loss (issue 11);
# issue 24: concurrent_outputs interrupt_realtime stop_plant full_disk_sweep output_directories.
foreach(case flagship_transports repeat_identical by_hand kill_agent kill_plant kill_attacker stop_agent interrupt
             full_disk concurrent_runs startup_failure bad_scenario attack_gallery
             ch4_transports ch4_set design_on_the_fly ch3_transports ch3_set sweep full_length_dds loss
             ch5_transports ch5_results ch6_transports ch6_failure
             concurrent_outputs interrupt_realtime stop_plant full_disk_sweep output_directories)
  add_test(NAME mp_${case}
           COMMAND ${CMAKE_SOURCE_DIR}/tools/netns-run.sh ${RESBED_PY} ${RESBED_MP} ${case}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(mp_${case} PROPERTIES LABELS multiprocess TIMEOUT 600
                       ENVIRONMENT "RESBED_BIN=${CMAKE_BINARY_DIR}/bin;RESBED_TMP=${CMAKE_BINARY_DIR}/test-runs")
endforeach()
# The short multi-process run of the sanitizer subset (test preset asan).
add_test(NAME mp_asan_smoke
         COMMAND ${CMAKE_SOURCE_DIR}/tools/netns-run.sh ${RESBED_PY} ${RESBED_MP} asan_smoke
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(mp_asan_smoke PROPERTIES LABELS "multiprocess;sanitizer" TIMEOUT 600
                     ENVIRONMENT "RESBED_BIN=${CMAKE_BINARY_DIR}/bin;RESBED_TMP=${CMAKE_BINARY_DIR}/test-runs")
# The full flagship on four transports takes several minutes on 2 cores.
set_tests_properties(mp_flagship_transports PROPERTIES TIMEOUT 1500)
set_tests_properties(mp_ch4_set PROPERTIES TIMEOUT 1500)
set_tests_properties(mp_ch3_set PROPERTIES TIMEOUT 1500)
set_tests_properties(mp_sweep mp_full_length_dds PROPERTIES TIMEOUT 1500)
# Issue 14: a run split across three network namespaces joined by a bridge
# (tests/integration/three_hosts.py makes its own namespaces), with multicast
# discovery and with unicast peers only; the real-time mode's pacing.
foreach(mode on off)
  add_test(NAME mp_three_hosts_multicast_${mode}
           COMMAND ${RESBED_PY} ${CMAKE_CURRENT_SOURCE_DIR}/three_hosts.py --multicast ${mode}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(mp_three_hosts_multicast_${mode} PROPERTIES LABELS multiprocess TIMEOUT 600 SKIP_RETURN_CODE 77
                       ENVIRONMENT "RESBED_BIN=${CMAKE_BINARY_DIR}/bin;RESBED_TMP=${CMAKE_BINARY_DIR}/test-runs")
endforeach()
add_test(NAME mp_realtime
         COMMAND ${CMAKE_SOURCE_DIR}/tools/netns-run.sh ${RESBED_PY} ${CMAKE_CURRENT_SOURCE_DIR}/realtime.py
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(mp_realtime PROPERTIES LABELS multiprocess TIMEOUT 600
                     ENVIRONMENT "RESBED_BIN=${CMAKE_BINARY_DIR}/bin;RESBED_TMP=${CMAKE_BINARY_DIR}/test-runs")
