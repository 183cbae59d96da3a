# The pytest suites of the Python module (python/) and of scripts/, one ctest entry per file, run
# with the interpreter the module was built for. Added by python/CMakeLists.txt,
# so they exist exactly when the module does.
execute_process(COMMAND ${Python_EXECUTABLE} -c "import pytest" RESULT_VARIABLE pytest_missing OUTPUT_QUIET ERROR_QUIET)
if(pytest_missing)
  message(STATUS "m3po Python tests: skipped (no pytest for ${Python_EXECUTABLE}: apt-get install python3-pytest)")
  return()
endif()
foreach(suite bounds verify estimators envs stubs examples speed scripts)
  add_test(NAME python_${suite}
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_${suite}.py)
  # No bytecode: the suites live in the source tree.
  set_tests_properties(python_${suite} PROPERTIES LABELS python ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;M3PO_BINARY=$<TARGET_FILE:m3po>")
endforeach()
