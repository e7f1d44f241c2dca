# Placeholder until the glTF loader lands.
add_library(tessera_scenes INTERFACE)
install(TARGETS tessera_scenes EXPORT tesseraTargets)
