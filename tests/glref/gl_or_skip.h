// What a test against the OpenGL reference does where no context can be had (a machine without
// Mesa's EGL, say): it skips, with the reason. In CI (the environment variable CI=true) the
// reference is part of what is being tested, so there it fails instead.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

namespace tessera::test {
inline bool glReferenceRequired() {
  const char* ci = std::getenv("CI");
  return ci && std::strcmp(ci, "true") == 0;
}
}  // namespace tessera::test

/// Skips the test (or, with CI=true, fails it) because the GL reference gave no context: `why`.
#define TESSERA_NO_GL_REFERENCE(why)                                                        \
  do {                                                                                      \
    if (::tessera::test::glReferenceRequired())                                             \
      FAIL() << "CI=true and the OpenGL reference did not start (no context through EGL): " \
             << (why);                                                                      \
    GTEST_SKIP() << "no OpenGL context through EGL: " << (why);                             \
  } while (0)
