tessera_test(test_raster
  test_setup.cpp
  test_coverage.cpp
)
