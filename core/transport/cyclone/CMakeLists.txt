# Cyclone DDS backend (owner: cyclone backend). Generates C from
# idl/resbed.idl with idlc -x final at build time into the build tree.
add_library(resbed_transport_cyclone STATIC cyclone_transport.cpp)
target_include_directories(resbed_transport_cyclone PRIVATE ${CMAKE_SOURCE_DIR}/core/include)
target_link_libraries(resbed_transport_cyclone PRIVATE CycloneDDS::ddsc Eigen3::Eigen)
