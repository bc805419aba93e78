# resbed_core: the generic parts only (transport interface and backends,
# lockstep, CVODE and ARKODE wrappers, LMI problem layer and CSDP backend, scenario loader
# framework and kind registry, recording, run summary). Sources are found
# recursively, so a new file in any folder below src/ builds without a CMake
# edit; core names no chapter.
add_subdirectory(transport/fastdds)
add_subdirectory(transport/cyclone)

file(GLOB_RECURSE RESBED_CORE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/transport/inproc/*.cpp)

add_library(resbed_core SHARED ${RESBED_CORE_SOURCES})
target_include_directories(resbed_core PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${CMAKE_CURRENT_SOURCE_DIR}/transport)
target_link_libraries(resbed_core
  PUBLIC Eigen3::Eigen Threads::Threads spdlog::spdlog nlohmann_json::nlohmann_json CLI11::CLI11
  PRIVATE resbed_transport_fastdds resbed_transport_cyclone
          yaml-cpp muparser::muparser
          SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
          sdp lapack blas m OpenSSL::Crypto)
