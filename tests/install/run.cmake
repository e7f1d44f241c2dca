# Driven by CTest: install, then build and run a consumer against the installed package.
# The package's main targets must not need OpenGL: tesseraTargets.cmake may not mention it, and
# only a consumer asking for COMPONENTS glref loads the GL reference's targets.
file(REMOVE_RECURSE ${WORK_DIR})
function(step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "step failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endfunction()
step(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix)
file(GLOB_RECURSE targets ${WORK_DIR}/prefix/*/tesseraTargets.cmake)
if(NOT targets)
  message(FATAL_ERROR "no tesseraTargets.cmake installed")
endif()
file(READ ${targets} text)
if(text MATCHES "EGL|OpenGL|glref")
  message(FATAL_ERROR "${targets} refers to OpenGL/EGL: tessera::tessera must not need it")
endif()
step(${CMAKE_COMMAND} -S ${CONSUMER_SRC} -B ${WORK_DIR}/build -G ${GENERATOR}
     -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release)
step(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
step(${WORK_DIR}/build/consumer)
if(EXISTS ${WORK_DIR}/build/consumer_gtest)
  step(${CMAKE_COMMAND} -E env TESSERA_IMAGE_OUTPUT_DIR=${WORK_DIR}/images
       ${WORK_DIR}/build/consumer_gtest ${WORK_DIR}/golden.png)
endif()
if(WITH_GLREF)
  step(${CMAKE_COMMAND} -S ${CONSUMER_SRC} -B ${WORK_DIR}/build-glref -G ${GENERATOR}
       -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release -DWITH_GLREF=ON)
  step(${CMAKE_COMMAND} --build ${WORK_DIR}/build-glref)
  step(${WORK_DIR}/build-glref/consumer_glref)
  # docs/debugging.md's worked example: a user's technique compared with its GLSL. It needs an
  # OpenGL context; where EGL gives none (consumer_glref says so), it is built but not run.
  step(${CMAKE_COMMAND} -S ${EXAMPLE_SRC} -B ${WORK_DIR}/build-example -G ${GENERATOR}
       -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release)
  step(${CMAKE_COMMAND} --build ${WORK_DIR}/build-example)
  execute_process(COMMAND ${WORK_DIR}/build-glref/consumer_glref OUTPUT_VARIABLE glout)
  if(glout MATCHES "no OpenGL")
    message(STATUS "compare_my_shader built; not run: ${glout}")
  else()
    step(${WORK_DIR}/build-example/compare_my_shader ${EXAMPLE_SCENE})
  endif()
endif()
message(STATUS "installed tessera builds and runs in a separate project")
