# The layering rule, checked over the sources (run by CTest as `layers`):
#   cmake -DCOOP_SOURCE_DIR=<repo> -P cmake/check_layers.cmake
# Each layer folder may include only the coop headers and the third-party headers listed for
# it; the check reads every #include of every .hpp/.cpp under the folder and fails naming the
# file, the line and the layer rule it breaks.
cmake_minimum_required(VERSION 3.16)
if(NOT COOP_SOURCE_DIR)
  message(FATAL_ERROR "check_layers: COOP_SOURCE_DIR is not set")
endif()

# folder;allowed coop layers;forbidden third-party include prefixes
set(coop_layers
    "model|model|yaml-cpp/ Simbody SimTK boost/ nlohmann/ CLI/"
    "control|model control|yaml-cpp/ Simbody SimTK boost/ nlohmann/ CLI/"
    "io|model io|Simbody SimTK boost/ CLI/"
    "reference|model reference|yaml-cpp/ boost/ nlohmann/ CLI/"
    "sim|model control io reference sim|Simbody SimTK CLI/"
    "study|model control io reference sim study|Simbody SimTK CLI/"
    "verification/lib|model control io reference sim verification|CLI/"
    "python|model control io reference sim|CLI/")

set(violations "")
foreach(entry IN LISTS coop_layers)
  string(REPLACE "|" ";" parts "${entry}")
  list(GET parts 0 folder)
  list(GET parts 1 allowed)
  list(GET parts 2 forbidden)
  string(REPLACE " " ";" allowed "${allowed}")
  string(REPLACE " " ";" forbidden "${forbidden}")
  file(GLOB_RECURSE files ${COOP_SOURCE_DIR}/${folder}/*.hpp ${COOP_SOURCE_DIR}/${folder}/*.cpp)
  foreach(file IN LISTS files)
    file(STRINGS ${file} includes REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"]")
    foreach(line IN LISTS includes)
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[<\"]([^>\"]*)[>\"].*$" "\\1" header "${line}")
      if(header MATCHES "^coop/([a-z_]+)/")
        set(layer "${CMAKE_MATCH_1}")
        if(NOT layer IN_LIST allowed)
          string(APPEND violations "\n  ${file}: #include <${header}>: ${folder} may include only coop/{${allowed}}")
        endif()
      endif()
      foreach(prefix IN LISTS forbidden)
        string(FIND "${header}" "${prefix}" at)
        if(at EQUAL 0)
          string(APPEND violations "\n  ${file}: #include <${header}>: ${folder} must not depend on ${prefix}")
        endif()
      endforeach()
    endforeach()
  endforeach()
endforeach()

if(violations)
  message(FATAL_ERROR "layering violated:${violations}")
endif()
message(STATUS "layers: every include respects model <- control, io <- reference <- sim <- study, verification <- app")
