cmake_minimum_required(VERSION 3.25)
project(rotorcouple VERSION 0.1.0 LANGUAGES CXX)

# rotorcouple: trimmed rotor aeromechanics by delta-airload coupling of a lifting-line
# comprehensive model with actuator-disk CFD. See ../shared/DESIGN.md and docs/.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ROTORCOUPLE_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(ROTORCOUPLE_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(ROTORCOUPLE_NATIVE "Optimise for the build machine (-march=native)" ON)
option(ROTORCOUPLE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ROTORCOUPLE_LONG_TESTS
       "Also build the slow physics and regression tests (the sanitizer build leaves them out)" ON)
option(ROTORCOUPLE_VALIDATION_TESTS
       "Also build the validation studies (tests/<module>/validation, label validation): fine grids \
and large domains that take minutes each, too long for every CI run" OFF)

# Each library and test folder compiles as a few large translation units (CMake unity build, 8
# sources each): a clean build costs about half the CPU time, which is what CI and a user's first
# build pay. File-local names must therefore be unique within a folder. -DCMAKE_UNITY_BUILD=OFF
# builds file by file, quicker when editing one file.
set(CMAKE_UNITY_BUILD ON CACHE BOOL "Compile each target as a few large translation units")

# Position-independent code everywhere: the static libraries also go into the Python module (a
# shared object) and into consumers' shared libraries; on x86-64 its cost in the kernels is nil
# (measured: bench lbm within run-to-run scatter).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(RotorcoupleDependencies)
include(RotorcoupleTargets)

add_subdirectory(airloads)
foreach(optional_module solvers/comprehensive solvers/lbm solvers/fv trim adapters coupler cli python)
  # Modules are added as their issues land; a folder that does not exist yet is simply absent.
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${optional_module}/CMakeLists.txt)
    add_subdirectory(${optional_module})
  endif()
endforeach()

# cmake --install build --prefix P: the program, the libraries, their headers (include/rotorcouple,
# the source layout) and the CMake package (lib/cmake/rotorcouple): find_package(rotorcouple),
# then link rotorcouple::coupler (examples/library-consumer).
foreach(folder airloads solvers trim adapters coupler cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${folder})
    install(DIRECTORY ${folder} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rotorcouple
            FILES_MATCHING PATTERN "*.hpp")
  endif()
endforeach()
include(CMakePackageConfigHelpers)
set(rotorcouple_package_dir ${CMAKE_INSTALL_LIBDIR}/cmake/rotorcouple)
install(EXPORT rotorcoupleTargets NAMESPACE rotorcouple:: DESTINATION ${rotorcouple_package_dir})
configure_package_config_file(cmake/rotorcoupleConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/rotorcoupleConfig.cmake
                              INSTALL_DESTINATION ${rotorcouple_package_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/rotorcoupleConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/rotorcoupleConfig.cmake
              ${PROJECT_BINARY_DIR}/rotorcoupleConfigVersion.cmake
        DESTINATION ${rotorcouple_package_dir})

if(ROTORCOUPLE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
