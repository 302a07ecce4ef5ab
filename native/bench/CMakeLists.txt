# Google Benchmark micro-benchmarks: every native/bench/*_bench.cpp goes into one executable,
# so adding a benchmark needs no CMake edit. Speed goals live here, never in timed tests.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
if(bench_sources)
  add_executable(segtransfer_microbench ${bench_sources})
  target_compile_options(segtransfer_microbench PRIVATE ${SEGTRANSFER_WARNINGS})
  target_link_libraries(segtransfer_microbench PRIVATE
    segtransfer_all segtransfer_fixtures benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(segtransfer_microbench PRIVATE
    SEGTRANSFER_SOURCE_DIR="${segtransfer_SOURCE_DIR}" SEGTRANSFER_BINARY_DIR="${CMAKE_BINARY_DIR}")
  set_target_properties(segtransfer_microbench PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()

# CGAL comparison program, only where CGAL is installed (the folder checks and skips).
add_subdirectory(cgal)
