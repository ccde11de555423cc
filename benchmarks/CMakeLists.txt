# Google Benchmark micro-benchmarks of the hot loops (not tests: run build/bin/cspm_microbench by
# hand; ctest only checks that it runs). The plugins are loaded from the build tree, as in a run.
find_package(benchmark REQUIRED)
file(GLOB CSPM_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(cspm_microbench ${CSPM_BENCH_SOURCES})
target_link_libraries(cspm_microbench PRIVATE cspm_core cspm_warnings benchmark::benchmark_main)
target_include_directories(cspm_microbench PRIVATE ${PROJECT_SOURCE_DIR}/core/internal)
target_compile_definitions(cspm_microbench PRIVATE BOOST_BIND_GLOBAL_PLACEHOLDERS)
foreach(family IN LISTS CSPM_PLUGIN_FAMILIES)
  if(TARGET cspm_${family})
    add_dependencies(cspm_microbench cspm_${family})
  endif()
endforeach()
if(CSPM_BUILD_TESTS)
  # Smoke test only (no timing is checked): the benchmarks of 10^4 particles run once each.
  add_test(NAME Benchmarks.MicrobenchRuns
    COMMAND cspm_microbench --benchmark_filter=/100$ --benchmark_min_time=0.001)
endif()
