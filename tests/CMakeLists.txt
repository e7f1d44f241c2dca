# tests/ mirrors the source tree. Three kinds (see docs/testing.md): unit tests of one stage,
# image tests against an independent reference (analytic, llvmpipe), and benchmarks (tests/bench,
# never timed assertions).
find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# tessera_test(NAME src... [QUICK filter]): one GoogleTest executable, registered with CTest.
# Tests matching the QUICK filter (hostile inputs that must fail fast, say) get a 60 s timeout
# instead of 600 s: a hang is caught by CTest, never by a clock inside the test.
function(tessera_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "QUICK" "")
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE tessera_raster tessera_shading GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TESSERA_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  if(arg_QUICK)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${arg_QUICK}"
      PROPERTIES TIMEOUT 60)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${arg_QUICK}"
      PROPERTIES TIMEOUT 600)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endfunction()

foreach(dir raster shading techniques scenes imagecompare glref glref_compare bench install)
  # The suites against the OpenGL reference need it built (-DTESSERA_GLREF=ON, the default).
  if(dir MATCHES "^glref" AND NOT TARGET tessera_glref)
    message(STATUS "tessera: tests/${dir} skipped (no OpenGL reference in this build)")
    continue()
  endif()
  if((dir MATCHES "^(scenes|imagecompare|install)$") AND NOT TARGET tessera_scenes)
    message(STATUS "tessera: tests/${dir} skipped (TESSERA_SCENES=OFF)")
    continue()
  endif()
  add_subdirectory(${dir})
endforeach()
