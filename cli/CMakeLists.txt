if(NOT TARGET rotorcouple_coupler)
  return()
endif()
# The rotorcouple program. Its commands live in a library so that tests run them in-process.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM cli_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(rotorcouple_cli STATIC ${cli_sources})
target_link_libraries(rotorcouple_cli PUBLIC rotorcouple_options rotorcouple_coupler)
foreach(module rotorcouple_comprehensive rotorcouple_lbm rotorcouple_fv rotorcouple_trim
               rotorcouple_adapters)
  if(TARGET ${module})
    target_link_libraries(rotorcouple_cli PUBLIC ${module})
  endif()
endforeach()

rotorcouple_install_library(rotorcouple_cli)

add_executable(rotorcouple main.cpp)
target_link_libraries(rotorcouple PRIVATE rotorcouple_cli)
# The program sits at the top of the build tree: build/rotorcouple.
set_target_properties(rotorcouple PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS rotorcouple RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
