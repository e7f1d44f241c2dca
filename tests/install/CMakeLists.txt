# Installs tessera into a scratch prefix and builds a tiny consumer against it with
# find_package(tessera), then runs it: proves the installed package is usable.
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-test
    -DGENERATOR=${CMAKE_GENERATOR}
    -DWITH_GLREF=$<IF:$<TARGET_EXISTS:tessera_glref>,ON,OFF>
    -DEXAMPLE_SRC=${PROJECT_SOURCE_DIR}/docs/examples/compare_my_shader
    -DEXAMPLE_SCENE=${PROJECT_SOURCE_DIR}/scenes/assets/models/BoxTextured/BoxTextured.gltf
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 900)
