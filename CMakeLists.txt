cmake_minimum_required(VERSION 3.25)
project(tessera VERSION 0.1.0 LANGUAGES CXX)

# tessera: a CPU rasterizer that behaves like a GPU. See README.md and docs/architecture.md.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TESSERA_BUILD_TESTS "Build the unit and image tests" ON)
option(TESSERA_BUILD_BENCH "Build the benchmarks" ON)
option(TESSERA_SCENES "Build scenes/: glTF loading and the tessera command-line tool" ON)
option(TESSERA_GLREF "Build the OpenGL (EGL surfaceless) reference renderer" ON)
set(TESSERA_SCHEDULER "tbb" CACHE STRING "Thread scheduler: tbb, or std (plain std::thread, for ThreadSanitizer)")
set_property(CACHE TESSERA_SCHEDULER PROPERTY STRINGS tbb std)
set(TESSERA_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined or thread")

include(GNUInstallDirs)

find_package(glm CONFIG REQUIRED)
find_package(OpenImageIO CONFIG REQUIRED)
# Debian's OpenImageIOConfig.cmake lists /usr/include/opencv4, which exists only with OpenCV
# installed; CMake then refuses to generate. Drop that path (see shared/NOTES.md).
get_target_property(_oiio_inc OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
list(FILTER _oiio_inc EXCLUDE REGEX "opencv4")
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES
  INTERFACE_INCLUDE_DIRECTORIES "${_oiio_inc}" INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "")
find_package(TinyGLTF CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
if(TESSERA_SCHEDULER STREQUAL "tbb")
  find_package(TBB CONFIG REQUIRED)
else()
  find_package(Threads REQUIRED)
endif()

# Floating point is pinned: no fast-math, no FMA contraction, so that every build and every
# x86-64 computes the same bits (see docs/determinism.md).
add_library(tessera_flags INTERFACE)
target_compile_options(tessera_flags INTERFACE -ffp-contract=off -fno-fast-math -Wall -Wextra)
if(TESSERA_SANITIZE)
  set(_tessera_sanitize ${TESSERA_SANITIZE})
  if(TESSERA_SANITIZE MATCHES "undefined" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC's -fsanitize=undefined leaves out float-to-integer conversions that overflow (clang's
    # includes them); they are undefined behaviour all the same.
    string(APPEND _tessera_sanitize ",float-cast-overflow")
  endif()
  target_compile_options(tessera_flags INTERFACE -fsanitize=${_tessera_sanitize} -fno-omit-frame-pointer)
  target_link_options(tessera_flags INTERFACE -fsanitize=${_tessera_sanitize})
endif()
install(TARGETS tessera_flags EXPORT tesseraTargets)

add_subdirectory(shading)
add_subdirectory(raster)
add_subdirectory(techniques)
if(TESSERA_SCENES)
  add_subdirectory(scenes)
endif()
add_subdirectory(docs)

# The umbrella target users link: tessera::tessera.
add_library(tessera INTERFACE)
add_library(tessera::tessera ALIAS tessera)
target_link_libraries(tessera INTERFACE tessera_raster tessera_shading tessera_techniques)
if(TESSERA_SCENES)
  target_link_libraries(tessera INTERFACE tessera_scenes tessera_render)
endif()
install(TARGETS tessera EXPORT tesseraTargets)

include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/tesseraConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/tesseraConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tessera)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tesseraConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(EXPORT tesseraTargets NAMESPACE tessera:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tessera)
if(TARGET tessera_glref)
  # The glref component (cmake/tesseraConfig.cmake.in): installed beside, loaded only on request.
  install(EXPORT tesseraGlrefTargets NAMESPACE tessera::
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tessera)
endif()
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tesseraConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/tesseraConfigVersion.cmake
  ${CMAKE_CURRENT_SOURCE_DIR}/cmake/tesseraEGL.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tessera)

if(TESSERA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

option(TESSERA_FUZZ "Build the libFuzzer targets (clang only; see docs/fuzzing.md)" OFF)
if(TESSERA_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
