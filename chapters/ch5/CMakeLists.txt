# Chapter 5: secure estimation and control of the robot arm under sparse
# sensor attacks (thesis sections 5.2-5.5). Pure classes in the static
# library resbed_ch5 (every *.cpp here except *_main.cpp), the in-process
# closed-loop tool resbed-ch5-inprocess, and one GoogleTest executable per
# tests/test_*.cpp (CTest names "ch5.<Suite>.<Test>", label unit: ctest -R "^ch5\.").
file(GLOB RESBED_CH5_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER RESBED_CH5_SOURCES EXCLUDE REGEX ".*_main\\.cpp$")
add_library(resbed_ch5 STATIC ${RESBED_CH5_SOURCES})
# "ch5/x.hpp" for the chapter, "plant/plant_model.hpp" while PlantModel still
# lives in plant/ (it moves to core unchanged; robot_arm_model.hpp takes either).
target_include_directories(resbed_ch5 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/.. ${CMAKE_SOURCE_DIR})
target_link_libraries(resbed_ch5 PUBLIC resbed_core)

add_executable(resbed-ch5-inprocess ch5_inprocess_main.cpp)
target_link_libraries(resbed-ch5-inprocess PRIVATE resbed_ch5 CLI11::CLI11)

if(RESBED_BUILD_TESTS)
  include(GoogleTest)
  file(GLOB RESBED_CH5_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.cpp)
  foreach(test_source ${RESBED_CH5_TESTS})
    get_filename_component(test_name ${test_source} NAME_WE)
    set(test_target ch5_${test_name})
    add_executable(${test_target} ${test_source})
    target_link_libraries(${test_target} PRIVATE resbed_ch5 GTest::gtest_main)
    gtest_discover_tests(${test_target} TEST_PREFIX "ch5." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
  endforeach()
endif()
