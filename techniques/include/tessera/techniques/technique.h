// The technique registry: every shading technique by name, with its description, its typed
// parameters, what it needs from the material and the scene, its GLSL counterpart, and how it
// draws.
//
// A technique is a pair of functors (vertex and fragment, templates on the lane type, written like
// the GLSL beside them) plus what a renderer must know to drive them. A renderer (scenes/, a test,
// a user's program) asks the registry for a technique, checks and parses the user's parameters
// with parseParameters(), and creates a Program for one frame (camera and environment fixed);
// the Program draws one surface per call with the technique's functors. docs/techniques.md shows
// how to write one.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "tessera/raster/pipeline.h"
#include "tessera/raster/target.h"
#include "tessera/shading/texture3d.h"
#include "tessera/techniques/surface.h"

namespace tessera::techniques {

/// A bad parameter name or value, or a frame the technique cannot shade (a missing environment).
/// The message names the technique and its valid parameters.
struct ParameterError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

enum class ParameterType {
  number,     ///< one float in [min, max]
  integer,    ///< one integer in [min, max]
  direction,  ///< x,y,z, not zero (normalised where used)
  boolean,    ///< 0 or 1
  image,      ///< a path to an image, which the renderer loads (FrameInputs::images)
  file,       ///< a path to a file the technique reads itself (a baked map, say)
  choice,     ///< one of Parameter::choices by name; its GLSL uniform is the index (an int)
};
const char* parameterTypeName(ParameterType t);

/// When a parameter applies. A parameter given where it does not apply is an error, not ignored.
enum class ParameterUse { always, withoutEnvironment, withEnvironment };

struct Parameter {
  std::string name;
  ParameterType type = ParameterType::number;
  std::string description;
  std::vector<float> defaultValue;  ///< 1 value, or 3 for a direction; none for an image
  float min = 0.0f, max = 1.0f;     ///< numbers and integers
  ParameterUse use = ParameterUse::always;
  /// An image read by its first channel only (a grey height map): a colour one gets a note.
  bool firstChannel = false;
  /// A choice's names, in the order of their indices; defaultValue holds the default's index.
  std::vector<std::string> choices = {};
};

/// Parsed parameter values: every parameter of the technique, given or defaulted.
class ParameterValues {
 public:
  float number(const std::string& name) const;
  int integer(const std::string& name) const { return int(number(name)); }
  bool boolean(const std::string& name) const { return number(name) != 0.0f; }
  /// A choice's index (Parameter::choices).
  int choice(const std::string& name) const { return int(number(name)); }
  glm::vec3 vec3(const std::string& name) const;
  /// An image or file parameter's path as given; empty when it was not.
  std::string path(const std::string& name) const;
  /// Whether the user gave the parameter (false: its default).
  bool given(const std::string& name) const;

  std::map<std::string, std::vector<float>> values;
  std::map<std::string, std::string> paths;  ///< image and file parameters that were given
  std::vector<std::string> givenNames;
};

/// What a technique reads, so a renderer prepares it (and says what is missing).
struct Needs {
  bool normals = true;    ///< vertex normals (flat normals are computed when absent)
  bool tangents = false;  ///< tangents wherever the material has a normal map
  enum class Environment { none, optional, required } environment = Environment::none;
  /// The material's textures it samples, by glTF name ("baseColorTexture", ...).
  std::vector<std::string> materialTextures;
  /// A boolean parameter that, when set, asks the renderer for each surface's dynamic cube map
  /// (Surface::reflection: the other surfaces seen from its centre); empty: never.
  std::string reflectionParameter;
};

struct SurfaceDerivatives;

/// What a technique's GLSL twin reads beyond GlslSource's fixed protocol, for one surface: the
/// textures its program made or loaded (a height map, a baked cone map), the surface's tangent
/// vectors, and uniforms of its own. A GL host (scenes/glref) binds these to draw the frame the
/// program draws, with the same texels.
struct GlslBindings {
  struct Texture {
    std::string uniform;  ///< the sampler's name in the GLSL
    const Texture2D* texture2D = nullptr;
    const Texture3D* texture3D = nullptr;  ///< level 0, trilinear, repeat in s and t, clamp in r
    const TextureCube* textureCube = nullptr;  ///< every level, trilinear, seamless
    /// A 2D texture's sampler state, when given; else `nearest` and `clampToEdge` say.
    std::optional<Sampler> sampler = std::nullopt;
    bool nearest = false;      ///< GL_NEAREST and level 0 only (else trilinear)
    bool clampToEdge = false;  ///< else repeat
  };
  std::vector<Texture> textures;
  std::vector<std::pair<std::string, std::vector<float>>> uniforms;  ///< float, vec2 or vec3
  std::vector<std::pair<std::string, int>> intUniforms;
  /// dp/du and dp/dv per vertex, for surface_detail.vert's attributes 6 and 7; null: none.
  std::shared_ptr<const SurfaceDerivatives> derivatives;
  /// What the pointers above point into, kept alive with the bindings.
  std::vector<std::shared_ptr<const void>> keepAlive;
};

/// A technique bound to its parameters and one frame: draws surfaces.
class Program {
 public:
  virtual ~Program() = default;
  /// Draws one surface with the technique's functors (the call's state, indices and vertex count
  /// are the caller's).
  virtual DrawStats draw(const DrawCall& call, const Framebuffer& fb,
                         const Surface& surface) const = 0;
  /// draw(), recording the history of one pixel (raster/trace.h) through the same functors and
  /// pipeline. The default draws untraced and lists the draw in trace.untracedDraws, so that the
  /// history says what it lacks; TraceableProgram implements both with one function.
  virtual DrawStats drawTraced(const DrawCall& call, const Framebuffer& fb, const Surface& surface,
                               PixelTrace& trace) const;
  /// What the technique draws behind the geometry (an environment, say), called once after the
  /// opaque draws and before the blended ones, where the depth buffer holds the far plane wherever
  /// nothing was drawn. false: it draws none.
  virtual bool hasBackground() const { return false; }
  virtual DrawStats drawBackground(const Framebuffer& /*fb*/) const { return {}; }
  virtual DrawStats drawBackgroundTraced(const Framebuffer& fb, PixelTrace& trace) const;
  /// What the technique's GLSL needs bound to draw `surface` as draw() draws it (see
  /// GlslBindings); none by default.
  virtual GlslBindings glslBindings(const DrawCall& /*call*/, const Surface& /*surface*/) const {
    return {};
  }
};

/// A Program whose draws are traced by the same code that renders them: implement render() (and
/// renderBackground()) once, with drawTraceable() (raster/pipeline.h) passing `trace` on; a null
/// trace is the ordinary draw.
class TraceableProgram : public Program {
 public:
  DrawStats draw(const DrawCall& call, const Framebuffer& fb, const Surface& s) const final {
    return render(call, fb, s, nullptr);
  }
  DrawStats drawTraced(const DrawCall& call, const Framebuffer& fb, const Surface& s,
                       PixelTrace& trace) const final {
    return render(call, fb, s, &trace);
  }
  DrawStats drawBackground(const Framebuffer& fb) const final {
    return renderBackground(fb, nullptr);
  }
  DrawStats drawBackgroundTraced(const Framebuffer& fb, PixelTrace& trace) const final {
    return renderBackground(fb, &trace);
  }

