# coop_sim (coop::sim): the plants (reduced: Boost.Odeint on coop::model; reference: the
# Simbody closed chain of coop::reference), the closed loop, the scenario's closed-loop
# sections and the outputs (trajectory, summary, figures).
find_package(nlohmann_json 3 REQUIRED)
find_package(Boost REQUIRED)
file(GLOB coop_sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(coop_sim ${coop_sim_sources})
add_library(coop::sim ALIAS coop_sim)
target_include_directories(coop_sim PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(coop_sim PUBLIC coop_control coop_io nlohmann_json::nlohmann_json
                               Boost::headers coop_reference)
set_target_properties(coop_sim PROPERTIES EXPORT_NAME sim)
