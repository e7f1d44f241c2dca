# The glTF loader: real models (scenes/assets, and ../shared when present), a handmade file that
# exercises every conversion, and hostile inputs that must all give a LoadError, fast (each within
# CTest's 60 s timeout, sanitizer builds included).
tessera_test(test_gltf test_gltf.cpp QUICK "gltfHostile.*")
target_link_libraries(test_gltf PRIVATE tessera_scenes nlohmann_json::nlohmann_json)

# Computed vertex attributes: flat normals, MikkTSpace tangents against the TANGENTs real models
# supply (the angle distribution is printed).
tessera_test(test_tangents test_tangents.cpp)
target_link_libraries(test_tangents PRIVATE tessera_render)

# The scene renderer's views against independent expectations: analytic UV, llvmpipe's primitive
# ids (when the GL reference is built), transforms, cameras, samplers, sRGB, normal mapping.
tessera_test(test_render test_render.cpp)
target_link_libraries(test_render PRIVATE tessera_render tessera_imagecompare nlohmann_json::nlohmann_json)
if(TARGET tessera_glscene)
  target_link_libraries(test_render PRIVATE tessera_glscene)
  target_compile_definitions(test_render PRIVATE TESSERA_HAVE_GLREF=1)
endif()

# The `tessera` executable run as a process: exit codes, messages, no partial files, --repeat's JSON
# line, scene files, `tessera defaults`, `tessera bake` (its maps against the library's).
tessera_test(test_cli test_cli.cpp)
target_link_libraries(test_cli PRIVATE tessera_scenes tessera_techniques nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli PRIVATE TESSERA_CLI="$<TARGET_FILE:tessera_cli>")
add_dependencies(test_cli tessera_cli)
if(TARGET tessera_glscene)
  target_compile_definitions(test_cli PRIVATE TESSERA_HAVE_GLREF=1)
endif()

# Environment maps: the lat-long mapping, conversion, strip/cross/faces detection and files, the
# irradiance cube, and the lit technique's background and image-based light against analytic
# directions.
tessera_test(test_env_tool test_env_tool.cpp)
target_link_libraries(test_env_tool PRIVATE tessera_scenes tessera_techniques)
target_compile_definitions(test_env_tool PRIVATE TESSERA_CLI="$<TARGET_FILE:tessera_cli>")
add_dependencies(test_env_tool tessera_cli)

tessera_test(test_dynamic_cube test_dynamic_cube.cpp)
target_link_libraries(test_dynamic_cube PRIVATE tessera_render)

tessera_test(test_environment test_environment.cpp)
target_link_libraries(test_environment PRIVATE tessera_render)

# The pixel history of scene renders: traced frames write the same bytes for every view and kind of
# technique; the text and JSON forms.
tessera_test(test_pixel_history test_pixel_history.cpp)
target_link_libraries(test_pixel_history PRIVATE tessera_render nlohmann_json::nlohmann_json)
