# The Python module `coop` (pybind11, numpy arrays in and out): the reduced model, the
# controller step, the closed loop and the Simbody reference from Python (docs/python.md).
# Built when pybind11 (Debian pybind11-dev) and a Python 3 with numpy are found; the
# interpreter is Debian's /usr/bin/python3 unless COOP_PYTHON_EXECUTABLE says otherwise (a
# pyenv or virtualenv python first on PATH may lack numpy, and the module only loads into the
# interpreter it was built for).
set(COOP_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH
                                                 "Python 3 interpreter (with numpy) for the module")
set(coop_python_default OFF)
if(EXISTS ${COOP_PYTHON_EXECUTABLE})
  execute_process(COMMAND ${COOP_PYTHON_EXECUTABLE} -c "import numpy" RESULT_VARIABLE no_numpy
                  OUTPUT_QUIET ERROR_QUIET)
  if(no_numpy EQUAL 0)
    # pybind11's classic FindPythonLibsNew reads PYTHON_EXECUTABLE, FindPython Python_EXECUTABLE.
    set(PYTHON_EXECUTABLE ${COOP_PYTHON_EXECUTABLE} CACHE FILEPATH "" FORCE)
    set(Python_EXECUTABLE ${COOP_PYTHON_EXECUTABLE} CACHE FILEPATH "" FORCE)
    find_package(pybind11 2.6 CONFIG QUIET)
    if(pybind11_FOUND)
      set(coop_python_default ON)
    endif()
  endif()
endif()
option(COOP_BUILD_PYTHON "Build the Python module coop (needs pybind11 and numpy)"
       ${coop_python_default})
if(NOT COOP_BUILD_PYTHON)
  return()
endif()
if(NOT pybind11_FOUND)
  message(FATAL_ERROR "COOP_BUILD_PYTHON: pybind11 or numpy for ${COOP_PYTHON_EXECUTABLE} not "
                      "found (Debian: pybind11-dev python3-dev python3-numpy)")
endif()

# The module is a shared object that links the coop libraries: static ones (the default) must
# be position-independent. -fno-semantic-interposition lets GCC keep inlining and specializing
# calls between functions of one library inside -fPIC code (the reduced model's evaluation
# relies on it); nothing interposes coop's symbols.
set(coop_python_libraries coop_model coop_control coop_io coop_reference coop_sim)
foreach(library IN LISTS coop_python_libraries)
  set_property(TARGET ${library} PROPERTY POSITION_INDEPENDENT_CODE ON)
  # (A shared build has the flag everywhere already: top-level CMakeLists.txt.)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND NOT BUILD_SHARED_LIBS)
    set_property(TARGET ${library} APPEND PROPERTY COMPILE_OPTIONS -fno-semantic-interposition)
  endif()
endforeach()

file(GLOB coop_python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(coop_python ${coop_python_sources})
target_link_libraries(coop_python PRIVATE ${coop_python_libraries})
coop_check_layer_links(coop_python ${coop_python_libraries})
# `import coop` from <build>/python (PYTHONPATH), the same name installed.
set_target_properties(coop_python PROPERTIES OUTPUT_NAME coop LIBRARY_OUTPUT_DIRECTORY
                                                              ${CMAKE_BINARY_DIR}/python)

set(COOP_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where the module is installed, relative to the prefix (put it on PYTHONPATH)")
# With BUILD_SHARED_LIBS the installed module finds coop's libraries relative to itself.
file(RELATIVE_PATH coop_python_to_libdir /coop/${COOP_PYTHON_INSTALL_DIR}
     /coop/${CMAKE_INSTALL_LIBDIR})
set_target_properties(coop_python PROPERTIES INSTALL_RPATH "$ORIGIN/${coop_python_to_libdir}")
install(TARGETS coop_python LIBRARY DESTINATION ${COOP_PYTHON_INSTALL_DIR} COMPONENT python)

if(COOP_BUILD_TESTS)
  # pytest from the source tree against the module in the build tree; the tests find the
  # `coop` executable and the fixtures through these variables.
  add_test(NAME python COMMAND ${COOP_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                               ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(
    python PROPERTIES ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;COOP_EXECUTABLE=$<TARGET_FILE:coop>;COOP_FIXTURES=${PROJECT_SOURCE_DIR}/fixtures")
endif()
