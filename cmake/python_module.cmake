# The Python module `photonmap` (python/*.cpp, pybind11) into ${CMAKE_BINARY_DIR}/python, with
# its type stubs. Built with the interpreter whose numpy it imports: Debian's /usr/bin/python3
# unless Python3_EXECUTABLE says otherwise (a python earlier on PATH, e.g. pyenv's, may lack
# numpy and pytest). Skipped, with a message, when pybind11 or Python's headers are missing.
# An instrumented module would load into an uninstrumented python only with the sanitizer's
# runtime preloaded: the sanitizer builds leave it out, and its tests run in Release only.
if(PHOTONMAP_SANITIZE OR PHOTONMAP_TSAN)
  message(STATUS "photonmap: no Python module in a sanitizer build (docs/reliability.md)")
  return()
endif()
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python of the module and its tests")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG)  # after Python3: pybind11 then builds for that interpreter
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "photonmap: no Python module (needs python3-dev and pybind11-dev; "
                 "scripts/install-deps.sh installs them)")
  return()
endif()

# A shared object links the library's code: it must be position-independent.
set_target_properties(pm PROPERTIES POSITION_INDEPENDENT_CODE ON)
file(GLOB PM_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/python/*.cpp)
pybind11_add_module(photonmap_python MODULE NO_EXTRAS ${PM_PYTHON_SOURCES})
target_compile_options(photonmap_python PRIVATE -Wall -Wextra)
target_link_libraries(photonmap_python PRIVATE pm)
set_target_properties(photonmap_python PROPERTIES OUTPUT_NAME photonmap
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
# The stubs beside the module, where type checkers and IDEs look for them.
add_custom_command(TARGET photonmap_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_SOURCE_DIR}/python/photonmap.pyi
          ${CMAKE_BINARY_DIR}/python/photonmap.pyi)
message(STATUS "photonmap: Python module for ${Python3_EXECUTABLE} into ${CMAKE_BINARY_DIR}/python")
