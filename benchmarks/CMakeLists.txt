# Google Benchmark micro-benchmarks: benchmarks/*_benchmark.cc -> one binary each, all
# with the main() of benchmark_main.cc (the allocator settings of the CLI first).
add_library(sfsat_benchmark_main STATIC benchmark_main.cc)
target_link_libraries(sfsat_benchmark_main PUBLIC sfsat_core benchmark::benchmark)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cc)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE sfsat_core sfsat_ground_truth sfsat_renderer
                                        sfsat_scenarios sfsat_sfs sfsat_align sfsat_track
                                        sfsat_model sfsat_metrics sfsat_reports
                                        benchmark::benchmark sfsat_benchmark_main)
endforeach()
