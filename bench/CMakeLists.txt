# ecaif_bench: the `ecaif` command line (cli/), the batch runner (run/) and the run folder's
# files and reporters (output/); the micro-benchmarks are in perf/.
# bench is a one-way stack of three libraries, cli -> run -> output (cmake/layers.txt): the
# outputs (reporters, CSV, figures, the manifest) know nothing of the runner, and the runner
# nothing of the command line
add_library(ecaif_bench_output
  output/batch_report.cc
  output/build_info.cc
  output/charts.cc
  output/comparison.cc
  output/console_reporter.cc
  output/csv.cc
  output/csv_schema.cc
  output/csv_table.cc
  output/derived_outputs.cc
  output/episode_groups.cc
  output/expectations.cc
  output/figure_canvas.cc
  output/figures.cc
  output/files_reporter.cc
  output/frames.cc
  output/manifest.cc
  output/output_files.cc
  output/paired_statistics.cc
  output/partial_run.cc
  output/process_info.cc
  output/sha256.cc
  output/shard.cc
  output/statistics.cc
  output/suite_outputs.cc
  output/video.cc)
add_library(ecaif_bench_run
  run/batch.cc
  run/batch_resolve.cc
  run/calibration.cc
  run/episode_video.cc
  run/merge.cc
  run/reach_check.cc
  run/suite.cc
  run/sweep.cc)
add_library(ecaif_bench
  cli/bench_command.cc
  cli/calibrate_command.cc
  cli/check_command.cc
  cli/compare_command.cc
  cli/doctor_command.cc
  cli/infer_command.cc
  cli/merge_command.cc
  cli/reach_command.cc
  cli/report_command.cc
  cli/run_command.cc
  cli/run_options.cc
  cli/status_command.cc)
add_library(ecaif::bench ALIAS ecaif_bench)
# FFmpeg (Debian libavformat-dev, libavcodec-dev, libswscale-dev, libavutil-dev): the MP4 videos
# of --video (output/video.h); GLOBAL so that the tests can decode them too
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET GLOBAL libavformat libavcodec libswscale libavutil)
# the commit the binary is built from, for manifest.json: rewritten on every build when HEAD or
# the tree's state changed (cmake/EcaifGitStamp.cmake), so no configure step is needed
set(ECAIF_GIT_STAMP ${CMAKE_CURRENT_BINARY_DIR}/generated/ecaif_git_stamp.h)
add_custom_target(ecaif_git_stamp
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${ECAIF_GIT_STAMP}
          -P ${PROJECT_SOURCE_DIR}/cmake/EcaifGitStamp.cmake
  BYPRODUCTS ${ECAIF_GIT_STAMP}
  COMMENT "Stamping the git commit for manifest.json")
add_dependencies(ecaif_bench_output ecaif_git_stamp)
# (OMPL's headers only, for the version the manifest records: bench links no OMPL library)
target_include_directories(ecaif_bench_output PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_include_directories(ecaif_bench_output SYSTEM PRIVATE ${OMPL_INCLUDE_DIR})
target_link_libraries(ecaif_bench_output
  PUBLIC ecaif_core ecaif_io ecaif_scenarios ecaif_agents nlohmann_json::nlohmann_json
  PRIVATE ecaif_common ecaif_options PkgConfig::CAIRO PkgConfig::LIBAV ecaif_csv yaml-cpp
          OpenSSL::Crypto)
target_link_libraries(ecaif_bench_run
  PUBLIC ecaif_bench_output ecaif_worlds
  PRIVATE ecaif_common ecaif_options ecaif_csv yaml-cpp)
target_link_libraries(ecaif_bench
  PUBLIC ecaif_bench_run CLI11::CLI11
  PRIVATE ecaif_common ecaif_options ecaif_csv yaml-cpp)

add_executable(ecaif cli/main.cc)
target_link_libraries(ecaif PRIVATE ecaif_bench ecaif_options)

if(ECAIF_BUILD_BENCHMARKS)
  add_subdirectory(perf)
endif()