 protected:
  virtual DrawStats render(const DrawCall& call, const Framebuffer& fb, const Surface& s,
                           PixelTrace* trace) const = 0;
  virtual DrawStats renderBackground(const Framebuffer& /*fb*/, PixelTrace* /*trace*/) const {
    return {};
  }
};

/// GLSL source text of a technique's counterpart (GLSL 3.30 core, `#include` lines resolved). The
/// host (the GL reference, scenes/glref) drives every technique's GLSL the same way: lit.vert's
/// attributes and uniforms, the material's uniforms as lit.frag names them, and each parameter as
/// a uniform of its own name (number: float, integer: int, boolean: bool, direction: vec3 in
/// world space, unit length; see worldDirection()).
struct GlslSource {
  std::string_view vertex, fragment;
  bool empty() const { return fragment.empty(); }
};

struct Technique {
  std::string name;
  std::string description;  ///< one line
  std::vector<Parameter> parameters;
  Needs needs;
  GlslSource glsl;
  /// Whether its program draws --view uv and --view depth itself (FrameInputs::output): true for
  /// techniques that shade another point than the one rasterized (the surface-detail ones).
  bool detailViews = false;
  /// Creates the frame's program. `values` come from parseParameters(); throws ParameterError if
  /// the frame lacks what the technique requires. This is where a technique does its
  /// pre-computation: what depends on the parameters and the frame is computed here, once per
  /// frame; what depends on a material's textures (a map derived from a height map, say) the
  /// program computes on its first draw of that texture and keeps.
  std::function<std::unique_ptr<Program>(const ParameterValues& values, const FrameInputs& frame)>
      create;
};

/// Every registered technique, in registration order (the built-in ones first).
const std::vector<const Technique*>& registry();
/// The technique of that name, or null.
const Technique* findTechnique(std::string_view name);
/// Adds a technique (a user's own); throws std::invalid_argument if the name is taken or empty.
/// Not thread-safe against concurrent registry() readers: register before rendering.
void registerTechnique(Technique technique);
/// "lit, mirror, ..." (for messages).
std::string techniqueNameList();

/// Checks and parses `key=value` parameters for `t`: an unknown name, a malformed or out-of-range
/// value, or a parameter that does not apply (with or without an environment) is a
/// ParameterError naming the technique's valid parameters. Values are text as the command line
/// gives them: "0.2", "1", "-0.4,0.6,0.7".
ParameterValues parseParameters(const Technique& t, const std::map<std::string, std::string>& given,
                                bool withEnvironment);

/// A direction parameter (given in view space: x right, y up, z towards the viewer) in world
/// space, unit length: what a technique's functors and its GLSL uniform of the same name get.
glm::vec3 worldDirection(const FrameInputs& frame, glm::vec3 viewDirection);

/// The parameters of one directional light as lit has them: `light` (towards the light, view
/// space) and `ambient` (the constant term), used as `use` says.
std::vector<Parameter> directionalLightParameters(ParameterUse use);

/// "name  type  default  range: description" lines for `tessera techniques`.
std::string describe(const Technique& t);

}  // namespace tessera::techniques
