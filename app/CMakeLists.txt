# The command-line tool `coop`: the top layer. One file per subcommand, registered in main.cpp;
# eval_json.* is `coop eval`'s JSON writer.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
file(GLOB coop_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(coop ${coop_cli_sources})
target_link_libraries(coop PRIVATE coop_verification coop_study coop_sim coop_io coop_reference
                                   CLI11::CLI11 nlohmann_json::nlohmann_json)
# A predictable place: <build>/coop.
set_target_properties(coop PROPERTIES OUTPUT_NAME coop RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# `coop --version`: the project version and the git revision at configure time (top level).
set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             COOP_VERSION="${PROJECT_VERSION}" COOP_GIT_REVISION="${COOP_CONFIGURE_GIT_REVISION}")
