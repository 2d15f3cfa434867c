# The commands' work as a library, sfsat_pipeline (apps/pipeline, tested in
# tests/pipeline): option sources, runs of the hull, track, render and evaluation
# commands and their outputs. It may link every library.
sfsat_add_library(pipeline DIRS apps/pipeline
  DEPS sfsat_core sfsat_ground_truth sfsat_renderer sfsat_scenarios sfsat_sfs sfsat_align
       sfsat_track sfsat_model sfsat_metrics sfsat_reports yaml-cpp::yaml-cpp)
target_compile_definitions(sfsat_pipeline PRIVATE SFSAT_GIT_COMMIT="${SFSAT_GIT_COMMIT}")

# One CLI binary of thin commands (apps/*.cc, apps/commands/*.cc); commands register
# themselves with SFSAT_REGISTER_COMMAND (apps/command_registry.h).
file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cc)
add_executable(sfsat ${app_sources})
sfsat_link_include_folder(${CMAKE_BINARY_DIR}/include/sfsat_apps apps)
target_include_directories(sfsat PRIVATE ${CMAKE_BINARY_DIR}/include/sfsat_apps)
target_link_libraries(sfsat PRIVATE sfsat_pipeline CLI11::CLI11)
sfsat_set_warnings(sfsat)
