# scenes/gltf/: the glTF 2.0 loader. Turns a .gltf/.glb file into a plain, renderer-independent
# scene description (tessera::scene::Scene, see include/tessera/scenes/scene.h). Parsing is
# tinygltf's (Debian's shared library); images are decoded with OpenImageIO, not stb.
add_library(tessera_scenes STATIC
  src/gltf_loader.cpp
  src/image_decode.cpp
)
add_library(tessera::scenes ALIAS tessera_scenes)
target_include_directories(tessera_scenes PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(tessera_scenes
  PUBLIC glm::glm tessera_flags
  PRIVATE TinyGLTF::TinyGLTF OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json)
set_target_properties(tessera_scenes PROPERTIES EXPORT_NAME scenes OUTPUT_NAME tessera_scenes)
install(TARGETS tessera_scenes EXPORT tesseraTargets)
install(DIRECTORY include/tessera DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
