// toon: cel shading, the worked example of docs/techniques.md. GLSL twin: toon.frag (with
// lit.vert).
//   diffuse = floor(max(dot(n, light), 0) * bands) / bands      (the light in `bands` flat steps)
//   color   = base.rgb * (ambient + (1 - ambient) * diffuse), alpha 1 (alpha modes ignored)
#pragma once

#include "tessera/techniques/lit.h"

namespace tessera::techniques::toon {

struct FS {
  const Material* m;
  glm::vec3 light;  // world space, unit
  float ambient;
  float bands;
  template <class T>
  void operator()(const lit::Varyings<T>& in, Fragment<T>& frag) const {
    TESSERA_GLSL_TYPES(T);
    const vec4 base = lit::baseColor<T>(*m, in);
    const vec3 n = lit::shadingNormal<T>(*m, in, frag.gl_FrontFacing);
    const T diffuse = floor(max(dot(n, vec3(light)), 0.0f) * bands) / bands;
    frag.color = vec4(vec3(base) * (ambient + (1.0f - ambient) * diffuse), 1.0f);
  }
};

}  // namespace tessera::techniques::toon
