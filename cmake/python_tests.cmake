# The Python module's pytest suite (python/tests/) as one ctest test per file, run by the
# module's interpreter with the build's module first on its path. The sanitizer presets exclude
# build no module (cmake/python_module.cmake), so these run in the Release stage only. Building
# the test binary builds the module too, so that `ctest` after it finds both.
file(GLOB PM_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/python/tests/test_*.py)
foreach(test ${PM_PYTHON_TESTS})
  get_filename_component(name ${test} NAME_WE)
  add_test(NAME Python.${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(Python.${name} PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PM_CLI_PATH=$<TARGET_FILE:photonmap>;PM_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endforeach()
add_dependencies(photonmap_tests photonmap_python)
