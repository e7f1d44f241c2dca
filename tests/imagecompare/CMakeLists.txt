# The image-compare kit (scenes/imagecompare, docs/image-compare.md): the comparisons on images
# made by hand with expectations worked out from their definitions, the image files, the
# GoogleTest assertions (failure files, TESSERA_UPDATE_GOLDENS), and `tessera diff` run as a
# process.
tessera_test(test_imagecompare test_compare.cpp test_image_io.cpp)
target_link_libraries(test_imagecompare PRIVATE tessera_imagecompare OpenImageIO::OpenImageIO
  nlohmann_json::nlohmann_json)

# EXPECT_IMAGE_MATCHES / ASSERT_IMAGE_MATCHES (header-only) with their failures intercepted.
tessera_test(test_imagecompare_gtest test_gtest_helpers.cpp)
target_link_libraries(test_imagecompare_gtest PRIVATE tessera_imagecompare)

# `tessera diff` run as a process: exit statuses, reports, --json, the heat map file.
tessera_test(test_diff test_diff.cpp)
target_link_libraries(test_diff PRIVATE tessera_imagecompare nlohmann_json::nlohmann_json)
target_compile_definitions(test_diff PRIVATE TESSERA_CLI="$<TARGET_FILE:tessera_cli>")
add_dependencies(test_diff tessera_cli)
