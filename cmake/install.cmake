# Installation and export (docs/install.md): headers, libraries, the `coop` executable, the
# fixtures, coopConfig.cmake with one component per layer, and pkg-config files.
#
# Each layer is its own export set (coop-<component>-targets.cmake) so that
# find_package(coop COMPONENTS model io) loads, and finds the dependencies of, those layers only
# (cmake/config/coopConfig.cmake.in).
include(CMakePackageConfigHelpers)

set(COOP_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/coop)
set(COOP_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/coop)

# component -> its target; the public headers are <layer>/include (private ones stay in src/).
set(coop_components model control io reference sim study verification)
set(coop_component_dir_verification verification/lib)
foreach(component IN LISTS coop_components)
  if(NOT TARGET coop_${component})
    continue()
  endif()
  set(dir ${component})
  if(DEFINED coop_component_dir_${component})
    set(dir ${coop_component_dir_${component}})
  endif()
  set(extra_targets)
  if(component STREQUAL "verification")
    # coop_verification links the checks' support code (random systems, Newton-Euler) as a
    # static library; its headers are not installed (none of the public headers include them).
    set(extra_targets coop_test_support)
  endif()
  # Shared libraries carry the interface version: SONAME libcoop_<layer>.so.0.3 (a 0.x minor
  # version may change the interface, as coopConfigVersion.cmake says).
  set_target_properties(coop_${component} PROPERTIES VERSION ${PROJECT_VERSION}
                        SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  install(TARGETS coop_${component} ${extra_targets} EXPORT coop-${component}-targets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT coop-${component}-targets NAMESPACE coop:: DESTINATION ${COOP_INSTALL_CMAKEDIR})
  # The same targets for find_package(coop) from the build tree (-Dcoop_DIR=<build>).
  export(EXPORT coop-${component}-targets NAMESPACE coop::
         FILE ${PROJECT_BINARY_DIR}/coop-${component}-targets.cmake)
  list(APPEND coop_installed_components ${component})
endforeach()

if(TARGET coop)
  install(TARGETS coop RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
# The data: <prefix>/share/coop/fixtures, goldens included (the build tree links the same path).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/fixtures/ DESTINATION ${COOP_INSTALL_DATADIR}/fixtures)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/config/coopConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/install-config/coopConfig.cmake
                              INSTALL_DESTINATION ${COOP_INSTALL_CMAKEDIR}
                              PATH_VARS COOP_INSTALL_DATADIR)
# The build tree's: its data directory is <build>/share/coop (the fixtures link).
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/config/coopConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/coopConfig.cmake
                              INSTALL_DESTINATION ${PROJECT_BINARY_DIR}
                              INSTALL_PREFIX ${PROJECT_BINARY_DIR}
                              PATH_VARS COOP_INSTALL_DATADIR)
# 0.x: a minor version may break the interface, so 0.3 accepts 0.3.y only.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/coopConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/install-config/coopConfig.cmake
              ${PROJECT_BINARY_DIR}/coopConfigVersion.cmake DESTINATION ${COOP_INSTALL_CMAKEDIR})

# pkg-config: coop-model and coop-io. The Eigen layout definitions are part of the flags
# (coop/model/abi.hpp); static libraries need their dependencies' libraries too (Requires).
set(coop_pc_definitions)
foreach(definition IN LISTS COOP_EIGEN_LAYOUT_DEFINITIONS)
  string(APPEND coop_pc_definitions " -D${definition}")
endforeach()
# The prefix relative to the .pc file, so that an installed tree can be moved.
file(RELATIVE_PATH coop_pc_prefix_from_pcfiledir /coop/${CMAKE_INSTALL_LIBDIR}/pkgconfig /coop)
foreach(pc coop-model coop-io)
  configure_file(${PROJECT_SOURCE_DIR}/cmake/config/${pc}.pc.in ${PROJECT_BINARY_DIR}/${pc}.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/${pc}.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endforeach()

# The install test (examples/ against a temporary prefix), the same for a separate shared build
# of the library layers and coop (BUILD_SHARED_LIBS=ON), and the ABI test (consumers with other
# -march than the library): scripts/install_test.sh, scripts/install_shared_test.sh,
# scripts/abi_test.sh.
if(COOP_BUILD_TESTS)
  add_test(NAME install_examples COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/install_test.sh
                                         ${PROJECT_BINARY_DIR})
  set_tests_properties(install_examples PROPERTIES TIMEOUT 600)
  add_test(NAME install_shared COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/install_shared_test.sh
                                       ${PROJECT_BINARY_DIR} ${COOP_NATIVE} ${CMAKE_CXX_COMPILER})
  set_tests_properties(install_shared PROPERTIES TIMEOUT 1800)
  string(JOIN "," coop_layout_definitions ${COOP_EIGEN_LAYOUT_DEFINITIONS})
  add_test(NAME abi_layout COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/abi_test.sh
                                   $<TARGET_FILE:coop_model> ${COOP_NATIVE} ${coop_layout_definitions})
  set_tests_properties(abi_layout PROPERTIES TIMEOUT 600)
endif()
