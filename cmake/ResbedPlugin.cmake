# resbed_add_plugin(name SOURCES src... [LIBRARIES lib...])
#
# A resbed plugin: a shared library lib<name>.so of kinds, linked against
# resbed::core (the one library that holds the registry the programs use,
# resbed/plugin.hpp) and compiled like resbed itself (C++20,
# -ffp-contract=off: the same floating point on every process). Its sources
# define the entry point with RESBED_PLUGIN(name, register_function). Used by
# resbed's installed package and by its own tests.
function(resbed_add_plugin name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "resbed_add_plugin(${name}): give SOURCES")
  endif()
  add_library(${name} MODULE ${ARG_SOURCES})
  if(TARGET resbed::core)
    target_link_libraries(${name} PRIVATE resbed::core ${ARG_LIBRARIES})
  else()
    target_link_libraries(${name} PRIVATE resbed_core ${ARG_LIBRARIES})
  endif()
  target_compile_features(${name} PRIVATE cxx_std_20)
  target_compile_options(${name} PRIVATE -ffp-contract=off)
  set_target_properties(${name} PROPERTIES PREFIX "lib" CXX_EXTENSIONS OFF CXX_VISIBILITY_PRESET hidden)
endfunction()
