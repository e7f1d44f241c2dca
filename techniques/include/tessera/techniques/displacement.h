// Displacement mapping (../shared/COURSE.md, section 2): the tessellation stage's domain functor
// that moves every generated vertex along its normal by a height map. GLSL twin:
// displacement.tese (a tessellation evaluation shader doing the same).
//
//   p'  = p + (h(uv) * scale + bias) * n          h = textureLod(height, uv, lambda).r
//   n'  = normalize(cross(dp'/du, dp'/dv))         dp'/du = dp/du + scale * dh/du * n (same in v)
//
// n is the interpolated unit normal, dp/du and dp/dv the surface's tangent vectors per unit of
// TEXCOORD_0 (surfaceDerivatives(), from the mesh), dh/du and dh/dv central differences of the
// height map one texel of level lambda apart. The dN/du terms of the exact derivative are left
// out (the usual approximation: exact for a plane). With keepNormals the interpolated normal is
// kept instead. The normal's orientation follows n's.
//
// lambda, the level of detail, comes from the generated triangles' screen size: a generated edge
// of E pixels (the adaptive target: --subdivide adaptive:E) spans E / |d(window)/du| in u, which
// is that many texels of the map's level 0 times its width; lambda = log2 of the larger of the
// two (u and v) footprints, so vertices spaced E pixels apart read the height filtered to that
// spacing. With E = 0 (uniform and gpu subdivision, whose spacing is not a screen size) lambda is
// 0: the finest level.
//
// Tessellating a whole surface for a technique (tessellateSurface) runs the pipeline's vertex and
// tessellation stages on the surface's attributes (SurfaceAttributes, the "varyings" of those two
// stages), then hands the generated vertices to the technique as a new surface: any technique
// shades the displaced geometry with its own vertex and fragment functors, unchanged.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "tessera/raster/pipeline.h"
#include "tessera/raster/tessellation.h"
#include "tessera/shading/glsl.h"
#include "tessera/shading/glsl_types.h"
#include "tessera/techniques/shaderlib.h"
#include "tessera/techniques/surface.h"

namespace tessera::techniques {

/// Every vertex attribute a technique may read, plus the tangent vectors per unit of TEXCOORD_0:
/// what the tessellation stage interpolates and displaces (object space).
template <class T>
struct SurfaceAttributes {
  glm::vec<3, T> position;
  glm::vec<3, T> normal;
  glm::vec<4, T> tangent;
  glm::vec<2, T> uv0, uv1;
  glm::vec<4, T> color;
  glm::vec<3, T> dpdu, dpdv;
};

/// Per vertex, dp/du and dp/dv of TEXCOORD_0: each triangle's (exact for its plane), summed over
/// the triangles that use the vertex weighted by their area in uv, and divided by that weight.
/// Triangles with no area in uv add nothing; a vertex with none left gets zero vectors (and keeps
/// its interpolated normal when displaced).
struct SurfaceDerivatives {
  std::vector<glm::vec3> dpdu, dpdv;
};
SurfaceDerivatives surfaceDerivatives(std::span<const glm::vec3> positions,
                                      std::span<const glm::vec2> uvs,
                                      std::span<const uint32_t> indices);

/// The vertex stage of a tessellated surface: the attributes, and gl_Position = mvp * position.
struct AttributeVS {
  const Surface* s;
  const SurfaceDerivatives* d;  ///< may be null: zero tangent vectors
  SurfaceAttributes<float> operator()(uint32_t i, glm::vec4& gl_Position) const;
};

struct DisplacementSettings {
  sampler2D height;  ///< R is the height, 0..1; no map: no displacement (flat subdivision)
  float scale = 0.1f;
  float bias = 0.0f;
  bool keepNormals = false;
};

/// The domain functor: interpolation, then displacement (the file comment).
struct Displace {
  DisplacementSettings settings;
  glm::mat4 mvp{1.0f};
  glm::vec2 viewport{1.0f};  ///< width, height in pixels
  float edgePixels = 0.0f;   ///< E of the file comment; 0: lambda = 0

  SurfaceAttributes<float> operator()(const TessPatch<SurfaceAttributes<float>>& patch,
                                      glm::vec4& gl_Position) const {
    using vec3 = glm::vec3;
    using vec4 = glm::vec4;
    SurfaceAttributes<float> a = InterpolateDomain{}(patch, gl_Position);
    const vec3 n = safeNormalize(a.normal);
    if (settings.height) {
      const float lambda = levelOfDetail(a);
      const HeightSample h = sampleHeight(a.uv0, lambda);
      a.position = a.position + (h.h * settings.scale + settings.bias) * n;
      a.normal = n;
      if (!settings.keepNormals && dot(a.dpdu, a.dpdu) > 0.0f && dot(a.dpdv, a.dpdv) > 0.0f) {
        const vec3 du = a.dpdu + settings.scale * h.dhdu * n;
        const vec3 dv = a.dpdv + settings.scale * h.dhdv * n;
        const vec3 c = cross(du, dv);
        if (dot(c, c) > 1e-30f) a.normal = dot(c, n) < 0.0f ? -safeNormalize(c) : safeNormalize(c);
      }
    } else {
      a.normal = n;
    }
    gl_Position = mvp * vec4(a.position, 1.0f);
    return a;
  }

 private:
  struct HeightSample {
    float h, dhdu, dhdv;
  };
  /// lambda of the file comment.
  float levelOfDetail(const SurfaceAttributes<float>& a) const;
  /// h = textureLod(height, uv, lambda).r and its central differences one texel of level
  /// floor(lambda) apart: dh/du = (h(u + d) - h(u - d)) / 2d, the same in v.
  HeightSample sampleHeight(glm::vec2 uv, float lambda) const;
};

/// A surface after tessellation: the generated vertices' attributes (arrays the new Surface's
/// spans point into), the triangles and each triangle's patch (gl_PrimitiveID).
struct TessellatedSurface {
  std::vector<glm::vec3> positions, normals;
  std::vector<glm::vec4> tangents, colors;
  std::vector<glm::vec2> texcoords[2];
  std::vector<uint32_t> indices;
  std::vector<uint32_t> primitiveIds;
  TessellationStats stats;
  Surface surface;  ///< the input's, with its vertices replaced by the arrays above

  TessellatedSurface() = default;
  TessellatedSurface(TessellatedSurface&&) = default;  // the spans stay valid: moved buffers
  TessellatedSurface& operator=(TessellatedSurface&&) = default;
  TessellatedSurface(const TessellatedSurface&) = delete;  // would leave the spans on the old one
};

/// Runs the vertex and tessellation stages on `surface`'s triangles `indices` (with its
/// derivatives `d`, for displacement) as `tess` says, the domain displacing by `displace`.
/// Attributes the surface lacks stay absent in the result. Throws std::invalid_argument for
/// indices out of range or a bad weld.
TessellatedSurface tessellateSurface(const Surface& surface, std::span<const uint32_t> indices,
                                     const SurfaceDerivatives* d,
                                     const Tessellation<ScreenSpaceEdgeFactor, Displace>& tess,
                                     const PipelineState& state, glm::ivec2 viewport);
/// The same with a constant edge factor (the gpu tessellator's fixed levels).
TessellatedSurface tessellateSurface(const Surface& surface, std::span<const uint32_t> indices,
                                     const SurfaceDerivatives* d,
                                     const Tessellation<ConstantEdgeFactor, Displace>& tess,
                                     const PipelineState& state, glm::ivec2 viewport);

}  // namespace tessera::techniques
