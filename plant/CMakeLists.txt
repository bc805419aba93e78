# plant: pure model/algorithm classes in resbed_plant_lib (no DDS, no clock, no I/O
# except the node shell), and the process executable resbed-plant.
file(GLOB resbed_plant_lib_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM resbed_plant_lib_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(resbed_plant_lib STATIC ${resbed_plant_lib_SOURCES})
target_include_directories(resbed_plant_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(resbed_plant_lib PUBLIC resbed_core)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  add_executable(resbed-plant main.cpp)
  target_link_libraries(resbed-plant PRIVATE resbed_plant_lib CLI11::CLI11)
endif()
