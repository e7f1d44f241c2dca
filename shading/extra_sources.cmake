# Cube maps and 3D textures (texture_cube.h, texture3d.h); included by CMakeLists.txt.
target_sources(tessera_shading PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/texture_cube.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/texture3d.cpp
)
