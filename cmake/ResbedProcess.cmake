# resbed_process(LIBRARY lib EXECUTABLE exe [PRIVATE_LIBS ...])
#
# One process folder (plant/, agents/, attacker/): every *.cpp except main.cpp
# goes into the static library LIBRARY (the pure classes and the node shell,
# included as "<folder>/x.hpp" and linked into the launcher for inproc runs),
# and main.cpp becomes the process executable EXECUTABLE.
function(resbed_process)
  cmake_parse_arguments(ARG "" "LIBRARY;EXECUTABLE" "PRIVATE_LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  list(REMOVE_ITEM sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  add_library(${ARG_LIBRARY} STATIC ${sources})
  target_include_directories(${ARG_LIBRARY} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_link_libraries(${ARG_LIBRARY} PUBLIC resbed_core PRIVATE ${ARG_PRIVATE_LIBS})
  add_executable(${ARG_EXECUTABLE} main.cpp)
  target_link_libraries(${ARG_EXECUTABLE} PRIVATE ${ARG_LIBRARY} CLI11::CLI11)
endfunction()
