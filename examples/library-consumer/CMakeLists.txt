# A project outside rotorcouple that uses its installed CMake package:
#   cmake --install build --prefix P                       (in rotorcouple)
#   cmake -S examples/library-consumer -B consumer-build -DCMAKE_PREFIX_PATH=P
#   cmake --build consumer-build
#   consumer-build/trim_case examples/caradonna-tung/hover-8deg.json
cmake_minimum_required(VERSION 3.25)
project(rotorcouple_library_consumer LANGUAGES CXX)

find_package(rotorcouple 0.1 REQUIRED)

add_executable(trim_case trim_case.cpp)
target_link_libraries(trim_case PRIVATE rotorcouple::coupler)
