# One CLI binary. Every apps/**/*.cc is compiled in; commands register themselves
# with SFSAT_REGISTER_COMMAND (apps/command_registry.h).
file(GLOB_RECURSE app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(sfsat ${app_sources})
set(app_libs sfsat_core sfsat_renderer sfsat_scenarios CLI11::CLI11)
foreach(module tracker metrics reports)
  if(TARGET sfsat_${module})
    list(APPEND app_libs sfsat_${module})
  endif()
endforeach()
target_link_libraries(sfsat PRIVATE ${app_libs})
sfsat_set_warnings(sfsat)
target_compile_definitions(sfsat PRIVATE SFSAT_GIT_COMMIT="${SFSAT_GIT_COMMIT}")
