# One static library per pipeline stage; a stage links only the stages before it.
# Sources are every .cpp in the stage folder, so adding a file needs no CMake edit.
function(segtransfer_stage name)
  cmake_parse_arguments(ARG "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/segtransfer/${name}/*.cpp)
  if(NOT sources)  # a stage not written yet: headers only
    add_library(segtransfer_${name} INTERFACE)
    target_include_directories(segtransfer_${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(segtransfer_${name} INTERFACE ${ARG_DEPS})
    return()
  endif()
  add_library(segtransfer_${name} STATIC ${sources})
  target_include_directories(segtransfer_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(segtransfer_${name} PRIVATE ${SEGTRANSFER_WARNINGS})
  target_link_libraries(segtransfer_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
endfunction()

segtransfer_stage(core DEPS Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)
segtransfer_stage(mesh DEPS segtransfer_core PRIVATE_DEPS OpenMeshCore)
segtransfer_stage(eval DEPS segtransfer_mesh)
segtransfer_stage(align DEPS segtransfer_mesh PRIVATE_DEPS nanoflann::nanoflann embree TBB::tbb)
segtransfer_stage(analysis DEPS segtransfer_mesh PRIVATE_DEPS TBB::tbb nanoflann::nanoflann)
segtransfer_stage(skeleton DEPS segtransfer_analysis PRIVATE_DEPS TBB::tbb nanoflann::nanoflann)
segtransfer_stage(correspond DEPS segtransfer_skeleton PRIVATE_DEPS TBB::tbb)
segtransfer_stage(proxy DEPS segtransfer_mesh PRIVATE_DEPS segtransfer_analysis segtransfer_align
                  OpenVDB::openvdb TBB::tbb)
segtransfer_stage(transfer DEPS segtransfer_correspond segtransfer_align segtransfer_eval
                  segtransfer_proxy
                  PRIVATE_DEPS TBB::tbb embree Boost::graph nanoflann::nanoflann)

target_compile_definitions(segtransfer_transfer PRIVATE
  SEGTRANSFER_PRESET_DIR="${PROJECT_SOURCE_DIR}/presets")

# Everything, for the CLI, the Python module and the tests.
add_library(segtransfer_all INTERFACE)
target_link_libraries(segtransfer_all INTERFACE segtransfer_transfer segtransfer_proxy)
