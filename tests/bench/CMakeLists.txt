# Benchmarks: they measure, they never fail on time.
if(NOT TESSERA_BUILD_BENCH)
  return()
endif()
find_package(benchmark CONFIG REQUIRED)
add_executable(bench_sampler bench_sampler.cpp)
target_link_libraries(bench_sampler PRIVATE tessera_shading benchmark::benchmark)
