# Chapter 6 (thesis §6.2-6.5): event-triggered containment control of
# heterogeneous MIMO agents with unknown-direction actuator faults.
# resbed_ch6: the pure classes (models, filters, design, metrics, in-process
# harness); every tests/test_*.cpp is its own GoogleTest executable;
# tools/ch6_inprocess runs the closed loop in one process.
file(GLOB RESBED_CH6_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(resbed_ch6 STATIC ${RESBED_CH6_SOURCES})
target_include_directories(resbed_ch6 PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(resbed_ch6 PUBLIC resbed_core)

add_executable(ch6_inprocess ${CMAKE_CURRENT_SOURCE_DIR}/tools/ch6_inprocess.cpp)
target_link_libraries(ch6_inprocess PRIVATE resbed_ch6)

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
