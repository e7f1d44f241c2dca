# scenes/: what turns files into draws. glTF loading (gltf/), the OpenGL reference renderer
# (glref/), and the `tessera` command-line tool (cli/).
add_subdirectory(gltf)
if(TESSERA_GLREF AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/glref/CMakeLists.txt)
  add_subdirectory(glref)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()
