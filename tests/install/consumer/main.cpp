// A program outside the tessera tree, built against the installed package: draws a triangle and
// checks two pixels, then draws a camera scene the way the README shows and checks that it comes
// out the right way up in both conventions, then draws a surface with the registry's lit
// technique (its GLSL compiled into the library), then checks the first triangle's picture with
// the image-compare kit (tessera::imagecompare), in memory.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <tessera/imagecompare/compare.h>
#include <tessera/imagecompare/report.h>
#include <tessera/raster/pipeline.h>
#include <tessera/raster/projection.h>
#include <tessera/techniques/technique.h>
#include <glm/gtc/matrix_transform.hpp>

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

// A world-space triangle above and to the left of where the camera looks: it must appear in the
// top-left of the picture.
struct CameraVS {
  glm::mat4 mvp;
  Varyings<float> operator()(uint32_t i, glm::vec4& pos) const {
    const glm::vec3 p[3] = {{-3.0f, 0.3f, 0.0f}, {-0.3f, 0.3f, 0.0f}, {-3.0f, 2.5f, 0.0f}};
    pos = mvp * glm::vec4(p[i], 1.0f);
    return {glm::vec4(1.0f, 0.0f, 0.0f, 1.0f)};
  }
};

struct FS {
  template <class T>
  void operator()(const Varyings<T>& in, tessera::Fragment<T>& frag) const {
    frag.color = in.color;
  }
};

// Counts the red pixels in each quadrant of the picture (row 0 is the top).
bool onlyTopLeft(const tessera::ColorTarget& t, const char* what) {
  int counts[2][2] = {{0, 0}, {0, 0}};
  for (int y = 0; y < t.height(); ++y)
    for (int x = 0; x < t.width(); ++x)
      if (t.read8(x, y).r == 255) ++counts[y * 2 / t.height()][x * 2 / t.width()];
  std::printf(
      "consumer: %s: red pixels top-left %d, top-right %d, bottom-left %d, bottom-right %d\n", what,
      counts[0][0], counts[0][1], counts[1][0], counts[1][1]);
  return counts[0][0] > 100 && counts[0][1] == 0 && counts[1][0] == 0 && counts[1][1] == 0;
}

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

  const glm::mat4 view = glm::lookAt(glm::vec3(0, 0, 5), glm::vec3(0), glm::vec3(0, 1, 0));
  const float fovy = glm::radians(60.0f), aspect = 64.0f / 48.0f;
  bool ok = true;
  for (tessera::Convention c : {tessera::Convention::vulkan, tessera::Convention::gl}) {
    tessera::ColorTarget picture(64, 48, tessera::Format::rgba8Unorm);
    picture.clear(glm::vec4(0.0f));
    tessera::DrawCall camera;
    camera.vertexCount = 3;
    camera.state.convention = c;
    const glm::mat4 mvp = tessera::perspective(fovy, aspect, 0.1f, 100.0f, c) * view;
    tessera::draw(camera, tessera::Framebuffer{&picture, nullptr}, CameraVS{mvp}, FS{});
    ok = onlyTopLeft(picture, c == tessera::Convention::vulkan ? "vulkan" : "gl") && ok;
  }
  // glm::perspective is GL's projection: right under Convention::gl.
  tessera::ColorTarget picture(64, 48, tessera::Format::rgba8Unorm);
  picture.clear(glm::vec4(0.0f));
  tessera::DrawCall camera;
  camera.vertexCount = 3;
  camera.state.convention = tessera::Convention::gl;
  const glm::mat4 mvp = glm::perspective(fovy, aspect, 0.1f, 100.0f) * view;
  tessera::draw(camera, tessera::Framebuffer{&picture, nullptr}, CameraVS{mvp}, FS{});
  ok = onlyTopLeft(picture, "gl with glm::perspective") && ok;
  if (!ok) {
    std::printf("consumer: the camera scene is not the right way up\n");
    return 1;
  }
  // The lit technique from the registry on a screen-filling triangle facing the viewer, lit
  // head-on with ambient 0.25: base colour 0.8 comes out as 0.8 (0.2 if it were a back face).
  const tessera::techniques::Technique* lit = tessera::techniques::findTechnique("lit");
  if (!lit || std::string(lit->glsl.fragment).find("#version 330") == std::string::npos) {
    std::printf("consumer: no lit technique, or no GLSL with it\n");
    return 1;
  }
  const glm::vec3 positions[3] = {{-1.0f, -1.0f, 0.5f}, {3.0f, -1.0f, 0.5f}, {-1.0f, 3.0f, 0.5f}};
  const glm::vec3 normals[3] = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  tessera::techniques::Surface surface;
  surface.vertices.positions = positions;
  surface.vertices.normals = normals;
  surface.material.baseColorFactor = glm::vec4(0.8f, 0.8f, 0.8f, 1.0f);
  const auto program = lit->create(
      tessera::techniques::parseParameters(*lit, {{"light", "0,0,1"}, {"ambient", "0.25"}}, false),
      tessera::techniques::FrameInputs{});
  tessera::ColorTarget shaded(8, 8, tessera::Format::rgba32Float);
  shaded.clear(glm::vec4(0.0f));
  tessera::DrawCall litCall;
  litCall.vertexCount = 3;
  litCall.state.convention = tessera::Convention::gl;  // counter-clockwise in GL: a front face
  program->draw(litCall, tessera::Framebuffer{&shaded, nullptr}, surface);
  if (std::abs(shaded.read(3, 3).r - 0.8f) > 1e-6f) {
    std::printf("consumer: lit gave %g, not 0.8\n", shaded.read(3, 3).r);
    return 1;
  }
  // The image-compare kit on the first picture: all green, as drawn; one pixel off by 3 steps
  // fails exact and passes a tolerance of 3, and the report names the pixel.
  const tessera::Image drawn = tessera::Image::fromUint8(8, 8, 4, target.data(), target.rowPitch());
  std::vector<uint8_t> green(8 * 8 * 4);
  for (size_t i = 0; i < green.size(); i += 4) green[i + 1] = green[i + 3] = 255;
  tessera::Image expected = tessera::Image::fromUint8(8, 8, 4, green.data());
  if (!tessera::compareImages(drawn, expected, tessera::Threshold::exact()).passed) {
    std::printf("consumer: the drawn picture is not all green\n");
    return 1;
  }
  expected.at(5, 2, 1) = 252.0f / 255.0f;
  const tessera::CompareResult off = tessera::compareImages(drawn, expected, {});
  if (off.passed || off.worst.size() != 1 || off.worst[0].x != 5 || off.worst[0].y != 2 ||
      !tessera::compareImages(drawn, expected, tessera::Threshold::tolerance(3)).passed) {
    std::printf("consumer: imagecompare misjudged one pixel:\n%s", tessera::summary(off).c_str());
    return 1;
  }
  std::printf("consumer: imagecompare: %s", tessera::summary(off).c_str());
  std::printf("consumer: ok\n");
  return 0;
}
