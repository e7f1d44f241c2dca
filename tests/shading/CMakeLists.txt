tessera_test(test_shading
  test_lanes.cpp
  test_sampler.cpp
)
include(${CMAKE_CURRENT_SOURCE_DIR}/extra_tests.cmake OPTIONAL)
