# The IDL is compiled per vendor inside each backend's CMakeLists
# (core/transport/fastdds, core/transport/cyclone); this only names it.
set(RESBED_IDL_FILE ${CMAKE_CURRENT_SOURCE_DIR}/resbed.idl CACHE INTERNAL "resbed IDL")
