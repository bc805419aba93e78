add_subdirectory(launcher)

# Optional: Google Benchmark (libbenchmark-dev) for bench_lmi_design.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_subdirectory(bench_lmi_design)
  add_subdirectory(bench_python_kinds)
else()
  message(STATUS "Google Benchmark not found: targets bench_lmi_design, bench_python_kinds are not available")
endif()
