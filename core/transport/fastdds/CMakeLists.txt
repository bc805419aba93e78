# Fast DDS backend (owner: fastdds backend). Generates C++ from idl/resbed.idl
# with fastddsgen at build time into the build tree.
add_library(resbed_transport_fastdds STATIC fastdds_transport.cpp)
target_include_directories(resbed_transport_fastdds PRIVATE ${CMAKE_SOURCE_DIR}/core/include)
target_link_libraries(resbed_transport_fastdds PRIVATE fastrtps fastcdr Eigen3::Eigen)
