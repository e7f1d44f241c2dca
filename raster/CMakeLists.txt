# raster/: the pipeline. Input assembly, vertex stage, clipping, setup, binning, tiles, quads,
# output merger. Depends on shading/ (it runs functors on quads of lanes).
add_library(tessera_raster STATIC
  src/bin.cpp
  src/clip.cpp
  src/pipeline.cpp
  src/projection.cpp
  src/render_pass.cpp
  src/render_to_texture.cpp
  src/resolve_avx2.cpp
  src/setup.cpp
  src/target.cpp
  src/tessellator_adaptive.cpp
  src/tessellator_gpu.cpp
  src/tessellation.cpp
  src/threading.cpp
)
add_library(tessera::raster ALIAS tessera_raster)
target_include_directories(tessera_raster PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(tessera_raster PUBLIC tessera_shading tessera_flags
  PRIVATE OpenImageIO::OpenImageIO)
if(TESSERA_SCHEDULER STREQUAL "tbb")
  target_link_libraries(tessera_raster PRIVATE TBB::tbb)
  target_compile_definitions(tessera_raster PRIVATE TESSERA_SCHEDULER_TBB)
else()
  target_link_libraries(tessera_raster PUBLIC Threads::Threads)
endif()
# Pass 1 of hidden-surface removal in AVX2 (resolve_avx2.h), called only on CPUs that have it.
set_source_files_properties(src/resolve_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mpopcnt")
set_target_properties(tessera_raster PROPERTIES EXPORT_NAME raster OUTPUT_NAME tessera_raster)
install(TARGETS tessera_raster EXPORT tesseraTargets)
install(DIRECTORY include/tessera DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
