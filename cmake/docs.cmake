# The API reference (docs/api.md): `cmake --build build --target docs` runs Doxygen over every
# public header of every library layer (each layer's include/ folder) into <build>/docs/html;
# CTest `api_docs` (scripts/api_docs_test.py) runs the same and fails on an undocumented
# entity or a documentation error (docs/Doxyfile.in: WARN_IF_UNDOCUMENTED, WARN_AS_ERROR) and
# on an undocumented namespace (docs/namespaces.dox) or global-scope declaration.
find_package(Doxygen QUIET)
if(NOT DOXYGEN_FOUND)
  message(STATUS "Doxygen not found: no `docs` target and no api_docs test")
  return()
endif()
# The public include folders, one per library layer (the same list cmake/install.cmake installs).
set(coop_docs_include_dirs)
foreach(dir model control io reference sim study verification/lib)
  list(APPEND coop_docs_include_dirs ${PROJECT_SOURCE_DIR}/${dir}/include)
endforeach()
set(coop_docs_inputs ${coop_docs_include_dirs} ${PROJECT_SOURCE_DIR}/docs/namespaces.dox
                     ${PROJECT_SOURCE_DIR}/docs/api.md)
list(JOIN coop_docs_inputs " " COOP_DOCS_INPUT)
list(JOIN coop_docs_include_dirs " " COOP_DOCS_STRIP_INC)
set(COOP_DOCS_MAINPAGE ${PROJECT_SOURCE_DIR}/docs/api.md)
set(COOP_DOCS_OUTPUT ${PROJECT_BINARY_DIR}/docs)
set(COOP_DOCS_STRIP ${PROJECT_SOURCE_DIR})
configure_file(${PROJECT_SOURCE_DIR}/docs/Doxyfile.in ${PROJECT_BINARY_DIR}/docs/Doxyfile @ONLY)
add_custom_target(docs COMMAND ${DOXYGEN_EXECUTABLE} ${PROJECT_BINARY_DIR}/docs/Doxyfile
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  COMMENT "API reference: ${PROJECT_BINARY_DIR}/docs/html/index.html" VERBATIM)
if(COOP_BUILD_TESTS)
  # The checker needs only the standard library: Debian's python3 as everywhere (python/).
  set(coop_docs_python /usr/bin/python3)
  if(DEFINED COOP_PYTHON_EXECUTABLE AND EXISTS ${COOP_PYTHON_EXECUTABLE})
    set(coop_docs_python ${COOP_PYTHON_EXECUTABLE})
  endif()
  add_test(NAME api_docs
           COMMAND ${coop_docs_python} ${PROJECT_SOURCE_DIR}/scripts/api_docs_test.py
                   ${DOXYGEN_EXECUTABLE} ${PROJECT_BINARY_DIR}/docs/Doxyfile
                   ${PROJECT_BINARY_DIR}/docs/xml ${PROJECT_SOURCE_DIR})
  set_tests_properties(api_docs PROPERTIES TIMEOUT 120)
endif()
