# One GoogleTest executable per module; every TEST is a ctest entry labelled unit, regression
# or slow (ctest -L unit runs the fast ones).
rotorcouple_test(airloads_tests FOLDER airloads LABEL unit DEPENDS rotorcouple_airloads)

# Modules that exist get their test executable once their test folder exists.
foreach(module comprehensive lbm fv trim adapters coupler cli)
  if(TARGET rotorcouple_${module} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module})
    rotorcouple_test(${module}_tests FOLDER ${module} LABEL unit DEPENDS rotorcouple_${module})
    # Longer physics checks (tests/<module>/slow) and stored-history comparisons
    # (tests/<module>/regression) get their own executables and labels: `ctest -L unit` stays
    # fast and is what the sanitizer build runs.
    if(ROTORCOUPLE_LONG_TESTS)
      rotorcouple_test(${module}_slow_tests FOLDER ${module}/slow LABEL slow
                       DEPENDS rotorcouple_${module})
      rotorcouple_test(${module}_regression_tests FOLDER ${module}/regression LABEL regression
                       DEPENDS rotorcouple_${module})
    endif()
    if(ROTORCOUPLE_VALIDATION_TESTS)
      rotorcouple_test(${module}_validation_tests FOLDER ${module}/validation LABEL validation
                       DEPENDS rotorcouple_${module})
    endif()
  endif()
endforeach()

# The two built-in CFD solvers on the same disk and loading (tests/cross_check): two independent
# discretisations that agree are the strongest check of the inflow the coupling feeds back.
# Only a test links both; the solvers never include each other.
if(ROTORCOUPLE_LONG_TESTS AND TARGET rotorcouple_lbm AND TARGET rotorcouple_fv)
  rotorcouple_test(cross_check_slow_tests FOLDER cross_check LABEL slow
                   DEPENDS rotorcouple_lbm rotorcouple_fv)
endif()

# Tests that launch the rotorcouple program (the file adapter's end-to-end tests) need it built.
foreach(test_target adapters_slow_tests cli_tests)
  if(TARGET ${test_target} AND TARGET rotorcouple)
    add_dependencies(${test_target} rotorcouple)
  endif()
endforeach()

# The installed CMake package (issue 22): install this build, build examples/library-consumer
# against it and run it (tests/install/*.sh; half a minute, so labelled slow).
if(ROTORCOUPLE_LONG_TESTS AND TARGET rotorcouple)
  add_test(NAME Install.ConsumerBuildsAgainstTheInstalledPackage
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer_builds_against_the_installed_package.sh
                   ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_CXX_COMPILER}
                   "$<$<TARGET_EXISTS:rotorcouple_python>:${ROTORCOUPLE_PYTHON_EXECUTABLE}>")
  set_tests_properties(Install.ConsumerBuildsAgainstTheInstalledPackage
                       PROPERTIES LABELS slow COST 1000 TIMEOUT 900)
endif()

# The Python module (python/, docs/python.md): one ctest entry per pytest file, run with the
# interpreter the module was built for, the build tree's package first on the path, and no
# bytecode or pytest cache written into the source tree.
if(ROTORCOUPLE_PYTHON_EXECUTABLE AND TARGET rotorcouple_python)
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(test_file ${python_tests})
    get_filename_component(test_name ${test_file} NAME_WE)
    add_test(NAME Python.${test_name}
             COMMAND ${ROTORCOUPLE_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(Python.${test_name} PROPERTIES LABELS unit ENVIRONMENT
      "PYTHONPATH=${ROTORCOUPLE_PYTHON_PATH};PYTHONDONTWRITEBYTECODE=1;ROTORCOUPLE_SOURCE_DIR=${PROJECT_SOURCE_DIR};ROTORCOUPLE_PROGRAM=$<TARGET_FILE:rotorcouple>")
  endforeach()
endif()
