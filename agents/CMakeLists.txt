# agents: pure model/algorithm classes in resbed_agents_lib (no DDS, no clock, no I/O
# except the node shell), and the process executable resbed-agent.
file(GLOB resbed_agents_lib_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM resbed_agents_lib_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(resbed_agents_lib STATIC ${resbed_agents_lib_SOURCES})
target_include_directories(resbed_agents_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(resbed_agents_lib PUBLIC resbed_core)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  add_executable(resbed-agent main.cpp)
  target_link_libraries(resbed-agent PRIVATE resbed_agents_lib CLI11::CLI11)
endif()
