# coop_control (coop::control): the centralized controller (hybrid impedance in {C}, Eq. 4,
# 25-26; inverse dynamics, Eq. 22; load distribution, Eq. 23; kinematic coordination, Eq. 24),
# the task supervisors, the contact models and the noise generator. Eigen and coop::model only.
file(GLOB coop_control_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(coop_control ${coop_control_sources})
add_library(coop::control ALIAS coop_control)
target_include_directories(coop_control PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(coop_control PUBLIC coop_model)
set_target_properties(coop_control PROPERTIES EXPORT_NAME control)
