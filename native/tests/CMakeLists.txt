# One GoogleTest executable per stage folder (tests/<stage>/*_test.cpp), discovered by ctest.
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB fixture_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/*.cpp)
list(FILTER fixture_sources EXCLUDE REGEX ".*_main\\.cpp$")
if(fixture_sources)
  add_library(segtransfer_fixtures STATIC ${fixture_sources})
  target_include_directories(segtransfer_fixtures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(segtransfer_fixtures PRIVATE ${SEGTRANSFER_WARNINGS})
  target_link_libraries(segtransfer_fixtures PUBLIC segtransfer_all PRIVATE OpenVDB::openvdb TBB::tbb)
else()
  add_library(segtransfer_fixtures INTERFACE)
  target_include_directories(segtransfer_fixtures INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(segtransfer_fixtures INTERFACE segtransfer_all)
endif()

# The shape generator as a program (demo example meshes, benchmark fixtures).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/shapes_main.cpp)
  add_executable(segtransfer_shapes fixtures/shapes_main.cpp)
  target_link_libraries(segtransfer_shapes PRIVATE segtransfer_fixtures CLI11::CLI11)
  set_target_properties(segtransfer_shapes PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()

# The bad-input corpus is generated (tools/make_corpus.py, standard-library Python), not committed.
find_program(SEGTRANSFER_PYTHON3 NAMES python3 REQUIRED)
add_custom_command(
  OUTPUT ${CMAKE_BINARY_DIR}/corpus/manifest.json
  COMMAND ${SEGTRANSFER_PYTHON3} ${CMAKE_SOURCE_DIR}/tools/make_corpus.py --out ${CMAKE_BINARY_DIR}/corpus
  DEPENDS ${CMAKE_SOURCE_DIR}/tools/make_corpus.py
  COMMENT "Generating the bad-input corpus")
add_custom_target(segtransfer_corpus DEPENDS ${CMAKE_BINARY_DIR}/corpus/manifest.json)

set(SEGTRANSFER_PSB_DIR "${CMAKE_SOURCE_DIR}/../shared/psb" CACHE PATH "Benchmark archives")
file(GLOB stage_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${stage_dirs})
  if(IS_DIRECTORY ${dir})
    get_filename_component(stage ${dir} NAME)
    file(GLOB test_sources CONFIGURE_DEPENDS ${dir}/*_test.cpp)
    if(test_sources)
      add_executable(test_${stage} ${test_sources})
      target_compile_options(test_${stage} PRIVATE ${SEGTRANSFER_WARNINGS})
      target_link_libraries(test_${stage} PRIVATE segtransfer_fixtures GTest::gtest_main)
      target_compile_definitions(test_${stage} PRIVATE
        SEGTRANSFER_SOURCE_DIR="${CMAKE_SOURCE_DIR}" SEGTRANSFER_BINARY_DIR="${CMAKE_BINARY_DIR}")
      add_dependencies(test_${stage} segtransfer_corpus)
      gtest_discover_tests(test_${stage} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${stage})
    endif()
  endif()
endforeach()

# The corpus entries marked slow (the 1M-face target) skip unless SEGTRANSFER_SLOW is set; this
# test runs them, under the label `slow` (tools/test.sh runs `ctest -LE slow`; run it with
# `ctest -L slow`).
if(TARGET test_reliability)
  add_test(NAME reliability.slow_corpus_entries
           COMMAND test_reliability --gtest_filter=*one_million_faces*)
  set_tests_properties(reliability.slow_corpus_entries PROPERTIES
    LABELS "reliability;slow" ENVIRONMENT SEGTRANSFER_SLOW=1 TIMEOUT 900)
endif()
