# libFuzzer targets (docs/fuzzing.md; run by .ci/fuzz). Built only with -DTESSERA_FUZZ=ON.
#   fuzz_gltf    arbitrary bytes as a .gltf / .glb file through tessera::scene::loadGltf
#   fuzz_raster  arbitrary draws (vertices, viewports, scissors, state) through tessera::draw
# For coverage of the libraries' code, configure with -DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link
# (and -DTESSERA_SANITIZE=address,undefined), as .ci/fuzz does.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TESSERA_FUZZ needs clang (libFuzzer, -fsanitize=fuzzer); "
    "this build uses ${CMAKE_CXX_COMPILER_ID}. Configure with CXX=clang++ in a fresh build folder.")
endif()

# tessera_fuzzer(NAME src...): one libFuzzer executable in bin/.
function(tessera_fuzzer name)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endfunction()

tessera_fuzzer(fuzz_raster fuzz_raster.cpp)
target_link_libraries(fuzz_raster PRIVATE tessera_raster tessera_shading)

if(TARGET tessera_scenes)
  tessera_fuzzer(fuzz_gltf fuzz_gltf.cpp)
  target_link_libraries(fuzz_gltf PRIVATE tessera_scenes)
else()
  message(STATUS "tessera: fuzz_gltf skipped (TESSERA_SCENES=OFF)")
endif()
