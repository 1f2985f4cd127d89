# ecaif_bench: the `ecaif` command line, model-file reader, batch runner and reporters.
add_library(ecaif_bench
  batch.cc
  check_command.cc
  csv.cc
  csv_table.cc
  doctor_command.cc
  figures.cc
  frames.cc
  infer_command.cc
  merge_command.cc
  model_file.cc
  output_files.cc
  reach_check.cc
  report_command.cc
  reporters.cc
  run_command.cc
  statistics.cc
  sweep.cc
)
add_library(ecaif::bench ALIAS ecaif_bench)
# the commit the build was configured from and whether the tree differed from it (tracked
# changes or untracked files), for manifest.json; re-run cmake to refresh them
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} rev-parse HEAD
                OUTPUT_VARIABLE ECAIF_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE git_commit_status ERROR_QUIET)
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} status --porcelain
                OUTPUT_VARIABLE git_status_text RESULT_VARIABLE git_status_status ERROR_QUIET)
if(NOT git_commit_status EQUAL 0)
  set(ECAIF_GIT_COMMIT "unknown")
endif()
if(git_status_status EQUAL 0 AND git_status_text STREQUAL "")
  set(ECAIF_GIT_DIRTY 0)
else()
  set(ECAIF_GIT_DIRTY 1)
endif()
set_source_files_properties(reporters.cc PROPERTIES COMPILE_DEFINITIONS
  "ECAIF_GIT_COMMIT=\"${ECAIF_GIT_COMMIT}\";ECAIF_GIT_DIRTY=${ECAIF_GIT_DIRTY}")
target_link_libraries(ecaif_bench
  PUBLIC ecaif_core ecaif_scenarios nlohmann_json::nlohmann_json CLI11::CLI11
  PRIVATE ecaif_options PkgConfig::CAIRO ecaif_csv ecaif_sim ecaif_ompl yaml-cpp OpenSSL::Crypto)

add_executable(ecaif main.cc)
target_link_libraries(ecaif PRIVATE ecaif_bench ecaif_options)

if(ECAIF_BUILD_BENCHMARKS)
  # one decision on the paper's EC-AIF joint model at horizons 1..8, with peak memory
  add_executable(ecaif_core_benchmark core_benchmark.cc)
  target_link_libraries(ecaif_core_benchmark PRIVATE ecaif_bench ecaif_options benchmark::benchmark)
endif()
