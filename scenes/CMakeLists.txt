# scenes/: what turns files into draws. glTF loading (gltf/), rendering loaded scenes (render/),
# the OpenGL reference renderer (glref/), and the `tessera` command-line tool (cli/).
add_subdirectory(gltf)
add_subdirectory(render)
if(TESSERA_GLREF AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/glref/CMakeLists.txt)
  add_subdirectory(glref)
endif()
add_subdirectory(cli)
