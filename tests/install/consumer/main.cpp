// A program outside the tessera tree: draws one triangle and checks two pixels.
#include <cstdio>

#include <tessera/raster/pipeline.h>

template <class T>
struct Varyings {
  glm::vec<4, T> color;
};

struct VS {
  Varyings<float> operator()(uint32_t i, glm::vec4& pos) const {
    const glm::vec2 p[3] = {{-1.0f, -1.0f}, {3.0f, -1.0f}, {-1.0f, 3.0f}};
    pos = glm::vec4(p[i], 0.5f, 1.0f);
    return {glm::vec4(0.0f, 1.0f, 0.0f, 1.0f)};
  }
};

struct FS {
  template <class T>
  void operator()(const Varyings<T>& in, tessera::Fragment<T>& frag) const {
    frag.color = in.color;
  }
};

int main() {
  tessera::ColorTarget target(8, 8, tessera::Format::rgba8Unorm);
  target.clear(glm::vec4(0.0f));
  tessera::DrawCall call;
  call.vertexCount = 3;
  tessera::draw(call, tessera::Framebuffer{&target, nullptr}, VS{}, FS{});
  glm::u8vec4 a = target.read8(0, 0), b = target.read8(7, 7);
  if (a.g != 255 || b.g != 255) {
    std::printf("consumer: unexpected pixels\n");
    return 1;
  }
  std::printf("consumer: ok\n");
  return 0;
}
