tessera_test(test_raster
  test_setup.cpp
  test_coverage.cpp
  test_output_merger.cpp
  test_determinism.cpp
)
