# attacker: pure model/algorithm classes in resbed_attacker_lib (no DDS, no clock, no I/O
# except the node shell), and the process executable resbed-attacker.
file(GLOB resbed_attacker_lib_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM resbed_attacker_lib_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(resbed_attacker_lib STATIC ${resbed_attacker_lib_SOURCES})
target_include_directories(resbed_attacker_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(resbed_attacker_lib PUBLIC resbed_core PRIVATE muparser::muparser)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  add_executable(resbed-attacker main.cpp)
  target_link_libraries(resbed-attacker PRIVATE resbed_attacker_lib CLI11::CLI11)
endif()
