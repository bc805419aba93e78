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

# Provenance (resbed/provenance.hpp): the release, build type and library
# versions at configure time; the git commit and dirty flag at build time, in
# one generated file that changes only when they do (cmake/ResbedRevision.cmake).
set(RESBED_BUILD_TYPE_TEXT "${CMAKE_BUILD_TYPE}")
configure_file(generated/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/include/resbed/version.hpp @ONLY)
configure_file(generated/provenance_config.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/provenance_config.cpp @ONLY)
set(RESBED_REVISION_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/generated/git_revision.cpp)
add_custom_target(resbed_git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${RESBED_REVISION_SOURCE}
          -P ${CMAKE_SOURCE_DIR}/cmake/ResbedRevision.cmake
  BYPRODUCTS ${RESBED_REVISION_SOURCE}
  COMMENT "resbed: git revision"
  VERBATIM)

add_library(resbed_core SHARED ${RESBED_CORE_SOURCES}
  ${CMAKE_CURRENT_BINARY_DIR}/generated/provenance_config.cpp ${RESBED_REVISION_SOURCE})
add_dependencies(resbed_core resbed_git_revision)
target_include_directories(resbed_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/transport>)
target_link_libraries(resbed_core
  PUBLIC Eigen3::Eigen Threads::Threads spdlog::spdlog nlohmann_json::nlohmann_json CLI11::CLI11
  PRIVATE resbed_transport_fastdds resbed_transport_cyclone OpenSSL::Crypto ${CMAKE_DL_LIBS}
          yaml-cpp muparser::muparser
          SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
          sdp lapack blas m)

# The installed package (cmake --install build --prefix P): the public
# headers, libresbed_core.so and resbedConfig.cmake with the target
# resbed::core and resbed_add_plugin() (docs/extending.md). Only resbed_core
# is a library of the package: it holds the registry, so a plugin and the
# programs share one (resbed/plugin.hpp); the static libraries of plant/,
# agents/, attacker/ and chapters/ are the programs' own.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set_target_properties(resbed_core PROPERTIES EXPORT_NAME core)
target_include_directories(resbed_core INTERFACE $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(TARGETS resbed_core EXPORT resbedTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/resbed DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/include/resbed/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/resbed)
set(RESBED_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/resbed)
install(EXPORT resbedTargets NAMESPACE resbed:: DESTINATION ${RESBED_CMAKE_DIR})
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/resbedConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/resbedConfig.cmake INSTALL_DESTINATION ${RESBED_CMAKE_DIR}
  PATH_VARS CMAKE_INSTALL_BINDIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/resbedConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/resbedConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/resbedConfigVersion.cmake
        ${CMAKE_SOURCE_DIR}/cmake/ResbedPlugin.cmake DESTINATION ${RESBED_CMAKE_DIR})
