// Environment maps: what `--env PATH` loads, and the two cube maps the lit technique samples.
//
// An environment is a cube map of radiance (linear light). It comes from
//   - one lat-long (equirectangular) image, 2:1 (HDR, EXR or LDR), resampled into a cube;
//   - one vertical strip, 1:6, faces +X, -X, +Y, -Y, +Z, -Z from top to bottom;
//   - one horizontal cross, 4:3 (TextureCube::fromHorizontalCross's unfolding);
//   - six files "px,nx,py,ny,pz,nz": +X, -X, +Y, -Y, +Z, -Z, comma-separated.
// 8-bit images are sRGB-decoded (plain UNORM data with `linear`, the CLI's --linear); 16-bit and
// float images (HDR, EXR) are linear and keep values above 1.
//
// The lat-long mapping (the convention of Blender, three.js and the glTF sample viewer, so that an
// HDRI faces the same way as there), for a unit direction d = (x, y, z), +Y up:
//     u = 0.5 + atan2(z, x) / (2 pi)      (0..1 left to right: -X at the edges, +X in the middle,
//                                          +Z at u = 0.75, -Z at u = 0.25)
//     v = acos(y) / pi                    (0 at the top row: +Y, the sky; 1 at the bottom: -Y)
// and back: phi = 2 pi (u - 0.5), theta = pi v, d = (sin theta cos phi, cos theta, sin theta sin
// phi). Seen from inside, the image is not mirrored: turning right (from -Z towards +X) moves right
// in the image. The cube's faces follow the Vulkan face table (texture_cube.h); a lat-long image W
// wide becomes faces of W / 4 texels (the lat-long's texel density at the equator), each cube
// texel the bilinear lat-long lookup (u wraps, v clamps) at its centre's direction.
//
// The lit technique's image-based light (render.h, docs/scenes.md) reads
//   - `radiance`: the environment with a box-filtered mip chain (background, specular term);
//   - `irradiance`: a small cube whose texel for direction n is the cosine-weighted mean of the
//     radiance over the hemisphere around n, (1/pi) integral L(w) max(0, n.w) dw, computed from
//     the radiance's level of at most 32x32 texels per face (the diffuse term: albedo x this).
// Everything here uses basic IEEE operations and tessera::exact (no libm): the same bits on every
// CPU.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "tessera/shading/texture.h"
#include "tessera/shading/texture_cube.h"
#include "tessera/techniques/envmap.h"
#include "tessera/techniques/surface.h"

namespace tessera::scene {

/// The lat-long image coordinates (u, v) of a direction (need not be unit; not zero).
glm::dvec2 latLongUv(glm::dvec3 dir);
/// The unit direction of lat-long image coordinates (u, v).
glm::dvec3 latLongDirection(glm::dvec2 uv);

/// The direction (not unit: the face's major component is +-1) through the centre of texel (i, j)
/// of a cube face of `size` texels: the inverse of texture_cube.h's face table.
glm::dvec3 cubeTexelDirection(int face, int32_t i, int32_t j, int32_t size);

enum class EnvironmentLayout {
  latLong,
  verticalStrip,
  horizontalCross,
  faces,
  verticalCross,    ///< 3:4 (env_convert.h's vcross)
  horizontalStrip,  ///< 6:1
  sphere,           ///< a sphere map, 1:1 (envmap.h), resampled into a cube
  paraboloid,       ///< a dual-paraboloid pair, 2:1 with `from` paraboloid, resampled
};
const char* environmentLayoutName(EnvironmentLayout layout);
/// The layout of a single image from its proportions: 1:6 a vertical strip, 4:3 a horizontal
/// cross, 2:1 lat-long; nullopt for anything else.
std::optional<EnvironmentLayout> layoutFromSize(int32_t width, int32_t height);

/// Resamples level 0 of a lat-long texture into a cube of faceSize texels per face (RGBA32F, with
/// a box-filtered mip chain).
TextureCube cubeFromLatLong(const Texture2D& latLong, int32_t faceSize);

/// The irradiance cube of `radiance` (see the top of this file): `size` texels per face, from the
/// first radiance level of at most `sourceSize` texels per face. RGBA32F, one level.
TextureCube irradianceCube(const TextureCube& radiance, int32_t size = 16, int32_t sourceSize = 32);

struct Environment {
  TextureCube radiance;    ///< background and specular term; mip chain
  TextureCube irradiance;  ///< diffuse term
  EnvironmentLayout layout = EnvironmentLayout::latLong;
  std::string source;  ///< the --env argument
  /// What techniques derive from the radiance (pre-filtered cubes, other mappings), made on first
  /// use and shared by every frame and every copy of this environment.
  std::shared_ptr<techniques::DerivedMaps> derived = std::make_shared<techniques::DerivedMaps>();
};

/// An environment from a radiance cube (computes its irradiance cube).
Environment makeEnvironment(TextureCube radiance,
                            EnvironmentLayout layout = EnvironmentLayout::faces,
                            std::string source = {});

/// Splits an --env argument into its files: one name, or six comma-separated ones. Throws
/// SettingsError (camera.h; a bad argument) for an empty argument, an empty name or a number of
/// names other than 1 or 6.
std::vector<std::string> splitEnvironmentArgument(const std::string& spec);

/// Loads `--env spec`. `linear`: 8-bit images are UNORM data instead of sRGB. `from` (--env-from)
/// says what a single image is where its shape would say otherwise (a 2:1 paraboloid pair, say).
/// Lat-long images, vertical strips, horizontal crosses and six faces load as above; sphere maps,
/// paraboloid pairs, vertical crosses and horizontal strips through env::loadEnvMap, the first
/// two resampled into a cube by env::convert (docs/environment-maps.md). Throws SettingsError for
/// a malformed argument and std::runtime_error, naming the file, for a file that cannot be read
/// or has proportions no layout has (or six faces that do not match).
Environment loadEnvironment(const std::string& spec, bool linear,
                            std::optional<techniques::env::Mapping> from = std::nullopt);

}  // namespace tessera::scene
