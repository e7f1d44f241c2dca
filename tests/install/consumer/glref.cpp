// The glref component of the installed package: links, and reports what EGL gives here.
#include <cstdio>

#include <tessera/glref/glref.h>

int main() {
  std::string why;
  auto gl = tessera::glref::Context::create(&why);
  if (gl)
    std::printf("consumer_glref: %s, %s\n", gl->renderer().c_str(), gl->version().c_str());
  else
    std::printf("consumer_glref: no OpenGL context here (%s)\n", why.c_str());
  return 0;
}
