# tests/glref/: the OpenGL reference harness itself. Skips (visibly) where EGL cannot give a context.
tessera_test(test_glref test_glref.cpp)
target_link_libraries(test_glref PRIVATE tessera_glref)

# GPU parity of whole scenes (glref/compare_scene.h): coverage, every view and technique within
# its stated tolerance of llvmpipe, a mis-ported functor caught (docs/examples/compare_my_shader).
tessera_test(test_compare test_compare.cpp)
target_link_libraries(test_compare PRIVATE tessera_glscene)
target_include_directories(test_compare PRIVATE ${PROJECT_SOURCE_DIR}/docs/examples/compare_my_shader)
