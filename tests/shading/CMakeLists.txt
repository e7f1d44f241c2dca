tessera_test(test_shading
  test_lanes.cpp
  test_sampler.cpp
)
include(extra_tests.cmake OPTIONAL)
