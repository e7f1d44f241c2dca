# techniques/: the course's shading techniques as functors, each with its GLSL counterpart beside
# its header, and the registry that names them (docs/techniques.md). Between raster/ and scenes/:
# scenes use it, it never includes scenes.
set(_tessera_glsl_dir ${CMAKE_CURRENT_SOURCE_DIR}/include/tessera/techniques)
set(_tessera_glsl background.vert background.frag lit.vert lit.frag toon.frag displacement.tese
  normalmap.vert normalmap.frag emnm.frag surface_detail.vert parallax.frag offset_limited.frag pom.frag relief.frag cone.frag relaxed_cone.frag sphere_trace.frag horizon.frag dual_depth_relief.frag relief_prewarp.frag
  mirror.frag glass.frag diffuse.frag glossy.frag pbr.frag)

# Each GLSL file becomes a string (tessera::techniques::glsl::<stem>_<ext>), `#include "x"` lines
# replaced by the file x beside it, so the GL harness compiles what a student reads.
set(_tessera_glsl_cpp ${CMAKE_CURRENT_BINARY_DIR}/glsl_sources.cpp)
set(_glsl_text "// Generated from techniques/include/tessera/techniques/*.{vert,frag,glsl}.\nnamespace tessera::techniques::glsl {\n")
foreach(f ${_tessera_glsl})
  file(READ ${_tessera_glsl_dir}/${f} _src)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_tessera_glsl_dir}/${f})
  string(REGEX MATCHALL "#include \"[^\"]+\"" _includes "${_src}")
  foreach(inc ${_includes})
    string(REGEX REPLACE "#include \"([^\"]+)\"" "\\1" _name "${inc}")
    file(READ ${_tessera_glsl_dir}/${_name} _inc_src)
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_tessera_glsl_dir}/${_name})
    string(REPLACE "${inc}" "${_inc_src}" _src "${_src}")
  endforeach()
  string(REPLACE "." "_" _id ${f})
  string(APPEND _glsl_text "extern const char ${_id}[];\nconst char ${_id}[] = R\"glsl(${_src})glsl\";\n")
endforeach()
string(APPEND _glsl_text "}  // namespace tessera::techniques::glsl\n")
file(CONFIGURE OUTPUT ${_tessera_glsl_cpp} CONTENT "${_glsl_text}" @ONLY)

add_library(tessera_techniques STATIC
  src/registry.cpp
  src/shaderlib.cpp
  src/lit.cpp
  src/toon.cpp
  src/displacement.cpp
  src/surface_detail.cpp
  src/relief_prewarp.cpp
  src/normalmap.cpp
  src/emnm.cpp
  src/env_program.cpp
  src/mirror.cpp
  src/glass.cpp
  src/diffuse.cpp
  src/glossy.cpp
  src/pbr.cpp
  src/envmap.cpp
  src/env_convert.cpp
  src/env_files.cpp
  src/env_filter.cpp
  src/bake.cpp
  src/bake_files.cpp
  ${_tessera_glsl_cpp}
)
add_library(tessera::techniques ALIAS tessera_techniques)
# The pre-filters' kernels use eight-lane vector types, all inlined into their two builds
# (baseline and AVX2): GCC's note that AVX arguments change the ABI does not apply to them.
set_source_files_properties(src/env_filter.cpp PROPERTIES COMPILE_OPTIONS -Wno-psabi)
target_include_directories(tessera_techniques PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(tessera_techniques PUBLIC tessera_raster tessera_shading tessera_flags
  PRIVATE OpenImageIO::OpenImageIO)  # the baked maps' files (bake_files.cpp)
set_target_properties(tessera_techniques PROPERTIES EXPORT_NAME techniques OUTPUT_NAME tessera_techniques)
install(TARGETS tessera_techniques EXPORT tesseraTargets)
# Headers and their GLSL twins, side by side.
install(DIRECTORY include/tessera DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
