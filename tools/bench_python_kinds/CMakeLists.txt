# Google Benchmark of one agent step, the C++ kind luenberger against the numpy
# Luenberger of examples/python through agent kind python (docs/performance.md,
# "Python kinds"). Not part of ctest and not built by default:
#   cmake --build build --target bench_python_kinds && build/bin/bench_python_kinds
add_executable(bench_python_kinds EXCLUDE_FROM_ALL bench_python_kinds.cpp)
target_link_libraries(bench_python_kinds PRIVATE resbed_chapters benchmark::benchmark)
target_compile_definitions(bench_python_kinds PRIVATE RESBED_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
