tessera_test(test_raster
  test_setup.cpp
  test_coverage.cpp
  test_output_merger.cpp
  test_determinism.cpp
  test_state.cpp
  test_threading.cpp
  test_render_to_texture.cpp
)
# Coverage against Mesa llvmpipe (skips where EGL gives no context).
if(TARGET tessera_glref)
  tessera_test(test_llvmpipe_coverage test_llvmpipe_coverage.cpp)
  target_link_libraries(test_llvmpipe_coverage PRIVATE tessera_glref)
endif()
