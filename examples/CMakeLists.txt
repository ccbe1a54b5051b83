# coop's examples, built against an installed coop (scripts/install_test.sh builds and runs them):
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<prefix> && cmake --build build-examples
cmake_minimum_required(VERSION 3.16)
project(coop_examples LANGUAGES CXX)

find_package(coop 0.3 CONFIG REQUIRED COMPONENTS model io control)

add_executable(feedforward feedforward/feedforward.cpp)
target_link_libraries(feedforward PRIVATE coop::model coop::io)

add_executable(control_loop control_loop/control_loop.cpp)
target_link_libraries(control_loop PRIVATE coop::model coop::io coop::control)
