cmake_minimum_required(VERSION 3.25)
project(resbed VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

# Every executable lands in build/bin, every library in build/lib.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_BUILD_RPATH ${CMAKE_BINARY_DIR}/lib)
# Installed programs find libresbed_core.so beside them (cmake --install).
set(CMAKE_INSTALL_RPATH "$ORIGIN/../lib")

option(RESBED_BUILD_TESTS "Build the test suite" ON)

# Link with lld where it is installed (Debian's lld, tools/install-deps.sh):
# each test executable links every chapter statically, and relinking all of
# them took 80 s of CPU with the default linker against 39 s with lld
# (docs/performance.md, "Build time"). The linker does not change the code.
include(CheckLinkerFlag)
check_linker_flag(CXX "-fuse-ld=lld" RESBED_HAVE_LLD)
if(RESBED_HAVE_LLD)
  add_link_options(-fuse-ld=lld)
endif()

# Bit-identical results need the same floating point code path everywhere:
# no fast-math, no FMA contraction differences between translation units.
add_compile_options(-Wall -Wextra -ffp-contract=off)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(muparser REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(CycloneDDS 0.10 REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)  # DDS Security material (core/src/security_material.cpp), SHA-256 of plugins (summary.json)

if(RESBED_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # Every test executable runs, and is listed by gtest_discover_tests, inside
  # a private network namespace (tools/netns-run.sh; plain loopback where
  # namespaces are not available): the DDS tests of the parallel suite
  # (tools/run-tests.sh runs ctest -j) never meet each other's participants,
  # and no test traffic leaves the namespace.
  set(CMAKE_CROSSCOMPILING_EMULATOR ${CMAKE_SOURCE_DIR}/tools/netns-run.sh)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(ResbedProcess)
include(ResbedPlugin)
include(GNUInstallDirs)

if(RESBED_BUILD_TESTS)
  # main() of every unit test: registers the kinds, then runs GoogleTest.
  add_library(resbed_test_main STATIC tests/test_main.cpp)
  target_include_directories(resbed_test_main PUBLIC ${CMAKE_SOURCE_DIR})
  target_link_libraries(resbed_test_main PUBLIC GTest::gtest PRIVATE resbed_chapters)
endif()
add_subdirectory(idl)
add_subdirectory(core)
add_subdirectory(plant)
add_subdirectory(agents)
add_subdirectory(attacker)
add_subdirectory(rogue)
add_subdirectory(python)
add_subdirectory(chapters)
add_subdirectory(tools)

# What a run needs (tools/run-flagship.sh builds only this): the launcher and
# the three process programs and the outsider of rogue_participant attacks
# (resbed-rogue) with the libraries they link; no test, tool or benchmark.
# The test command (tools/run-tests.sh) builds everything.
add_custom_target(programs)
add_dependencies(programs resbed resbed-plant resbed-agent resbed-attacker resbed-rogue)
# The package (cmake --install build --prefix P): these five programs, and
# from core/ the library, headers and CMake package of plugins.
install(TARGETS resbed resbed-plant resbed-agent resbed-attacker resbed-rogue RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(RESBED_BUILD_TESTS)
  add_subdirectory(tests)
  # What CI builds under the sanitizers (build preset asan): the processes,
  # the launcher, the unit tests of the global property
  # RESBED_SANITIZER_UNIT_TESTS (cmake/ResbedProcess.cmake and the chapters'
  # tests/tests.cmake) and the canary of mp_asan_smoke; a misspelt name fails
  # at generate time.
  get_property(sanitizer_unit_tests GLOBAL PROPERTY RESBED_SANITIZER_UNIT_TESTS)
  add_custom_target(sanitizer_subset)
  add_dependencies(sanitizer_subset programs sanitizer_canary ${sanitizer_unit_tests})
endif()
