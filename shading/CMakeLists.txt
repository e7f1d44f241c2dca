# shading/: what functors use. Lane types, GLSL-named maths, derivatives, colour encodings,
# textures and samplers. Depends on nothing else of tessera's.
add_library(tessera_shading STATIC
  src/color.cpp
  src/exactmath.cpp
  src/format.cpp
  src/image_io.cpp
  src/sampler.cpp
  src/sampler_avx2.cpp
  src/texture.cpp
  src/texture3d.cpp
  src/texture_cube.cpp
)
add_library(tessera::shading ALIAS tessera_shading)
target_include_directories(tessera_shading PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(tessera_shading PUBLIC glm::glm tessera_flags PRIVATE OpenImageIO::OpenImageIO)
set_target_properties(tessera_shading PROPERTIES EXPORT_NAME shading OUTPUT_NAME tessera_shading)
install(TARGETS tessera_shading EXPORT tesseraTargets)
install(DIRECTORY include/tessera DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The AVX2 kernels: compiled for AVX2 (no FMA: contraction stays off), called only on CPUs that
# have it. They give the same bits as the SSE2 and scalar paths.
set_source_files_properties(src/sampler_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2")
