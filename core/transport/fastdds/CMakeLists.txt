# Fast DDS backend (owner: fastdds backend). Generates C++ from idl/resbed.idl
# with fastddsgen at build time into the build tree; generated code is never
# committed and never leaves this library (PRIVATE include dir, static lib
# linked PRIVATE into resbed_core).
#
# Plain fastddsgen (no -typeobject, no -typeros2) so the wire representation
# matches `idlc -x final`. `-cs` is required: IDL identifiers are
# case-insensitive by default and fastddsgen 2.3 rejects the member `header`
# of type `Header` as a redefinition; -cs only changes parsing, not the
# generated type names ("resbed_wire::Measurement", ...).
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

set(RESBED_FASTDDS_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
get_filename_component(RESBED_IDL_STEM ${RESBED_IDL_FILE} NAME_WE)
set(RESBED_FASTDDS_GEN_SOURCES
  ${RESBED_FASTDDS_GEN_DIR}/${RESBED_IDL_STEM}.cxx
  ${RESBED_FASTDDS_GEN_DIR}/${RESBED_IDL_STEM}PubSubTypes.cxx)
set(RESBED_FASTDDS_GEN_HEADERS
  ${RESBED_FASTDDS_GEN_DIR}/${RESBED_IDL_STEM}.h
  ${RESBED_FASTDDS_GEN_DIR}/${RESBED_IDL_STEM}PubSubTypes.h)

add_custom_command(
  OUTPUT ${RESBED_FASTDDS_GEN_SOURCES} ${RESBED_FASTDDS_GEN_HEADERS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${RESBED_FASTDDS_GEN_DIR}
  COMMAND ${FASTDDSGEN_EXECUTABLE} -cs -replace -d ${RESBED_FASTDDS_GEN_DIR} ${RESBED_IDL_FILE}
  DEPENDS ${RESBED_IDL_FILE}
  COMMENT "fastddsgen: generating Fast DDS types from ${RESBED_IDL_FILE}"
  VERBATIM)

add_library(resbed_transport_fastdds STATIC
  fastdds_transport.cpp
  fastdds_wire.cpp
  ${RESBED_FASTDDS_GEN_SOURCES})
set_target_properties(resbed_transport_fastdds PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(resbed_transport_fastdds PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/../../include
  ${RESBED_FASTDDS_GEN_DIR})
target_link_libraries(resbed_transport_fastdds PRIVATE fastrtps fastcdr Eigen3::Eigen)
# Generated code is not ours: keep its warnings out of the build log.
set_source_files_properties(${RESBED_FASTDDS_GEN_SOURCES} PROPERTIES COMPILE_OPTIONS "-w")
