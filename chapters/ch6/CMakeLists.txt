# Chapter 6 (thesis §6.2-6.5): event-triggered containment control of
# heterogeneous MIMO agents with unknown-direction actuator faults.
# resbed_ch6: the pure classes (models, filters, design, metrics, in-process
# harness); every tests/test_*.cpp is its own GoogleTest executable;
# tests/tests.cmake builds ch6_inprocess (the closed loop in one process).
# Same layout as the folder-globbing chapters/CMakeLists.txt of the new
# architecture, so that this file and the top-level add_subdirectory line can
# simply be dropped there.
file(GLOB RESBED_CH6_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(resbed_ch6 STATIC ${RESBED_CH6_SOURCES})
target_include_directories(resbed_ch6 PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(resbed_ch6 PUBLIC resbed_core)
include(${CMAKE_CURRENT_SOURCE_DIR}/tests/tests.cmake)

if(RESBED_BUILD_TESTS)
  include(GoogleTest)
  file(GLOB RESBED_CH6_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.cpp)
  foreach(test_source ${RESBED_CH6_TESTS})
    get_filename_component(test_name ${test_source} NAME_WE)
    add_executable(${test_name} ${test_source})
    target_link_libraries(${test_name} PRIVATE resbed_ch6 GTest::gtest_main)
    gtest_discover_tests(${test_name} TEST_PREFIX "ch6." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
  endforeach()
endif()
