# The compiled part of the `segtransfer` Python package: segtransfer/_native*.so.
# module.cpp defines the module; bind_<stage>.cpp each add one stage's functions.
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.11 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 REQUIRED CONFIG)
file(GLOB bind_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(_native MODULE ${bind_sources})
target_compile_options(_native PRIVATE ${SEGTRANSFER_WARNINGS})
target_link_libraries(_native PRIVATE segtransfer_all)
# Lay the package out in the build tree so `PYTHONPATH=build/python` (or the venv's .pth) works.
set(pkg_dir ${CMAKE_BINARY_DIR}/python/segtransfer)
set_target_properties(_native PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${pkg_dir})
file(GLOB py_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/segtransfer/*.py)
foreach(src ${py_sources})
  get_filename_component(n ${src} NAME)
  configure_file(${src} ${pkg_dir}/${n} COPYONLY)
endforeach()
