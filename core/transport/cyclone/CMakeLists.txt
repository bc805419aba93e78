# Cyclone DDS backend (owner: cyclone backend). Generates C from
# idl/resbed.idl with idlc -x final at build time into the build tree
# (${CMAKE_CURRENT_BINARY_DIR}/generated); generated code is never committed
# and its headers stay private to this library.
#
# idlc_generate() of CycloneDDS 0.10 would support -x via
# DEFAULT_EXTENSIBILITY, but it always writes into CMAKE_CURRENT_BINARY_DIR;
# a plain custom command keeps the output in generated/ and the flags explicit.
if(CMAKE_CROSSCOMPILING OR NOT TARGET CycloneDDS::idlc)
  find_program(RESBED_IDLC_EXECUTABLE idlc REQUIRED)
  set(_resbed_idlc ${RESBED_IDLC_EXECUTABLE})
  set(_resbed_idlc_depends "")
else()
  set(_resbed_idlc CycloneDDS::idlc)
  set(_resbed_idlc_depends CycloneDDS::idlc)
endif()

set(RESBED_CYCLONE_GENERATED_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
get_filename_component(_resbed_idl_name ${RESBED_IDL_FILE} NAME_WE)
set(RESBED_CYCLONE_GENERATED
  ${RESBED_CYCLONE_GENERATED_DIR}/${_resbed_idl_name}.c
  ${RESBED_CYCLONE_GENERATED_DIR}/${_resbed_idl_name}.h)

add_custom_command(
  OUTPUT ${RESBED_CYCLONE_GENERATED}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${RESBED_CYCLONE_GENERATED_DIR}
  COMMAND ${_resbed_idlc} -x final -o ${RESBED_CYCLONE_GENERATED_DIR} ${RESBED_IDL_FILE}
  DEPENDS ${RESBED_IDL_FILE} ${_resbed_idlc_depends}
  COMMENT "idlc -x final ${RESBED_IDL_FILE} (Cyclone DDS C types)"
  VERBATIM)

add_library(resbed_transport_cyclone STATIC cyclone_transport.cpp cyclone_wire.cpp ${RESBED_CYCLONE_GENERATED})
set_target_properties(resbed_transport_cyclone PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(resbed_transport_cyclone PRIVATE
  ${CMAKE_SOURCE_DIR}/core/include
  ${RESBED_CYCLONE_GENERATED_DIR})
target_link_libraries(resbed_transport_cyclone PRIVATE CycloneDDS::ddsc Eigen3::Eigen)

# DDS Security: Debian installs Cyclone's built-in plugins in a private
# directory beside libddsc (libddsc0debian/); the backend loads them by full path.
find_path(RESBED_CYCLONE_SECURITY_PLUGIN_DIR libdds_security_auth.so
  PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} /usr/lib
  NO_DEFAULT_PATH REQUIRED)
target_compile_definitions(resbed_transport_cyclone PRIVATE
  RESBED_CYCLONE_SECURITY_PLUGIN_DIR="${RESBED_CYCLONE_SECURITY_PLUGIN_DIR}")
