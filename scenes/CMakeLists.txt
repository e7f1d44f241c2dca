# scenes/: what turns files into draws. glTF loading (gltf/), rendering loaded scenes (render/),
# the OpenGL reference renderer (glref/), comparing images (imagecompare/), and the `tessera`
# command-line tool (cli/).
add_subdirectory(gltf)
add_subdirectory(render)
add_subdirectory(imagecompare)
if(TESSERA_GLREF)
  add_subdirectory(glref)
endif()
add_subdirectory(cli)
