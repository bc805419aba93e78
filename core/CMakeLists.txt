# resbed_core: scenario model, transport interface and backends, lockstep
# protocol, CVODE wrapper, LMI layer, recording. Sources are picked up by
# folder so that a file per concept needs no CMake edit.
add_subdirectory(transport/fastdds)
add_subdirectory(transport/cyclone)

file(GLOB RESBED_CORE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/transport/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/transport/inproc/*.cpp)

add_library(resbed_core SHARED ${RESBED_CORE_SOURCES})
target_include_directories(resbed_core PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${CMAKE_CURRENT_SOURCE_DIR}/transport)
target_link_libraries(resbed_core
  PUBLIC Eigen3::Eigen Threads::Threads spdlog::spdlog nlohmann_json::nlohmann_json CLI11::CLI11
  PRIVATE resbed_transport_fastdds resbed_transport_cyclone
          yaml-cpp muparser::muparser
          SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
          sdp lapack blas m)
