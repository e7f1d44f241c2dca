# scenes/: what turns files into draws. glTF loading (gltf/), rendering loaded scenes (render/),
# the OpenGL reference renderer (glref/), and the `tessera` command-line tool (cli/).
add_subdirectory(gltf)
add_subdirectory(render)
if(TESSERA_GLREF)
  add_subdirectory(glref)
endif()
add_subdirectory(cli)
