# coop_io (coop::io): scenario and state files (yaml-cpp), validated into the model's types.
# yaml-cpp and coop::model only: no Simbody, no controller.
find_package(yaml-cpp REQUIRED)
file(GLOB coop_io_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(coop_io ${coop_io_sources})
add_library(coop::io ALIAS coop_io)
target_include_directories(coop_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(coop_io PUBLIC coop_model yaml-cpp)
set_target_properties(coop_io PROPERTIES EXPORT_NAME io)
