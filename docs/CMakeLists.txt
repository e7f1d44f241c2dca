# The program that renders docs/images/{coverage,quads,tiles,tessellation}.png with tessera itself:
#   build/bin/tessera_figures docs/images
add_executable(tessera_figures figures/figures.cpp)
set_target_properties(tessera_figures PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(tessera_figures PRIVATE tessera_raster)
