ecaif_add_test(ecaif_bench_tests
  SOURCES
    model_file_test.cc
  LIBS ecaif_bench)
target_compile_definitions(ecaif_bench_tests PRIVATE ECAIF_BINARY_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(ecaif_bench_tests ecaif)
