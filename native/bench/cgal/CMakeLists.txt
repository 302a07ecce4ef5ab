# CGAL's mean-curvature-flow skeleton, for a side-by-side comparison with ours
# (tools/cgal_compare.py, docs/stages/skeleton_vs_cgal.md). Built only where CGAL is installed
# (Debian: libcgal-dev); CI has no CGAL and skips it. Standalone: CGAL + Eigen only, no link to
# the project's libraries, so `--target segtransfer_cgal_skeleton` builds nothing else.
find_package(CGAL QUIET)
if(NOT CGAL_FOUND)
  message(STATUS "CGAL not found: skipping segtransfer_cgal_skeleton (install libcgal-dev to build it)")
  return()
endif()
include(CGAL_Eigen3_support)
if(NOT TARGET CGAL::Eigen3_support)
  message(STATUS "CGAL found but not its Eigen 3 support: skipping segtransfer_cgal_skeleton")
  return()
endif()
add_executable(segtransfer_cgal_skeleton ${CMAKE_CURRENT_SOURCE_DIR}/cgal_skeleton.cpp)
target_compile_options(segtransfer_cgal_skeleton PRIVATE ${SEGTRANSFER_WARNINGS})
target_link_libraries(segtransfer_cgal_skeleton PRIVATE CGAL::CGAL CGAL::Eigen3_support)
set_target_properties(segtransfer_cgal_skeleton PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
message(STATUS "CGAL ${CGAL_VERSION} found: building segtransfer_cgal_skeleton")
