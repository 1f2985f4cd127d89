# ecaif_bench: the `ecaif` command line, model-file reader, batch runner and reporters.
add_library(ecaif_bench
  figures.cc
  infer_command.cc
  model_file.cc
  output_files.cc
  run_command.cc
  statistics.cc
)
add_library(ecaif::bench ALIAS ecaif_bench)
target_link_libraries(ecaif_bench
  PUBLIC ecaif_core ecaif_scenarios nlohmann_json::nlohmann_json CLI11::CLI11
  PRIVATE ecaif_options PkgConfig::CAIRO)

add_executable(ecaif main.cc)
target_link_libraries(ecaif PRIVATE ecaif_bench ecaif_options)

if(ECAIF_BUILD_BENCHMARKS)
  # one decision on the paper's EC-AIF joint model at horizons 1..8, with peak memory
  add_executable(ecaif_core_benchmark core_benchmark.cc)
  target_link_libraries(ecaif_core_benchmark PRIVATE ecaif_bench ecaif_options benchmark::benchmark)
endif()
