# The Python module (issue 22; docs/python.md): a pybind11 extension, rotorcouple._rotorcouple,
# under the pure-Python package python/rotorcouple. Built when pybind11 and a Python 3 with its
# development files are found (scripts/setup installs them); not in the sanitizer build, whose
# runtime a Python interpreter would have to preload.
#
# The build tree is importable as it is: build/python holds the package (its .py files copied
# at build time) and the extension, so PYTHONPATH=build/python python3 -c "import rotorcouple".
# cmake --install puts both under P/lib/python3.X/site-packages/rotorcouple.
if(ROTORCOUPLE_SANITIZE OR NOT TARGET rotorcouple_cli)
  return()
endif()
# Debian's interpreter, whose site-packages hold python3-numpy and python3-matplotlib; a python3
# earlier on PATH (pyenv, a virtualenv) may lack them. -DPython3_EXECUTABLE=... overrides.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python for the rotorcouple module")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "rotorcouple: no Python module (needs python3-dev and pybind11-dev: scripts/setup)")
  return()
endif()
message(STATUS "rotorcouple: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION})")

set(package_dir ${PROJECT_BINARY_DIR}/python/rotorcouple)
# NO_EXTRAS: without link-time optimisation (minutes of serial LTRANS for no gain: the work is in
# the libraries, already optimised) and without stripping.
pybind11_add_module(rotorcouple_python NO_EXTRAS _rotorcouple.cpp)
target_link_libraries(rotorcouple_python PRIVATE rotorcouple_options rotorcouple_cli)
target_compile_definitions(rotorcouple_python PRIVATE ROTORCOUPLE_VERSION="${PROJECT_VERSION}")
set_target_properties(rotorcouple_python PROPERTIES OUTPUT_NAME _rotorcouple
                      LIBRARY_OUTPUT_DIRECTORY ${package_dir})
# The package's Python files next to the extension, copied whenever they change.
file(GLOB python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/rotorcouple/*.py)
set(copied)
foreach(source ${python_sources})
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${package_dir}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${source} ${package_dir}/${name}
                     DEPENDS ${source})
  list(APPEND copied ${package_dir}/${name})
endforeach()
add_custom_target(rotorcouple_python_sources ALL DEPENDS ${copied})
add_dependencies(rotorcouple_python rotorcouple_python_sources)

set(ROTORCOUPLE_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} PARENT_SCOPE)
set(ROTORCOUPLE_PYTHON_PATH ${PROJECT_BINARY_DIR}/python PARENT_SCOPE)

set(python_site lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages)
install(TARGETS rotorcouple_python LIBRARY DESTINATION ${python_site}/rotorcouple)
install(FILES ${python_sources} DESTINATION ${python_site}/rotorcouple)
