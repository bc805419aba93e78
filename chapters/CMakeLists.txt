# One library per chapter folder chapters/chN (every *.cpp below it except
# tests/ and tools/, found recursively: a new file builds without a CMake
# edit), its unit tests (chapters/chN/tests/test_*.cpp), its tools (each
# chapters/chN/tools/<name>.cpp with a main() becomes build/bin/<name>), and
# resbed_chapters (all.cpp),
# which registers the reference kinds and every chapter's kinds. A new
# chapter folder needs no edit here either: it must hold register.cpp with
# its register_kinds() and be listed in all.cpp.
file(GLOB chapter_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ch*)
set(chapter_libs)
foreach(dir ${chapter_dirs})
  if(NOT IS_DIRECTORY ${dir})
    continue()
  endif()
  get_filename_component(name ${dir} NAME)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${dir}/*.cpp)
  list(FILTER sources EXCLUDE REGEX "/(tests|tools)/")
  add_library(resbed_${name} STATIC ${sources})
  target_include_directories(resbed_${name} PUBLIC ${CMAKE_SOURCE_DIR})
  target_link_libraries(resbed_${name} PUBLIC resbed_plant_lib resbed_agents_lib resbed_attacker_lib resbed_core)
  list(APPEND chapter_libs resbed_${name})
  file(GLOB tools CONFIGURE_DEPENDS ${dir}/tools/*.cpp)
  foreach(tool ${tools})
    get_filename_component(tool_name ${tool} NAME_WE)
    add_executable(${tool_name} ${tool})
    target_link_libraries(${tool_name} PRIVATE resbed_chapters CLI11::CLI11)
  endforeach()
  if(RESBED_BUILD_TESTS)
    # Further tests of the chapter (CVXOPT cross-checks, results scripts) and
    # its resbed_sanitizer_unit_tests(), before the unit tests are labelled.
    if(EXISTS ${dir}/tests/tests.cmake)
      include(${dir}/tests/tests.cmake)
    endif()
    file(GLOB tests CONFIGURE_DEPENDS ${dir}/tests/test_*.cpp)
    resbed_unit_tests(${tests})
  endif()
endforeach()

add_library(resbed_chapters STATIC all.cpp)
target_include_directories(resbed_chapters PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(resbed_chapters PUBLIC ${chapter_libs} resbed_python resbed_plant_lib resbed_agents_lib resbed_attacker_lib resbed_core)
