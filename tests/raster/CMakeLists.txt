tessera_test(test_raster
  test_setup.cpp
  test_coverage.cpp
  test_output_merger.cpp
  test_determinism.cpp
  test_trace.cpp
  test_state.cpp
  test_threading.cpp
  test_render_to_texture.cpp
  test_render_pass.cpp
)
# The GPU tessellator's invariants (its llvmpipe comparison is in tests/glref_compare).
tessera_test(test_tessellator_gpu test_tessellator_gpu.cpp)
# The adaptive (course) tessellator: patterns, crack-freeness on welded seams, caps.
tessera_test(test_tessellator_adaptive test_tessellator_adaptive.cpp)
# The tessellation stage in the pipeline: tessellators through draw(), seams, the cap.
tessera_test(test_tessellation test_tessellation.cpp)
# Coverage against Mesa llvmpipe (skips where EGL gives no context).
if(TARGET tessera_glref)
  tessera_test(test_llvmpipe_coverage test_llvmpipe_coverage.cpp)
  target_link_libraries(test_llvmpipe_coverage PRIVATE tessera_glref)
endif()
