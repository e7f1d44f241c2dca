# The glTF loader: real models (scenes/assets, and ../shared when present), a handmade file that
# exercises every conversion, and hostile inputs that must all give a LoadError.
tessera_test(test_gltf test_gltf.cpp)
target_link_libraries(test_gltf PRIVATE tessera_scenes nlohmann_json::nlohmann_json)
