add_subdirectory(launcher)

# Optional: Google Benchmark (libbenchmark-dev) for bench_lmi_design.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_subdirectory(bench_lmi_design)
else()
  message(STATUS "Google Benchmark not found: target bench_lmi_design is not available")
endif()
