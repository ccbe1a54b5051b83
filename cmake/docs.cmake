# The API reference (docs/install.md): `cmake --build build --target docs` runs Doxygen over the
# public headers into <build>/docs/html; CTest `api_docs` runs the same and fails on an
# undocumented entity (docs/Doxyfile.in: WARN_IF_UNDOCUMENTED, WARN_AS_ERROR).
# Covered: every header of model/, io/ and reference/, and of control/ and sim/ the headers
# listed below (the others are not yet held to the rule).
find_package(Doxygen QUIET)
if(NOT DOXYGEN_FOUND)
  message(STATUS "Doxygen not found: no `docs` target and no api_docs test")
  return()
endif()
set(coop_docs_include_dirs ${PROJECT_SOURCE_DIR}/model/include ${PROJECT_SOURCE_DIR}/io/include
                           ${PROJECT_SOURCE_DIR}/reference/include)
set(coop_docs_headers
    ${PROJECT_SOURCE_DIR}/control/include/coop/control/hybrid_impedance.hpp
    ${PROJECT_SOURCE_DIR}/control/include/coop/control/noise.hpp
    ${PROJECT_SOURCE_DIR}/sim/include/coop/sim/output.hpp
    ${PROJECT_SOURCE_DIR}/sim/include/coop/sim/scenario_sections.hpp
    ${PROJECT_SOURCE_DIR}/sim/include/coop/sim/step_adjuster.hpp)
list(JOIN coop_docs_include_dirs " " COOP_DOCS_INPUT)
list(JOIN coop_docs_headers " " coop_docs_headers_joined)
string(APPEND COOP_DOCS_INPUT " " ${coop_docs_headers_joined})
set(COOP_DOCS_OUTPUT ${PROJECT_BINARY_DIR}/docs)
set(COOP_DOCS_STRIP ${PROJECT_SOURCE_DIR})
list(JOIN coop_docs_include_dirs " " COOP_DOCS_STRIP_INC)
string(APPEND COOP_DOCS_STRIP_INC " ${PROJECT_SOURCE_DIR}/control/include ${PROJECT_SOURCE_DIR}/sim/include")
configure_file(${PROJECT_SOURCE_DIR}/docs/Doxyfile.in ${PROJECT_BINARY_DIR}/docs/Doxyfile @ONLY)
add_custom_target(docs COMMAND ${DOXYGEN_EXECUTABLE} ${PROJECT_BINARY_DIR}/docs/Doxyfile
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  COMMENT "API reference: ${PROJECT_BINARY_DIR}/docs/html/index.html" VERBATIM)
if(COOP_BUILD_TESTS)
  add_test(NAME api_docs COMMAND ${DOXYGEN_EXECUTABLE} ${PROJECT_BINARY_DIR}/docs/Doxyfile
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(api_docs PROPERTIES TIMEOUT 120)
endif()
