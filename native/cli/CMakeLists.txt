# The `segtransfer` command: main.cpp dispatches to one cmd_<verb>.cpp per verb.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(segtransfer ${cli_sources})
target_compile_options(segtransfer PRIVATE ${SEGTRANSFER_WARNINGS})
target_link_libraries(segtransfer PRIVATE segtransfer_all CLI11::CLI11 TBB::tbb)
set_target_properties(segtransfer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# `bench --defect` makes its defective meshes with the test fixtures' generator (core types only).
target_sources(segtransfer PRIVATE ${PROJECT_SOURCE_DIR}/native/tests/fixtures/defects.cpp)
target_include_directories(segtransfer PRIVATE ${PROJECT_SOURCE_DIR}/native/tests)
