# coop_model: the reduced cooperative model (Eq. 13-21), its textbook transcription (textbook.hpp),
# grasp matrix (11-12) and Appendix B.
# Depends on Eigen only.
add_library(coop_model src/spatial.cpp src/grasp.cpp src/cooperative.cpp src/textbook.cpp)
target_include_directories(coop_model PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
add_library(coop::model ALIAS coop_model)
set_target_properties(coop_model PROPERTIES EXPORT_NAME model)
target_link_libraries(coop_model PUBLIC Eigen3::Eigen)
target_compile_features(coop_model PUBLIC cxx_std_17)
# COOP_NATIVE (top-level CMakeLists.txt): a target that includes these headers must be compiled
# with the same -march as the library, or the Eigen members of CooperativeData would be laid out
# differently (their alignment depends on AVX); PUBLIC so that consumers get it too.
if(COOP_NATIVE)
  target_compile_options(coop_model PUBLIC -march=native)
endif()
