// The shader library every technique uses: the pieces of shading that are the same in all of them.
// Each function has its GLSL twin, under the same name, in shaderlib.glsl beside this file.
//
//   safeNormalize      normalize() that maps a zero vector to zero instead of NaN
//   decodeNormal       a tangent-space normal-map texel: rgb * 2 - 1, x and y times `scale`
//   perturbNormal      a tangent-space normal moved into the frame (t, b, n)
//   fresnelSchlickRoughness  Schlick's Fresnel term, damped by roughness
//   EnvironmentBackground    the environment behind everything (a full-screen triangle)
#pragma once

#include <glm/glm.hpp>

#include "tessera/raster/fragment.h"
#include "tessera/raster/pipeline.h"
#include "tessera/raster/target.h"
#include "tessera/shading/glsl.h"
#include "tessera/shading/glsl_types.h"
#include "tessera/techniques/surface.h"

namespace tessera::techniques {

template <class T>
glm::vec<3, T> safeNormalize(const glm::vec<3, T>& v) {
  return v * inversesqrt(max(dot(v, v), T(1e-30f)));
}

/// glTF's normal texture (glTF 2.0, 3.9.3): n_ts = texel.rgb * 2 - 1, with x and y scaled by
/// normalTexture.scale; +Y is "green up".
template <class T>
glm::vec<3, T> decodeNormal(const glm::vec<4, T>& texel, float scale) {
  TESSERA_GLSL_TYPES(T);
  const vec3 m = vec3(texel) * 2.0f - 1.0f;
  return vec3(m.x * scale, m.y * scale, m.z);
}

/// The tangent-space normal `m` in the frame (tangent, bitangent, normal), normalised.
template <class T>
glm::vec<3, T> perturbNormal(const glm::vec<3, T>& n, const glm::vec<3, T>& t,
                             const glm::vec<3, T>& b, const glm::vec<3, T>& m) {
  return safeNormalize(t * m.x + b * m.y + n * m.z);
}

/// Schlick's Fresnel term for reflectance `f0` at normal incidence and cos(theta) = `nv`, its
/// grazing limit lowered for rough surfaces (max(1 - roughness, f0) instead of 1), so that a rough
/// surface does not shine like a mirror at its silhouette.
template <class T>
glm::vec<3, T> fresnelSchlickRoughness(const glm::vec<3, T>& f0, T nv, T roughness) {
  TESSERA_GLSL_TYPES(T);
  const T c = 1.0f - max(nv, 0.0f);
  const T fresnel = c * c * c * c * c;
  return f0 + (max(vec3(1.0f - roughness), f0) - f0) * fresnel;
}

// --- The environment as the background -----------------------------------------------------------
//
// One triangle covering the screen, at the far plane (clip z = w, window depth 1), drawn after the
// opaque draws with depth test LESS_OR_EQUAL and no depth writes: it shades exactly the pixels no
// geometry covers. Its varying is the world-space direction of the view ray through the pixel
// (linear in screen space for both projections, so interpolating it is exact).

template <class T>
struct BackgroundVaryings {
  glm::vec<3, T> dir;
};
struct BackgroundVS {
  glm::vec3 dirs[3];  // the view-ray directions at the triangle's corners
  BackgroundVaryings<float> operator()(uint32_t i, glm::vec4& gl_Position) const {
    static const glm::vec2 corner[3] = {{-1.0f, -1.0f}, {3.0f, -1.0f}, {-1.0f, 3.0f}};
    gl_Position = glm::vec4(corner[i], 1.0f, 1.0f);
    return {dirs[i]};
  }
};
struct BackgroundFS {
  samplerCube environment;
  template <class T>
  void operator()(const BackgroundVaryings<T>& in, Fragment<T>& frag) const {
    TESSERA_GLSL_TYPES(T);
    const vec4 c = texture(environment, in.dir);
    frag.color = vec4(c.x, c.y, c.z, 1.0f);
  }
};

/// The background's vertex functor for a frame: ray directions at NDC (-1,-1), (3,-1), (-1,3),
/// through the points on the near plane that unproject there (perspective), or the view direction
/// (orthographic), in world space.
BackgroundVS backgroundFor(const FrameInputs& frame);
/// The GLSL twin of BackgroundVS and BackgroundFS (background.vert, background.frag: uniforms
/// `vec3 dirs[3]` and `samplerCube environment`).
struct GlslSource;
GlslSource backgroundGlsl();
/// Draws the environment behind what the framebuffer holds (see above); `trace`, when given,
/// records the pixel's history (raster/trace.h).
DrawStats drawEnvironmentBackground(const Framebuffer& fb, const FrameInputs& frame,
                                    const samplerCube& environment, PixelTrace* trace = nullptr);

}  // namespace tessera::techniques
