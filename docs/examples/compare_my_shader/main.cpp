// compare_my_shader SCENE: a user's technique (unlit.h) against its GLSL on OpenGL, faithful and
// mis-ported. Prints both reports; exits 0 when the faithful port agrees and the mis-port does
// not, as docs/debugging.md shows.
#include <tessera/glref/compare_scene.h>
#include <tessera/imagecompare/report.h>
#include <tessera/scenes/scene.h>

#include <cstdio>
#include <exception>

#include "unlit.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: compare_my_shader SCENE.gltf\n");
    return 2;
  }
  try {
    tessera::techniques::registerTechnique(unlit::technique("unlit"));
    tessera::techniques::registerTechnique(unlit::technique("unlit-misported", true));
    const tessera::scene::Scene scene = tessera::scene::loadGltf(argv[1]);
    tessera::scene::RenderSettings settings;
    settings.width = 320;
    settings.height = 240;
    settings.convention = tessera::Convention::gl;
    settings.params = {{"brightness", "0.8"}};
    // Agreement: within 2/255 of the 0..1 range on 99% of the pixels.
    const tessera::Threshold agree = tessera::Threshold::tolerance(2.0 / 255.0).withMinMatch(0.99);
    bool expected = true;
    for (const char* name : {"unlit", "unlit-misported"}) {
      settings.technique = name;
      const tessera::glref::SceneComparison c =
          tessera::glref::compareScene(scene, settings, -1, agree, 3);
      std::printf("%s against its GLSL on %s\n%s\n", name, c.reference.c_str(),
                  tessera::summary(c.result).c_str());
      expected = expected && c.result.passed == (std::string(name) == "unlit");
    }
    return expected ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "compare_my_shader: %s\n", e.what());
    return 1;
  }
}
