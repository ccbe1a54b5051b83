# coop_model: the reduced cooperative model (Eq. 13-21), its textbook transcription (textbook.hpp),
# grasp matrix (11-12) and Appendix B.
# Depends on Eigen only.
add_library(coop_model src/spatial.cpp src/grasp.cpp src/cooperative.cpp src/textbook.cpp
                       src/abi.cpp)
target_include_directories(coop_model PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
add_library(coop::model ALIAS coop_model)
set_target_properties(coop_model PROPERTIES EXPORT_NAME model)
target_link_libraries(coop_model PUBLIC Eigen3::Eigen)
target_compile_features(coop_model PUBLIC cxx_std_17)
# The Eigen layout, pinned whatever the instruction set (docs/install.md, "ABI"): the alignment
# of the fixed-size members of CooperativeData and the other types, and of Eigen's heap blocks,
# would otherwise follow -march (16 bytes for SSE2, 32 for AVX, 64 for AVX-512). 64 is the
# largest Eigen uses: an AVX-512 build keeps its natural layout, and every other instruction set
# gets the same one (over-aligned, never under-aligned). PUBLIC: every consumer (CMake or pkg-config) compiles with the same values;
# coop/model/abi.hpp makes a consumer without them fail to link.
set(COOP_EIGEN_LAYOUT_DEFINITIONS EIGEN_MAX_ALIGN_BYTES=64 EIGEN_MAX_STATIC_ALIGN_BYTES=64
    CACHE INTERNAL "Eigen layout definitions of coop::model")
target_compile_definitions(coop_model PUBLIC ${COOP_EIGEN_LAYOUT_DEFINITIONS})
