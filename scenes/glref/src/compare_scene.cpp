#include "tessera/glref/compare_scene.h"

#include <memory>
#include <stdexcept>

#include "tessera/glref/glref.h"
#include "tessera/glref/scene_gl.h"
#include "tessera/techniques/technique.h"

namespace tessera::glref {

SceneComparison compareScene(const scene::Scene& scene, const scene::RenderSettings& settings,
                             int glDevice, const Threshold& threshold, size_t worst) {
  if (settings.convention != Convention::gl)
    throw NotComparable("compare renders in the GL convention, OpenGL's own");
  if (settings.subdivision.mode != scene::Subdivision::Mode::off)
    throw NotComparable(
        "--subdivide and --displace: the GL reference draws the scene's own triangles, without a "
        "tessellation stage");
  if (settings.view == scene::View::uv || settings.view == scene::View::depth) {
    const techniques::Technique* t = techniques::findTechnique(settings.technique);
    if (t && t->detailViews)
      throw NotComparable("--view " + std::string(scene::viewName(settings.view)) +
                          " with technique " + settings.technique +
                          ": the technique draws this view itself (the point it shades), which "
                          "the GL reference does not; compare its shaded frame instead");
  }
  if (settings.view == scene::View::shaded) {
    const techniques::Technique* t = techniques::findTechnique(settings.technique);
    if (t && t->glsl.empty())
      throw NotComparable("technique '" + settings.technique +
                          "' has no GLSL counterpart to compare with (tessera techniques " +
                          settings.technique + " --glsl prints a technique's)");
  }
  std::string why;
  std::unique_ptr<Context> gl =
      glDevice < 0 ? Context::create(&why) : Context::create(glDevice, &why);
  if (!gl) {
    // No such device is a bad argument; a device that exists but gives no context is a failure.
    if (glDevice >= 0 && why.rfind("no EGL device", 0) == 0)
      throw NotComparable("--gl-device " + std::to_string(glDevice) + ": " + why);
    if (glDevice >= 0)
      throw std::runtime_error("--gl-device " + std::to_string(glDevice) + ": " + why);
    throw std::runtime_error("no OpenGL context for the reference: " + why);
  }
  SceneComparison r;
  r.reference = gl->renderer() + ", OpenGL " + gl->version();
  r.reference +=
      glDevice < 0 ? " (EGL surfaceless)" : " (EGL device " + std::to_string(glDevice) + ")";
  const scene::SceneRenderer renderer(scene, settings);
  std::unique_ptr<SceneGL> ref;
  try {
    ref = std::make_unique<SceneGL>(*gl, scene, settings);
  } catch (const std::invalid_argument& e) {
    std::string what = e.what();
    if (what.rfind("SceneGL: ", 0) == 0) what = what.substr(9);
    throw NotComparable(what);
  }
  const int32_t w = settings.width, h = settings.height;
  r.target = ColorTarget(w, h, renderer.targetFormat());
  DepthTarget depth(w, h);
  renderer.render(r.target, depth);
  ref->render();
  if (r.target.format() == Format::rgba32Float) {
    r.tessera = Image::fromFloat(w, h, 4, reinterpret_cast<const float*>(r.target.data()));
    const std::vector<float> g = ref->readFloat();
    r.gl = Image::fromFloat(w, h, 4, g.data());
  } else {
    r.tessera = Image::fromUint8(w, h, 4, r.target.data());
    const std::vector<uint8_t> g = ref->read();
    r.gl = Image::fromUint8(w, h, 4, g.data());
  }
  r.result = compareImages(r.tessera, r.gl, threshold, worst);
  return r;
}

}  // namespace tessera::glref
