# coop_reference: the Simbody closed-chain reference of the plant (design §3), ground truth for
# the reduced model. Depends on coop_model and Simbody; its public headers include no Simbody.
find_package(Simbody REQUIRED)

add_library(coop_reference src/closed_chain_system.cpp src/reference_model.cpp
                                  src/reference_simulator.cpp)
target_include_directories(coop_reference PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
add_library(coop::reference ALIAS coop_reference)
set_target_properties(coop_reference PROPERTIES EXPORT_NAME reference)
target_include_directories(coop_reference SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
target_link_libraries(coop_reference PUBLIC coop_model PRIVATE ${Simbody_LIBRARIES})
target_compile_features(coop_reference PUBLIC cxx_std_17)
