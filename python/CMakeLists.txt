# python/: the m3po Python package (pybind11), a second front end beside the
# CLI in apps/. It links m3po_bounds, m3po_estimators and m3po_envs, and is
# assembled in ${CMAKE_BINARY_DIR}/python/m3po, importable with
# PYTHONPATH=build/python (docs/python.md). Skipped, with a message, when
# Python's headers, numpy or pybind11 are missing.

# Debian's interpreter: python3-numpy and python3-pytest install for it, while
# a python3 earlier on PATH (pyenv, a venv) may lack them. -DPython_EXECUTABLE=
# chooses another.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python the m3po module is built and tested for")
endif()
find_package(Python 3 COMPONENTS Interpreter Development.Module NumPy)
if(NOT Python_FOUND)
  message(STATUS "m3po Python module: skipped (needs Python 3 with its headers and numpy: "
                 "apt-get install python3-dev python3-numpy)")
  return()
endif()
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "m3po Python module: skipped (pybind11 not found: apt-get install pybind11-dev)")
  return()
endif()
message(STATUS "m3po Python module: ${CMAKE_BINARY_DIR}/python/m3po for ${Python_EXECUTABLE} "
               "(Python ${Python_VERSION}, numpy ${Python_NumPy_VERSION}, pybind11 ${pybind11_VERSION})")

set(M3PO_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/m3po)
# NO_EXTRAS: no link-time optimisation (the work is in the libraries, compiled
# without it) and no stripping.
pybind11_add_module(m3po_python MODULE NO_EXTRAS
  module.cc
  convert.cc
  bounds_bindings.cc
  verify_bindings.cc
  estimators_bindings.cc
  envs_bindings.cc
)
set_target_properties(m3po_python PROPERTIES OUTPUT_NAME _m3po LIBRARY_OUTPUT_DIRECTORY ${M3PO_PYTHON_DIR})
target_compile_definitions(m3po_python PRIVATE M3PO_VERSION="${PROJECT_VERSION}")
target_link_libraries(m3po_python PRIVATE m3po_bounds m3po_estimators m3po_envs)
# The static libraries end up inside a shared object. Their symbols stay
# hidden in it, so the module exports only its init function.
set_target_properties(m3po_common m3po_bounds m3po_estimators m3po_envs PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_options(m3po_python PRIVATE -Wl,--exclude-libs,ALL)
# In an AVX2 build, importing on a CPU without AVX2/FMA stops with the guard's
# message instead of an illegal instruction (cmake/simd.cmake).
if(TARGET m3po_cpu_guard)
  set_target_properties(m3po_cpu_guard PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_sources(m3po_python PRIVATE $<TARGET_OBJECTS:m3po_cpu_guard>)
endif()

# The package's Python files and type stubs, copied at configure time (an edit
# re-runs the configure step).
foreach(f __init__.py __init__.pyi bounds.pyi verify.pyi estimators.pyi envs.pyi py.typed)
  configure_file(m3po/${f} ${M3PO_PYTHON_DIR}/${f} COPYONLY)
endforeach()

add_subdirectory(${PROJECT_SOURCE_DIR}/tests/python ${CMAKE_BINARY_DIR}/tests/python)
