tessera_test(test_shading
  test_lanes.cpp
  test_sampler.cpp
)
# Cube maps, 3D textures and image formats.
tessera_test(test_cube test_cube.cpp)
tessera_test(test_texture3d test_texture3d.cpp)
tessera_test(test_formats test_formats.cpp)
# The tests write small images of their own through OpenImageIO.
target_link_libraries(test_cube PRIVATE OpenImageIO::OpenImageIO)
target_link_libraries(test_formats PRIVATE OpenImageIO::OpenImageIO)
# LOD against an analytic plane (isotropic and anisotropic).
tessera_test(test_lod test_lod.cpp)
# glsl.h's transcendentals, refract and faceforward against double references, in ulp.
tessera_test(test_lane_math test_lane_math.cpp)
