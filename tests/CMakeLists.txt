# tests/ mirrors the source tree. Three kinds (see docs/testing.md): unit tests of one stage,
# image tests against an independent reference (analytic, llvmpipe), and benchmarks (tests/bench,
# never timed assertions).
find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# tessera_test(NAME src...): one GoogleTest executable, registered with CTest.
function(tessera_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE tessera_raster tessera_shading GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TESSERA_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

foreach(dir raster shading scenes glref glref_compare bench install)
  # The suites against the OpenGL reference need it built (-DTESSERA_GLREF=ON, the default).
  if(dir MATCHES "^glref" AND NOT TARGET tessera_glref)
    message(STATUS "tessera: tests/${dir} skipped (no OpenGL reference in this build)")
    continue()
  endif()
  if((dir STREQUAL "scenes" OR dir STREQUAL "install") AND NOT TARGET tessera_scenes)
    message(STATUS "tessera: tests/${dir} skipped (TESSERA_SCENES=OFF)")
    continue()
  endif()
  add_subdirectory(${dir})
endforeach()
