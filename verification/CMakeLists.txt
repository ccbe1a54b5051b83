# The verification suite: Catch2 test executables registered with CTest, one per layer.
# Test sources are picked up by prefix: test_model_*.cpp, test_reference_*.cpp, test_io_*.cpp,
# test_control_*.cpp, test_verify_*.cpp.
find_package(Catch2 REQUIRED)
include(Catch)

add_library(coop_catch_main STATIC catch_main.cpp)
target_link_libraries(coop_catch_main PUBLIC Catch2::Catch2)

add_library(coop_test_support STATIC support/random_system.cpp support/newton_euler.cpp)
target_include_directories(coop_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(coop_test_support PUBLIC coop_model)

# coop_add_test_suite(NAME PREFIX LIBS...): one executable from all PREFIX*.cpp files.
function(coop_add_test_suite name prefix)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${prefix}*.cpp)
  if(sources)
    add_executable(${name} ${sources})
    target_link_libraries(${name} PRIVATE coop_catch_main coop_test_support ${ARGN})
    catch_discover_tests(${name} TEST_PREFIX "${name}:" PROPERTIES TIMEOUT 600)
  endif()
endfunction()

coop_add_test_suite(model_tests test_model_ coop_model)
# The allocation guard replaces malloc and the global operator new, so it is its own executable.
add_executable(model_alloc_tests alloc/test_model_alloc.cpp)
target_link_libraries(model_alloc_tests PRIVATE coop_catch_main coop_test_support coop_model)
catch_discover_tests(model_alloc_tests TEST_PREFIX "model_alloc_tests:" PROPERTIES TIMEOUT 600)
if(TARGET coop_reference)
  coop_add_test_suite(reference_tests test_reference_ coop_reference)
endif()
if(TARGET coop_core)
  coop_add_test_suite(io_tests test_io_ coop_core)
  coop_add_test_suite(control_tests test_control_ coop_core)
  # The controller's allocation guard interposes the allocators: its own executable.
  add_executable(control_alloc_tests alloc/test_control_alloc.cpp)
  target_link_libraries(control_alloc_tests PRIVATE coop_catch_main coop_test_support coop_core)
  catch_discover_tests(control_alloc_tests TEST_PREFIX "control_alloc_tests:" PROPERTIES TIMEOUT 600)
  coop_add_test_suite(verify_tests test_verify_ coop_core)
endif()
# io_tests run the `coop` binary and read the fixtures.
if(TARGET io_tests)
  target_compile_definitions(io_tests PRIVATE COOP_BINARY="$<TARGET_FILE:coop>"
                                              COOP_FIXTURES_DIR="${PROJECT_SOURCE_DIR}/fixtures")
  add_dependencies(io_tests coop)
endif()
