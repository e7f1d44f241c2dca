# The glTF loader: real models (scenes/assets, and ../shared when present), a handmade file that
# exercises every conversion, and hostile inputs that must all give a LoadError.
tessera_test(test_gltf test_gltf.cpp)
target_link_libraries(test_gltf PRIVATE tessera_scenes nlohmann_json::nlohmann_json)

# Computed vertex attributes: flat normals, MikkTSpace tangents against the TANGENTs real models
# supply (the angle distribution is printed).
tessera_test(test_tangents test_tangents.cpp)
target_link_libraries(test_tangents PRIVATE tessera_render)
