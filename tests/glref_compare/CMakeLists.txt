# tests/glref_compare/: texture sampling, the GPU tessellator, the tessellation stage and
# displacement (techniques::Displace against displacement.tese) against Mesa llvmpipe, rendered in
# the test through EGL surfaceless (tessera_glref). The tests skip, with the reason, where EGL gives
# no context.
if(TARGET tessera_glref)
  tessera_test(test_glref_compare test_sampling_llvmpipe.cpp)
  target_link_libraries(test_glref_compare PRIVATE tessera_glref)
  tessera_test(test_tessellator_llvmpipe test_tessellator_llvmpipe.cpp)
  target_link_libraries(test_tessellator_llvmpipe PRIVATE tessera_glref)
  tessera_test(test_tessellation_stage_llvmpipe test_tessellation_stage_llvmpipe.cpp)
  target_link_libraries(test_tessellation_stage_llvmpipe PRIVATE tessera_glref)
  tessera_test(test_displacement_llvmpipe test_displacement_llvmpipe.cpp)
  target_link_libraries(test_displacement_llvmpipe PRIVATE tessera_glref tessera_techniques)
endif()
