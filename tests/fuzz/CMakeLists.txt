# libFuzzer targets (clang only; configure with -DECAIF_FUZZ=ON, see scripts/fuzz).
foreach(target model_file scenario sweep)
  add_executable(${target}_fuzzer ${target}_fuzzer.cc)
  target_link_libraries(${target}_fuzzer PRIVATE ecaif_bench ecaif_io ecaif_scenarios ecaif_options)
  target_link_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer)
endforeach()
