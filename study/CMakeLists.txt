# coop_study (coop::study): studies over many scenarios (sweep files, run directories, the
# merged table and report, Slurm scripts) on top of coop::sim. No process per run: each run's
# scenario is derived in memory and simulated in a worker thread.
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
file(GLOB coop_study_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(coop_study ${coop_study_sources})
add_library(coop::study ALIAS coop_study)
target_include_directories(coop_study PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(coop_study PUBLIC coop_sim coop_io nlohmann_json::nlohmann_json
                                 PRIVATE Threads::Threads)
set_target_properties(coop_study PROPERTIES EXPORT_NAME study)
