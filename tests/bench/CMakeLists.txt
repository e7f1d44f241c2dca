# Benchmarks: they measure, they never fail on time.
if(NOT TESSERA_BUILD_BENCH)
  return()
endif()
find_package(benchmark CONFIG REQUIRED)
add_executable(bench_sampler bench_sampler.cpp)
target_link_libraries(bench_sampler PRIVATE tessera_shading benchmark::benchmark)

if(TARGET tessera_glscene)
  add_executable(bench_scenes bench_scenes.cpp)
  target_link_libraries(bench_scenes PRIVATE tessera_glscene nlohmann_json::nlohmann_json)
  target_compile_definitions(bench_scenes PRIVATE TESSERA_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
endif()

add_executable(bench_memory bench_memory.cpp)
target_link_libraries(bench_memory PRIVATE tessera_raster)

# The tessellation stage alone (tessellateSurface with displacement) and displaced frames
# (SceneRenderer, when scenes/ is built): generated triangles per second, ns per triangle.
add_executable(bench_tessellation bench_tessellation.cpp)
target_link_libraries(bench_tessellation PRIVATE tessera_techniques tessera_raster tessera_shading)
target_compile_definitions(bench_tessellation PRIVATE
  TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TESSERA_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
if(TARGET tessera_render)
  target_link_libraries(bench_tessellation PRIVATE tessera_render)
  target_compile_definitions(bench_tessellation PRIVATE TESSERA_BENCH_FRAMES=1)
endif()

# The surface-detail techniques against the displaced geometry, and their cost beside llvmpipe's
# (docs/surface-detail.md).
if(TARGET tessera_glref)
  add_executable(bench_surface_detail bench_surface_detail.cpp)
  target_link_libraries(bench_surface_detail PRIVATE tessera_techniques tessera_glscene TBB::tbb)
  target_compile_definitions(bench_surface_detail PRIVATE TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# Pre-filtering a real environment map (env_filter.h): the tool run against cmft's, each filter
# alone, 1 and 2 threads (seconds; docs in the file).
if(TARGET tessera_render)
  add_executable(bench_env_filter bench_env_filter.cpp)
  target_link_libraries(bench_env_filter PRIVATE tessera_techniques tessera_render)
  target_compile_definitions(bench_env_filter PRIVATE TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
