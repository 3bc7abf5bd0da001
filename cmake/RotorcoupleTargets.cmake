# Common compile settings for every rotorcouple target.

include(GNUInstallDirs)

# rotorcouple::options: what every rotorcouple target and every consumer of the installed
# package compiles with. The warnings, -Werror and the sanitizers are this project's own
# (BUILD_INTERFACE); -march=native is passed on, because the layout of the headers' fixed-size
# Eigen members follows the instruction set (EIGEN_MAX_STATIC_ALIGN_BYTES): a consumer compiled
# for another one would see other struct layouts than the libraries.
add_library(rotorcouple_options INTERFACE)
set_target_properties(rotorcouple_options PROPERTIES EXPORT_NAME options)
add_library(rotorcouple::options ALIAS rotorcouple_options)
target_compile_features(rotorcouple_options INTERFACE cxx_std_20)
target_compile_options(rotorcouple_options INTERFACE
  $<BUILD_INTERFACE:-Wall -Wextra -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wpedantic>)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 false positives that -Werror would turn into build failures:
  # - -Wmaybe-uninitialized inside its own AVX-512 intrinsics headers when Eigen vectorises
  #   (GCC bug 105593, _mm512_undefined_* reported as uninitialised);
  # - -Wrestrict inside std::string concatenation at -O3 (GCC bug 105329).
  target_compile_options(rotorcouple_options INTERFACE
    $<BUILD_INTERFACE:-Wno-maybe-uninitialized -Wno-restrict>)
endif()
if(ROTORCOUPLE_WERROR)
  target_compile_options(rotorcouple_options INTERFACE $<BUILD_INTERFACE:-Werror>)
endif()
if(ROTORCOUPLE_NATIVE AND NOT ROTORCOUPLE_SANITIZE)
  target_compile_options(rotorcouple_options INTERFACE -march=native)
endif()
if(ROTORCOUPLE_SANITIZE)
  target_compile_options(rotorcouple_options INTERFACE
    $<BUILD_INTERFACE:-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all>)
  # An installed sanitizer build still needs its runtime at the consumer's link.
  target_link_options(rotorcouple_options INTERFACE -fsanitize=address,undefined)
endif()
# Sources include each other from the project root: #include "airloads/atmosphere.hpp"; the
# installed headers keep that layout under include/rotorcouple.
target_include_directories(rotorcouple_options INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/rotorcouple>)
install(TARGETS rotorcouple_options EXPORT rotorcoupleTargets)

# rotorcouple_install_library(target): installs a library of the layout as
# rotorcouple::<name without the rotorcouple_ prefix> (rotorcouple_coupler: rotorcouple::coupler),
# with the same alias in the build tree.
function(rotorcouple_install_library target)
  string(REPLACE "rotorcouple_" "" short ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${short})
  add_library(rotorcouple::${short} ALIAS ${target})
  install(TARGETS ${target} EXPORT rotorcoupleTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

# rotorcouple_module(NAME folder_name [DEPENDS targets...])
# One static library per folder of the layout; sources are the folder's .cpp files.
function(rotorcouple_module name)
  cmake_parse_arguments(ARG "" "" "DEPENDS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  add_library(${name} STATIC ${sources})
  target_link_libraries(${name} PUBLIC rotorcouple_options ${ARG_DEPENDS})
  rotorcouple_install_library(${name})
endfunction()

# rotorcouple_test(NAME folder LABEL label [DEPENDS targets...])
# One GoogleTest executable per test folder; each TEST becomes a ctest entry with the label.
function(rotorcouple_test name)
  cmake_parse_arguments(ARG "" "FOLDER;LABEL" "DEPENDS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${ARG_FOLDER}/*.cpp)
  if(NOT sources)
    return()  # a module whose tests are not written yet
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE rotorcouple_options ${ARG_DEPENDS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    ROTORCOUPLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ROTORCOUPLE_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
  # ctest -j starts the tests of highest COST first. A fresh clone (CI) has no recorded test
  # times, so without a hint the long physics runs could start last and leave one core idle
  # while the other finishes them.
  set(cost 1)
  if(ARG_LABEL STREQUAL "slow" OR ARG_LABEL STREQUAL "validation")
    set(cost 1000)
  elseif(ARG_LABEL STREQUAL "regression")
    set(cost 100)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS ${ARG_LABEL} COST ${cost} DISCOVERY_TIMEOUT 60)
endfunction()
