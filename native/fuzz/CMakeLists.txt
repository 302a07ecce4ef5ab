# libFuzzer harnesses (clang only), built in the sanitizer build beside the tests:
#   cmake --preset asan && cmake --build build/asan --target fuzz_all
#   build/asan/bin/fuzz_off native/fuzz/corpus/off -max_total_time=60
# The stage libraries get coverage instrumentation (-fsanitize=fuzzer-no-link); each harness
# links libFuzzer's main. See docs/reliability.md.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SEGTRANSFER_FUZZ needs clang (CXX=clang++), found ${CMAKE_CXX_COMPILER_ID}")
endif()

foreach(stage core mesh eval align analysis skeleton correspond proxy transfer)
  if(TARGET segtransfer_${stage})
    get_target_property(kind segtransfer_${stage} TYPE)
    if(NOT kind STREQUAL "INTERFACE_LIBRARY")
      target_compile_options(segtransfer_${stage} PRIVATE -fsanitize=fuzzer-no-link)
    endif()
  endif()
endforeach()

# fuzz_off, fuzz_obj and fuzz_ply are one source (fuzz_mesh_file.cpp) built per file extension.
set(harnesses intake off obj ply seg labels_txt transfer skeleton)
set(mesh_file_harnesses off obj ply)
add_custom_target(fuzz_all)
foreach(h ${harnesses})
  if(h IN_LIST mesh_file_harnesses)
    add_executable(fuzz_${h} fuzz_mesh_file.cpp)
    target_compile_definitions(fuzz_${h} PRIVATE FUZZ_MESH_EXTENSION="${h}")
  else()
    add_executable(fuzz_${h} fuzz_${h}.cpp)
  endif()
  target_compile_options(fuzz_${h} PRIVATE ${SEGTRANSFER_WARNINGS} -fsanitize=fuzzer)
  target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${h} PRIVATE segtransfer_all)
  set_target_properties(fuzz_${h} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  add_dependencies(fuzz_all fuzz_${h})
endforeach()
