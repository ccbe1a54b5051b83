# coop_core: the controller, environment, simulation and I/O library (DESIGN §1, §8), and the
# command-line tool `coop`. Sources are picked up by folder: src/lib/<part>/*.cpp (io, control,
# sim, ...) go into coop_core, src/cli/*.cpp into the `coop` binary (one file per subcommand,
# registered in src/cli/main.cpp).
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Boost REQUIRED)
find_package(CLI11 REQUIRED)

file(GLOB_RECURSE coop_core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/*.cpp)
add_library(coop_core STATIC ${coop_core_sources})
target_include_directories(coop_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(coop_core PUBLIC coop_model yaml-cpp nlohmann_json::nlohmann_json
                                       Boost::headers coop_reference)
target_compile_features(coop_core PUBLIC cxx_std_17)

file(GLOB coop_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(coop ${coop_cli_sources})
target_link_libraries(coop PRIVATE coop_core CLI11::CLI11)
# A predictable place: <build>/coop.
set_target_properties(coop PROPERTIES OUTPUT_NAME coop RUNTIME_OUTPUT_DIRECTORY
                                                       ${CMAKE_BINARY_DIR})
