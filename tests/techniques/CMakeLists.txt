# The technique library: the registry and each technique's functors on single pixels (shadePixel)
# against hand-worked values, the bakes (bake.h) against their definitions, each technique
# against the displaced geometry, and each technique against its GLSL twin on Mesa llvmpipe.
tessera_test(test_techniques test_lit.cpp test_toon.cpp test_displacement.cpp test_bake.cpp
  test_surface_detail.cpp test_normalmap.cpp test_env_techniques.cpp)
target_link_libraries(test_techniques PRIVATE tessera_techniques)
tessera_test(test_env_convert test_env_convert.cpp test_env_projection.cpp)
target_link_libraries(test_env_convert PRIVATE tessera_techniques)

if(TARGET tessera_glscene)
  tessera_test(test_techniques_llvmpipe test_lit_llvmpipe.cpp test_surface_detail_llvmpipe.cpp)
  target_link_libraries(test_techniques_llvmpipe PRIVATE tessera_glscene)
  # Their own executable, so that each stays well under 30 s.
  tessera_test(test_env_techniques_llvmpipe test_env_llvmpipe.cpp)
  target_link_libraries(test_env_techniques_llvmpipe PRIVATE tessera_glscene)
endif()

# The environment pre-filters (env_filter.h): furnace, a bright texel against the analytic Phong
# lobe, SH9 against the brute-force irradiance on the real maps, seams, determinism, the BRDF table
# against a quadrature. The real maps need the scene loader.
tessera_test(test_env_filter test_env_filter.cpp)
target_link_libraries(test_env_filter PRIVATE tessera_techniques)
if(TARGET tessera_render)
  target_link_libraries(test_env_filter PRIVATE tessera_render)
  target_compile_definitions(test_env_filter PRIVATE TESSERA_HAVE_SCENES=1)
endif()
