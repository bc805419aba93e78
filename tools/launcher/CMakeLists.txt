# resbed: the launcher/CLI. Links every node library and every chapter so
# that the inproc transport can run all nodes as threads of this one process.
file(GLOB RESBED_LAUNCHER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(resbed ${RESBED_LAUNCHER_SOURCES})
target_include_directories(resbed PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(resbed PRIVATE resbed_chapters resbed_plant_lib resbed_agents_lib resbed_attacker_lib resbed_core CLI11::CLI11)
# `resbed report` runs tools/report.py of this source tree (report_command.hpp).
target_compile_definitions(resbed PRIVATE RESBED_TOOLS_DIR="${CMAKE_SOURCE_DIR}/tools")
