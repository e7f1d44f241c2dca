# Finds libEGL and the GL/EGL headers for tessera's OpenGL reference (tessera_glref) and defines
# the imported target tessera_deps::EGL. Used by tessera's own build and by the installed package's
# glref component, so that both look for exactly the same files.
#
# Only libEGL is linked (every GL entry point is resolved with eglGetProcAddress); CMake's
# FindOpenGL is not used because it insists on libOpenGL.so (Debian: libopengl-dev), which the
# reference never needs. Debian packages: libegl-dev (EGL/egl.h, libEGL.so), libgl-dev
# (GL/glcorearb.h).
if(TARGET tessera_deps::EGL)
  set(tessera_EGL_FOUND TRUE)
  return()
endif()
find_path(TESSERA_EGL_INCLUDE_DIR EGL/egl.h)
find_path(TESSERA_GLCOREARB_INCLUDE_DIR GL/glcorearb.h)
find_library(TESSERA_EGL_LIBRARY NAMES EGL)
set(tessera_EGL_FOUND FALSE)
set(tessera_EGL_MISSING "")
if(NOT TESSERA_EGL_INCLUDE_DIR)
  list(APPEND tessera_EGL_MISSING "EGL/egl.h (Debian: libegl-dev)")
endif()
if(NOT TESSERA_GLCOREARB_INCLUDE_DIR)
  list(APPEND tessera_EGL_MISSING "GL/glcorearb.h (Debian: libgl-dev)")
endif()
if(NOT TESSERA_EGL_LIBRARY)
  list(APPEND tessera_EGL_MISSING "libEGL.so (Debian: libegl-dev)")
endif()
if(NOT tessera_EGL_MISSING)
  add_library(tessera_deps::EGL UNKNOWN IMPORTED)
  set_target_properties(tessera_deps::EGL PROPERTIES
    IMPORTED_LOCATION "${TESSERA_EGL_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${TESSERA_EGL_INCLUDE_DIR};${TESSERA_GLCOREARB_INCLUDE_DIR}")
  set(tessera_EGL_FOUND TRUE)
endif()
