# tests/glref/: the OpenGL reference harness itself. Skips (visibly) where EGL cannot give a context.
tessera_test(test_glref test_glref.cpp)
target_link_libraries(test_glref PRIVATE tessera_glref)
