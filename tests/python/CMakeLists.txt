# The pytest suite of the Python package (tests/python/*_test.py), one ctest test, registered
# when the package is built and numpy and pytest import in its interpreter.
if(TARGET ecaif_python_module)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy, pytest"
                  RESULT_VARIABLE ecaif_python_test_modules OUTPUT_QUIET ERROR_QUIET)
  if(ecaif_python_test_modules EQUAL 0)
    add_test(NAME python_tests
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider tests/python
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python_tests PROPERTIES
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1"
      LABELS "python" TIMEOUT 300)
  endif()
endif()
