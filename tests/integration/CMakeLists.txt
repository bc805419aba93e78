# Multi-process tests: each runs tests/integration/multiprocess.py CASE
# inside its own network namespace (tools/netns-run.sh). The cases are the
# @case functions of tests/integration/cases_*.py and of every chapter's
# chapters/<ch>/tests/multiprocess_cases.py; `multiprocess.py --list` names
# them with their timeout and labels, so a new case or chapter edits no list
# here (the glob and the configure dependency re-run this when they change).
set(RESBED_PY /usr/bin/python3)
set(RESBED_MP ${CMAKE_CURRENT_SOURCE_DIR}/multiprocess.py)
file(GLOB resbed_mp_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cases_*.py
     ${CMAKE_SOURCE_DIR}/chapters/*/tests/multiprocess_cases.py)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${resbed_mp_sources} ${RESBED_MP} ${CMAKE_CURRENT_SOURCE_DIR}/mp_support.py)
execute_process(COMMAND ${RESBED_PY} ${RESBED_MP} --list
                OUTPUT_VARIABLE resbed_mp_cases ERROR_VARIABLE resbed_mp_error RESULT_VARIABLE resbed_mp_result)
if(NOT resbed_mp_result EQUAL 0)
  message(FATAL_ERROR "multiprocess.py --list failed (${resbed_mp_result}): ${resbed_mp_error}")
endif()
string(REPLACE "\n" ";" resbed_mp_cases "${resbed_mp_cases}")
foreach(line IN LISTS resbed_mp_cases)
  if(line STREQUAL "")
    continue()
  endif()
  string(REPLACE " " ";" fields "${line}")
  list(GET fields 0 case)
  list(GET fields 1 timeout)
  list(GET fields 2 labels)
  list(GET fields 3 serial)
  list(GET fields 4 cost)
  string(REPLACE "," ";" labels "${labels}")
  add_test(NAME mp_${case}
           COMMAND ${CMAKE_SOURCE_DIR}/tools/netns-run.sh ${RESBED_PY} ${RESBED_MP} ${case}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  # Each case its own scratch directory: the suite runs in parallel (ctest -j).
  # A case that cannot run here (e.g. no Slurm installed) exits 77: skipped.
  set_tests_properties(mp_${case} PROPERTIES LABELS "${labels}" TIMEOUT ${timeout} SKIP_RETURN_CODE 77 COST ${cost}
                       ENVIRONMENT "RESBED_BIN=${CMAKE_BINARY_DIR}/bin;RESBED_TMP=${CMAKE_BINARY_DIR}/test-runs/${case}")
  if(serial STREQUAL "serial")
    set_tests_properties(mp_${case} PROPERTIES RUN_SERIAL TRUE)
  endif()
endforeach()
# Issue 14: a run split across three network namespaces joined by a bridge
# (tests/integration/three_hosts.py makes its own namespaces), with multicast
# discovery and with unicast peers only; the real-time mode's pacing.
foreach(mode on off)
  add_test(NAME mp_three_hosts_multicast_${mode}
           COMMAND ${RESBED_PY} ${CMAKE_CURRENT_SOURCE_DIR}/three_hosts.py --multicast ${mode}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(mp_three_hosts_multicast_${mode} PROPERTIES LABELS multiprocess TIMEOUT 600 SKIP_RETURN_CODE 77
                       ENVIRONMENT "RESBED_BIN=${CMAKE_BINARY_DIR}/bin;RESBED_TMP=${CMAKE_BINARY_DIR}/test-runs/three_hosts_${mode}")
endforeach()
add_test(NAME mp_realtime
         COMMAND ${CMAKE_SOURCE_DIR}/tools/netns-run.sh ${RESBED_PY} ${CMAKE_CURRENT_SOURCE_DIR}/realtime.py
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
# RUN_SERIAL: it checks the pacing's deadlines against the wall clock.
set_tests_properties(mp_realtime PROPERTIES LABELS multiprocess TIMEOUT 600 RUN_SERIAL TRUE
                     ENVIRONMENT "RESBED_BIN=${CMAKE_BINARY_DIR}/bin;RESBED_TMP=${CMAKE_BINARY_DIR}/test-runs/realtime")
