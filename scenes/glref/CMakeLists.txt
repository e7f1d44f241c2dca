# scenes/glref/: tessera_glref, the GPU oracle. The machine's OpenGL (Mesa llvmpipe) on EGL's
# surfaceless platform, no display. Only libEGL is linked: every GL entry point is resolved with
# eglGetProcAddress, so there is no libGL/libOpenGL dependency. GL types and enums come from
# <GL/glcorearb.h> (Debian: libgl-dev), EGL's from libegl-dev.
#
# Installed as the optional package component `glref` (its own export set): a program that only
# renders, find_package(tessera), needs no OpenGL at all; find_package(tessera COMPONENTS glref)
# adds tessera::glref and tessera::glscene.
include(${PROJECT_SOURCE_DIR}/cmake/tesseraEGL.cmake)
if(NOT tessera_EGL_FOUND)
  list(JOIN tessera_EGL_MISSING ", " _missing)
  message(FATAL_ERROR "tessera_glref needs ${_missing}; install them, or configure with "
    "-DTESSERA_GLREF=OFF")
endif()

add_library(tessera_glref STATIC
  src/glref.cpp
)
add_library(tessera::glref ALIAS tessera_glref)
target_include_directories(tessera_glref PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# EGL is public: the header includes <GL/glcorearb.h>, and a static library's users link libEGL.
target_link_libraries(tessera_glref PUBLIC tessera_deps::EGL tessera_flags)
set_target_properties(tessera_glref PROPERTIES EXPORT_NAME glref OUTPUT_NAME tessera_glref)
install(TARGETS tessera_glref EXPORT tesseraGlrefTargets)
install(DIRECTORY include/tessera DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# The same glTF scenes and debug views drawn with GLSL on the reference (for comparisons and the
# benchmarks against llvmpipe).
add_library(tessera_glscene STATIC src/scene_gl.cpp src/compare_scene.cpp)
add_library(tessera::glscene ALIAS tessera_glscene)
target_link_libraries(tessera_glscene PUBLIC tessera_glref tessera_render tessera_imagecompare tessera_flags)
set_target_properties(tessera_glscene PROPERTIES EXPORT_NAME glscene OUTPUT_NAME tessera_glscene)
install(TARGETS tessera_glscene EXPORT tesseraGlrefTargets)
