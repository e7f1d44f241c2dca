// Conversions between the four environment mappings (envmap.h), and the cube layouts of files.
//
// convert() resamples with a filter that neither aliases nor blurs more than it must. For each
// output texel it takes the ratio of its solid angle to the source texel's at that direction (the
// two mappings' Jacobians): up to 2 source texels per output texel, one bicubic (Catmull-Rom)
// lookup of level 0 at the texel's centre; beyond, a box filter over the texel sampled by K x K
// bicubic lookups, K = ceil(sqrt(ratio / 2)), each covering at most two source texels; beyond K =
// 8, 8 x 8 trilinear lookups at the source level where they suffice. Float throughout (HDR kept);
// negative lobes are clamped at 0. docs/environment-maps.md has the measured round trips.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "tessera/techniques/envmap.h"

namespace tessera::techniques::env {

/// The output size that keeps the source's texel density: `size` is the cube's face, the height of
/// a lat-long or paraboloid image (2 size x size) and the side of a sphere map.
int32_t defaultSize(const EnvMap& from, Mapping to);

/// `from` resampled into `to` at `size` (see above); RGBA32F with a box-filtered mip chain. The
/// same mapping at the same size is the texels unchanged.
/// Throws std::invalid_argument for an empty source or a size outside 1..16384.
EnvMap convert(const EnvMap& from, Mapping to, int32_t size);

// --- Cube layouts --------------------------------------------------------------------------------
//
//   faces   six images +X, -X, +Y, -Y, +Z, -Z, each face as texture_cube.h's face table has it
//   hcross  4 x 3 faces:      .  +Y  .   .         every face unrotated
//                            -X  +Z  +X  -Z
//                             .  -Y  .   .
//   vcross  3 x 4 faces:      .  +Y  .             -Z rotated by 180 degrees, so that every edge
//                            -X  +Z  +X            the cross shares is the same cube edge
//                             .  -Y  .
//                             .  -Z  .
//   hstrip  6 x 1 faces +X, -X, +Y, -Y, +Z, -Z from left to right, unrotated
//   vstrip  1 x 6 faces +X, -X, +Y, -Y, +Z, -Z from top to bottom, unrotated
// Empty cells of the crosses are written black with alpha 0.
enum class CubeLayout { faces, hcross, vcross, hstrip, vstrip };
const char* layoutName(CubeLayout l);
std::optional<CubeLayout> parseLayout(std::string_view name);
/// The layout of one image from its proportions (3:4 vcross, 4:3 hcross, 6:1 and 1:6 strips).
std::optional<CubeLayout> layoutFromSize(int32_t width, int32_t height);
/// The face size of a layout image of width x height (0 when the proportions do not fit).
int32_t layoutFaceSize(CubeLayout l, int32_t width, int32_t height);
/// Where face f's texel (i, j) of a face of `size` texels lies in the layout image.
glm::ivec2 layoutTexel(CubeLayout l, int face, int32_t i, int32_t j, int32_t size);

/// Cuts a cube (RGBA32F, with mip chain) out of a layout image (not `faces`). Throws
/// std::invalid_argument when the proportions do not fit the layout.
TextureCube cubeFromLayout(const Texture2D& image, CubeLayout l);
/// Lays out level `level` of a cube into one image (not `faces`), RGBA32F, one level.
Texture2D layoutImage(const TextureCube& cube, CubeLayout l, int level = 0);

// --- Files ---------------------------------------------------------------------------------------

/// An environment read from files, and what was found in them.
struct LoadedEnvMap {
  EnvMap map;            ///< RGBA32F with mips; NaN and Inf channel values replaced by 0
  std::string layout;    ///< "latlong", "sphere", "paraboloid", a cube layout's name or "six faces"
  size_t nonFinite = 0;  ///< NaN and Inf channel values found (and replaced)
  std::string format;    ///< the file's texel format as loaded (formatName)
  int32_t width = 0, height = 0;  ///< the image's size (one face's for six faces)
};

/// Reads `spec`: one image, its mapping found from its proportions (2:1 lat-long, 1:1 sphere map,
/// 4:3 and 3:4 crosses, 6:1 and 1:6 strips) unless `from` says (paraboloid for a 2:1 pair), or
/// six comma-separated faces +X,-X,+Y,-Y,+Z,-Z. 8-bit images are sRGB-decoded unless `linear`.
/// Throws std::invalid_argument for a malformed spec (not one or six names, an empty name, six
/// faces with `from` other than cube) and std::runtime_error, naming the file, for a file that
/// cannot be read or whose shape fits no layout (or faces that are not square or differ in size).
LoadedEnvMap loadEnvMap(const std::string& spec, std::optional<Mapping> from, bool linear);

}  // namespace tessera::techniques::env
