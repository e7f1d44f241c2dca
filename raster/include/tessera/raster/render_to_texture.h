// Render to texture: colour targets that are views of a texture's level, for passes that draw
// into a 2D texture or a cube face and sample the result in later draws (dynamic cube maps,
// impostors). This is what a Vulkan image view of one mip level and array layer used as a
// framebuffer attachment is, or GL's glFramebufferTexture2D(GL_COLOR_ATTACHMENT0, target, tex,
// level).
//
// A texture stores byte formats as packed RGBA8 (R in the lowest byte) and the others as four
// floats per texel, level by level with row 0 at t = 0; a ColorTarget stores rows top first, each
// pixel tightly packed. The two layouts are the same bytes for rgba8Unorm, rgba8Srgb (both hold
// sRGB-encoded bytes: the target encodes on write, the texture decodes on read) and rgba32Float,
// so those levels are viewed in place, with no copy. Other formats are stored differently (r8Unorm
// as four bytes in a texture and one in a target, rgba16Float as floats in a texture and halves
// in a target, ...) and are refused.
//
// Rules, as the APIs have them:
//   - Lifetime. The view points into the texture's storage: the texture must outlive it and keep
//     its storage: no assignment to it, and no generateMipmaps() on a texture created without
//     its full chain (which lays the storage out anew). Create the texture with its mip chain
//     (Texture2D::create, TextureCube::create) and generateMipmaps() keeps the storage.
//   - Mipmaps. A draw writes the viewed level only. After rendering level 0, generateMipmaps()
//     rebuilds the levels below it (glGenerateMipmap's role).
//   - Feedback loops. A draw must not sample the texture it renders into: its tiles run in
//     parallel, so a lookup would read texels that other tiles are writing (GL calls this a
//     rendering feedback loop, with undefined results; Vulkan requires the image layouts to
//     exclude it). tessera does not check: the draw cannot see what its functors sample, and a
//     check per lookup would slow every draw down. Render, then sample in the next draw.
//
//     TextureCube cube = TextureCube::create(Format::rgba32Float, 128);
//     DepthTarget depth(128, 128);
//     for (int f = 0; f < 6; ++f) {
//       ColorTarget face = renderTarget(cube, CubeFace(f));
//       face.clear(glm::vec4(0.0f));
//       depth.clear(1.0f);
//       const glm::mat4 viewProj =
//           cubeFaceProjection(0.1f, 100.0f, call.state.convention) * cubeFaceView(CubeFace(f),
//           eye);
//       draw(call, Framebuffer{&face, &depth}, SceneVS{viewProj, ...}, SceneFS{...});
//     }
//     cube.generateMipmaps();
//     // ... later draws sample `cube` with texture(cube, sampler, dir).
#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "tessera/raster/state.h"
#include "tessera/raster/target.h"
#include "tessera/shading/texture.h"
#include "tessera/shading/texture_cube.h"

namespace tessera {

/// True for the formats whose texture storage a ColorTarget can view: rgba8Unorm, rgba8Srgb and
/// rgba32Float.
constexpr bool isRenderableInPlace(Format f) {
  return f == Format::rgba8Unorm || f == Format::rgba8Srgb || f == Format::rgba32Float;
}

/// A colour target viewing level `level` of `texture` (width(level) x height(level), the
/// texture's format; row 0 of the target is t = 0). Throws std::invalid_argument naming the
/// format when isRenderableInPlace is false for it, and for a level outside the chain.
ColorTarget renderTarget(Texture2D& texture, int level = 0);

/// A colour target viewing level `level` of one face of `cube`; row 0 is t_face = 0 and column 0
/// s_face = 0, as the cube lookups read it. Throws as the 2D overload does, and for a face
/// outside +X..-Z.
ColorTarget renderTarget(TextureCube& cube, CubeFace face, int level = 0);

/// The view matrix of a camera at `centre` rendering cube face `face`: it maps a world point p
/// to view space (sc, -tc, -|rc|) of the direction p - centre, in the spec's face table
/// (texture_cube.h), so that with cubeFaceProjection the point lands at (s_face, t_face) of the
/// face's target, in both conventions. The matrix is a reflection (determinant -1), as the cube
/// map's left-handed face coordinates make it: triangles that are front faces in the world
/// appear with the other winding, so draws that cull swap frontFace (or cull none).
glm::mat4 cubeFaceView(CubeFace face, glm::vec3 centre);

/// The 90-degree, square perspective projection of a cube face (tessera::perspective with a
/// tangent of exactly 1) for convention `c`.
glm::mat4 cubeFaceProjection(float zNear, float zFar, Convention c);

}  // namespace tessera
