# scenes/imagecompare/: the image-compare kit (docs/image-compare.md). Images from files or memory,
# the comparisons (exact, threshold, ulp, fuzzy, PSNR), heat maps, reports, and GoogleTest
# helpers (include/tessera/imagecompare/gtest.h, header-only). Used by `tessera diff` and
# `tessera compare`, and installed for users' own tests: tessera::imagecompare.
add_library(tessera_imagecompare STATIC
  src/compare.cpp
  src/fuzzy.cpp
  src/heat_map.cpp
  src/image.cpp
  src/pixel_test.cpp
  src/report.cpp
)
add_library(tessera::imagecompare ALIAS tessera_imagecompare)
target_include_directories(tessera_imagecompare PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(tessera_imagecompare PUBLIC tessera_flags
  PRIVATE OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json)
set_target_properties(tessera_imagecompare PROPERTIES
  EXPORT_NAME imagecompare OUTPUT_NAME tessera_imagecompare)
install(TARGETS tessera_imagecompare EXPORT tesseraTargets)
install(DIRECTORY include/tessera DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
