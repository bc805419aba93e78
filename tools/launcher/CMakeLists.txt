# resbed: the launcher/CLI. Links every node library so that the inproc
# transport can run all nodes as threads of this one process.
add_executable(resbed main.cpp run_command.cpp design_command.cpp ch3_design_command.cpp sdp_export.cpp report_command.cpp process_supervisor.cpp progress.cpp)
target_include_directories(resbed PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(resbed PRIVATE resbed_plant_lib resbed_agents_lib resbed_attacker_lib resbed_core CLI11::CLI11)
# `resbed report` runs tools/report.py of this source tree (report_command.hpp).
target_compile_definitions(resbed PRIVATE RESBED_TOOLS_DIR="${CMAKE_SOURCE_DIR}/tools")
