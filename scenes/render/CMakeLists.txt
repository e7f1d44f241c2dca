# Rendering loaded scenes: cameras, debug views, driving the techniques (techniques/), and the attributes glTF
# says to compute when a file leaves them out (flat normals, MikkTSpace tangents).
add_library(tessera_render STATIC
  src/camera.cpp
  src/dynamic_cube.cpp
  src/environment.cpp
  src/pixel_history.cpp
  src/render.cpp
  src/tangents.cpp
  src/wireframe.cpp
)
add_library(tessera::render ALIAS tessera_render)
target_include_directories(tessera_render PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(tessera_render PUBLIC tessera_scenes tessera_techniques tessera_raster tessera_shading tessera_flags)
target_link_libraries(tessera_render PRIVATE nlohmann_json::nlohmann_json)
set_target_properties(tessera_render PROPERTIES EXPORT_NAME render OUTPUT_NAME tessera_render)
install(TARGETS tessera_render EXPORT tesseraTargets)
install(DIRECTORY include/tessera DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
