# Google Benchmark of the LMI designs (docs/performance.md). Not part of ctest
# and not built by default: cmake --build build --target bench_lmi_design
add_executable(bench_lmi_design EXCLUDE_FROM_ALL bench_lmi_design.cpp)
target_link_libraries(bench_lmi_design PRIVATE resbed_chapters benchmark::benchmark)
target_compile_definitions(bench_lmi_design PRIVATE RESBED_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
