#include "tessera/glref/scene_gl.h"

#include <map>
#include <stdexcept>

#include "tessera/scenes/environment.h"
#include "tessera/techniques/displacement.h"
#include "tessera/techniques/shaderlib.h"
#include "tessera/techniques/technique.h"

namespace tessera::glref {
namespace {

const char* kVS = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec2 uv;
layout(location = 2) in vec4 color;
uniform mat4 mvp;
uniform mat3 uvTransform;
out vec2 vUv;
out vec4 vColor;
void main() {
  gl_Position = mvp * vec4(position, 1.0);
  vUv = (uvTransform * vec3(uv, 1.0)).xy;
  vColor = color;
})";

const char* kBaseColorFS = R"(#version 330 core
in vec2 vUv;
in vec4 vColor;
uniform sampler2D baseColorTexture;
uniform int hasTexture;
uniform vec4 baseColorFactor;
out vec4 fragColor;
void main() {
  vec4 c = vec4(baseColorFactor.rgb, 1.0);
  if (hasTexture != 0) c *= texture(baseColorTexture, vUv);
  c *= vColor;
  fragColor = vec4(c.rgb, 1.0);
})";

const char* kUvFS = R"(#version 330 core
in vec2 vUv;
in vec4 vColor;
out vec4 fragColor;
void main() { fragColor = vec4(fract(vUv.x), fract(vUv.y), 0.0, 1.0); })";

const char* kPrimitiveFS = R"(#version 330 core
in vec2 vUv;
in vec4 vColor;
out vec4 fragColor;
void main() {
  uint id = uint(gl_PrimitiveID) + 1u;
  fragColor = vec4(float(id & 255u), float((id >> 8) & 255u), float((id >> 16) & 255u), 255.0) / 255.0;
})";

const char* kDepthFS = R"(#version 330 core
in vec2 vUv;
in vec4 vColor;
out vec4 fragColor;
void main() { fragColor = vec4(vec3(gl_FragCoord.z), 1.0); })";

// The normal and lod views, on the surfaces a SceneRenderer prepared (computed normals, the base
// colour texture's coordinates with their transform applied on the CPU, as tessera's BaseVS and
// NormalVS read them).
const char* kPreparedVS = R"(#version 400 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec2 uv;
uniform mat4 mvp;
uniform mat3 normalMatrix;
out vec3 vNormal;
out vec2 vUv;
void main() {
  gl_Position = mvp * vec4(position, 1.0);
  vNormal = normalMatrix * normal;
  vUv = uv;
})";

// render.cpp's NormalFS: safeNormalize(n) * 0.5 + 0.5.
const char* kNormalFS = R"(#version 400 core
in vec3 vNormal;
in vec2 vUv;
out vec4 fragColor;
void main() {
  vec3 n = vNormal * inversesqrt(max(dot(vNormal, vNormal), 1e-30));
  fragColor = vec4(n * 0.5 + 0.5, 1.0);
})";

// render.cpp's LodFS: textureQueryLod(base colour texture, or a 256x256 trilinear one).x / 8.
const char* kLodFS = R"(#version 400 core
in vec3 vNormal;
in vec2 vUv;
uniform sampler2D lodTexture;
out vec4 fragColor;
void main() {
  float l = textureQueryLod(lodTexture, vUv).x / 8.0;
  fragColor = vec4(l, l, l, 1.0);
})";

}  // namespace

unsigned uploadVolume(Context& gl, const Texture3D& t) {
  auto genTextures = reinterpret_cast<PFNGLGENTEXTURESPROC>(gl.proc("glGenTextures"));
  auto bindTexture = reinterpret_cast<PFNGLBINDTEXTUREPROC>(gl.proc("glBindTexture"));
  auto texImage3D = reinterpret_cast<PFNGLTEXIMAGE3DPROC>(gl.proc("glTexImage3D"));
  auto texParameteri = reinterpret_cast<PFNGLTEXPARAMETERIPROC>(gl.proc("glTexParameteri"));
  std::vector<glm::vec4> texels;
  texels.reserve(size_t(t.width()) * size_t(t.height()) * size_t(t.depth()));
  for (int z = 0; z < t.depth(); ++z)
    for (int y = 0; y < t.height(); ++y)
      for (int x = 0; x < t.width(); ++x) texels.push_back(t.texel(0, x, y, z));
  GLuint name = 0;
  genTextures(1, &name);
  bindTexture(GL_TEXTURE_3D, name);
  texImage3D(GL_TEXTURE_3D, 0, GL_RGBA32F, t.width(), t.height(), t.depth(), 0, GL_RGBA, GL_FLOAT,
             texels.data());
  texParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  texParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  texParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  texParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_T, GL_REPEAT);
  texParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
  texParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAX_LEVEL, 0);
  bindTexture(GL_TEXTURE_3D, 0);
  return name;
}
void bindVolume(Context& gl, unsigned unit, unsigned name) {
  auto activeTexture = reinterpret_cast<PFNGLACTIVETEXTUREPROC>(gl.proc("glActiveTexture"));
  auto bindTexture = reinterpret_cast<PFNGLBINDTEXTUREPROC>(gl.proc("glBindTexture"));
  activeTexture(GL_TEXTURE0 + unit);
  bindTexture(GL_TEXTURE_3D, name);
  activeTexture(GL_TEXTURE0);
}

namespace {

GLenum glFilter(Filter f, MipmapMode m) {
  if (m == MipmapMode::none) return f == Filter::nearest ? GL_NEAREST : GL_LINEAR;
  if (m == MipmapMode::nearest)
    return f == Filter::nearest ? GL_NEAREST_MIPMAP_NEAREST : GL_LINEAR_MIPMAP_NEAREST;
  return f == Filter::nearest ? GL_NEAREST_MIPMAP_LINEAR : GL_LINEAR_MIPMAP_LINEAR;
}
GLenum glWrap(AddressMode a) {
  switch (a) {
    case AddressMode::clampToEdge:
      return GL_CLAMP_TO_EDGE;
    case AddressMode::mirroredRepeat:
      return GL_MIRRORED_REPEAT;
    case AddressMode::clampToBorder:
      return GL_CLAMP_TO_BORDER;
    case AddressMode::mirrorClampToEdge:
      return GL_MIRROR_CLAMP_TO_EDGE;
    default:
      return GL_REPEAT;
  }
}

/// Sampler state as a cache key: the fields glTF samplers set.
int samplerKey(const Sampler& s) {
  return int(s.magFilter) | int(s.minFilter) << 2 | int(s.mipmapMode) << 4 |
         int(s.addressModeU) << 6 | int(s.addressModeV) << 9;
}

SamplerDesc samplerDesc(const Sampler& s) {
  SamplerDesc d;
  d.magFilter = s.magFilter == Filter::nearest ? GL_NEAREST : GL_LINEAR;
  d.minFilter = glFilter(s.minFilter, s.mipmapMode);
  d.wrapS = glWrap(s.addressModeU);
  d.wrapT = glWrap(s.addressModeV);
  // LOD bias and range stay GL's defaults: glTF samplers have none, and the views compared so far
  // (basecolor) leave them so.
  return d;
}

GLenum glCompare(CompareOp op) {
  switch (op) {
    case CompareOp::never:
      return GL_NEVER;
    case CompareOp::less:
      return GL_LESS;
    case CompareOp::equal:
      return GL_EQUAL;
    case CompareOp::lessOrEqual:
      return GL_LEQUAL;
    case CompareOp::greater:
      return GL_GREATER;
    case CompareOp::notEqual:
      return GL_NOTEQUAL;
    case CompareOp::greaterOrEqual:
      return GL_GEQUAL;
    default:
      return GL_ALWAYS;
  }
}

GLenum glBlendFactor(BlendFactor f) {
  switch (f) {
    case BlendFactor::zero:
      return GL_ZERO;
    case BlendFactor::one:
      return GL_ONE;
    case BlendFactor::srcAlpha:
      return GL_SRC_ALPHA;
    case BlendFactor::oneMinusSrcAlpha:
      return GL_ONE_MINUS_SRC_ALPHA;
    default:
      throw std::invalid_argument("SceneGL: a blend factor the lit scenes do not use");
  }
}

/// The GL state of a tessera PipelineState (the parts scene draws set).
DrawState drawState(const PipelineState& st) {
  DrawState d;
  d.depthTest = st.depth.testEnable;
  d.depthWrite = st.depth.writeEnable;
  d.depthFunc = glCompare(st.depth.compareOp);
  d.cull = st.raster.cullMode != CullMode::none;
  d.cullFace = st.raster.cullMode == CullMode::front ? GL_FRONT : GL_BACK;
  d.frontFace = st.raster.frontFace == FrontFace::clockwise ? GL_CW : GL_CCW;
  d.blend = st.blend.enable;
  if (d.blend) {
    d.srcRGB = glBlendFactor(st.blend.srcColorFactor);
    d.dstRGB = glBlendFactor(st.blend.dstColorFactor);
    d.srcAlpha = glBlendFactor(st.blend.srcAlphaFactor);
    d.dstAlpha = glBlendFactor(st.blend.dstAlphaFactor);
  }
  return d;
}

}  // namespace

/// The shaded view: the technique's GLSL twin (technique.h's GlslSource protocol) on the surfaces
/// that tessera's own SceneRenderer prepared, so both draw the same vertices and texels.
struct SceneGL::Shaded {
  std::unique_ptr<scene::SceneRenderer> renderer;
  unsigned program = 0, background = 0, backgroundMesh = 0;
  struct Draw {
    const techniques::Surface* surface;
    unsigned mesh;
    unsigned textures[5] = {};  // base, normal, emissive, metallicRoughness, occlusion
    DrawState state;
    techniques::GlslBindings bindings;  // the technique's own textures and uniforms
    std::vector<unsigned> extra;        // bindings.textures, uploaded (3D ones by raw GL)
  };
  std::vector<unsigned> volumes;  // 3D textures (raw GL names), deleted with the scene
  std::map<const Texture3D*, unsigned> volumeOf;  // each uploaded once
  std::map<const TextureCube*, unsigned> cubeOf;  // the technique's cubes, each uploaded once
  std::vector<Draw> draws;
  size_t opaqueDraws = 0;
  std::map<std::pair<const Texture2D*, int>, unsigned> textures;
  unsigned radiance = 0, irradiance = 0;
  // Each parameter as a uniform of its name (technique.h's GlslSource protocol).
  struct Uniform {
    std::string name;
    techniques::ParameterType type;
    glm::vec3 value;
  };
  std::vector<Uniform> parameters;
  techniques::BackgroundVS backgroundDirs{};
  const scene::Environment* env = nullptr;
  glm::vec4 clear{0.0f};
  glm::vec3 eye{0.0f}, towardsViewer{0.0f};
  bool orthographic = false;
};

struct SceneGL::Impl {
  Context& gl;
  scene::RenderSettings settings;
  unsigned program = 0, framebuffer = 0;
  struct Draw {
    unsigned mesh;
    glm::mat4 mvp;
    glm::mat3 uvTransform;
    glm::vec4 factor;
    unsigned texture = 0;
    DrawState state;
  };
  std::vector<Draw> draws;
  std::vector<unsigned> meshes, textures;
  uint64_t triangles = 0;
  unsigned uploadTexture(const Texture2D& t, const Sampler& s,
                         std::map<std::pair<const Texture2D*, int>, unsigned>& cache);
  unsigned uploadCube(const TextureCube& c);
};

struct SceneGL::Prepared {
  std::unique_ptr<scene::SceneRenderer> renderer;
  struct Draw {
    const techniques::Surface* surface;
    unsigned mesh;
    unsigned texture;
    DrawState state;
  };
  std::vector<Draw> draws;
  std::map<std::pair<const Texture2D*, int>, unsigned> textures;
};

SceneGL::SceneGL(Context& gl, const scene::Scene& sc, const scene::RenderSettings& settingsIn)
    : impl_(new Impl{gl, settingsIn, 0, 0, {}, {}, {}, 0}) {
  Impl& m = *impl_;
  m.settings.convention = Convention::gl;
  if (m.settings.view == scene::View::shaded) {
    initShaded(gl, sc);
    return;
  }
  if (m.settings.view == scene::View::normal || m.settings.view == scene::View::lod) {
    initPrepared(gl, sc);
    return;
  }
  const char* fs = nullptr;
  switch (m.settings.view) {
    case scene::View::basecolor:
      fs = kBaseColorFS;
      break;
    case scene::View::uv:
      fs = kUvFS;
      break;
    case scene::View::primitive:
      fs = kPrimitiveFS;
      break;
    case scene::View::depth:
      fs = kDepthFS;
      break;
    default:
      throw std::invalid_argument(std::string("SceneGL: no GL counterpart for view ") +
                                  scene::viewName(m.settings.view));
  }
  m.program = gl.program(kVS, fs);
  const bool srgbTarget = m.settings.view == scene::View::basecolor && !m.settings.linear;
  m.framebuffer = gl.framebuffer(m.settings.width, m.settings.height,
                                 srgbTarget ? ColorFormat::srgb8Alpha8 : ColorFormat::rgba8, true);
  const float aspect = float(m.settings.width) / float(m.settings.height);
  scene::ResolvedCamera cam = scene::resolveCamera(sc, m.settings.camera, aspect, Convention::gl);
  const glm::mat4 viewProj = cam.projection * cam.view;

  std::map<std::pair<int, int>, unsigned> textureCache;  // (image, sampler hash) -> texture
  static const scene::Material defaultMaterial;
  for (const scene::DrawItem& item : sc.draws) {
    const scene::Primitive& p = sc.meshes[size_t(item.mesh)].primitives[size_t(item.primitive)];
    const scene::Material& mat =
        p.material >= 0 ? sc.materials[size_t(p.material)] : defaultMaterial;
    // Interleaved position, uv (of the base colour texture's set, or set 0 for the uv view),
    // colour.
    const int set =
        m.settings.view == scene::View::uv ? 0 : scene::textureCoordSet(mat.baseColorTexture);
    std::vector<float> v;
    v.reserve(p.positions.size() * 9);
    for (size_t i = 0; i < p.positions.size(); ++i) {
      glm::vec2 uv = i < p.texcoords[set].size() ? p.texcoords[set][i] : glm::vec2(0.0f);
      glm::vec4 c = i < p.colors.size() ? p.colors[i] : glm::vec4(1.0f);
      v.insert(v.end(), {p.positions[i].x, p.positions[i].y, p.positions[i].z, uv.x, uv.y, c.x, c.y,
                         c.z, c.w});
    }
    MeshDesc md;
    md.vertices = v.data();
    md.vertexBytes = v.size() * sizeof(float);
    md.strideBytes = 9 * sizeof(float);
    md.attributes =
        std::vector<Attribute>{{0, 3, 0}, {1, 2, 3 * sizeof(float)}, {2, 4, 5 * sizeof(float)}};
    md.indices = p.indices.data();
    md.indexCount = p.indices.size();
    Impl::Draw d;
    d.mesh = gl.mesh(md);
    m.meshes.push_back(d.mesh);
    d.mvp = viewProj * item.world;
    d.uvTransform = m.settings.view == scene::View::uv
                        ? glm::mat3(1.0f)
                        : scene::textureTransformMatrix(mat.baseColorTexture);
    d.factor = mat.baseColorFactor;
    const scene::TextureRef& ref = mat.baseColorTexture;
    if (m.settings.view == scene::View::basecolor && ref.valid() &&
        size_t(ref.image) < sc.images.size() && !sc.images[size_t(ref.image)].data.empty()) {
      Sampler s = scene::toSampler(ref.sampler);
      const int key2 = samplerKey(s);
      auto it = textureCache.find({ref.image, key2});
      if (it == textureCache.end()) {
        const bool srgb = !m.settings.linear;
        Texture2D t = scene::toTexture(sc.images[size_t(ref.image)], srgb);
        if (!isByteFormat(t.format()))
          throw std::invalid_argument("SceneGL: only 8-bit base colour textures are supported");
        std::vector<TextureLevel> levels;
        for (int l = 0; l < t.levels(); ++l)
          levels.push_back({t.width(l), t.height(l), t.bytes() + t.level(l).offset});
        unsigned tex = gl.texture2D(levels, srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8, samplerDesc(s));
        m.textures.push_back(tex);
        it = textureCache.emplace(std::make_pair(ref.image, key2), tex).first;
      }
      d.texture = it->second;
    }
    CullMode cull = m.settings.cull.value_or(mat.doubleSided ? CullMode::none : CullMode::back);
    d.state.depthTest = true;
    d.state.depthFunc = GL_LESS;
    d.state.cull = cull != CullMode::none;
    d.state.cullFace = cull == CullMode::front ? GL_FRONT : GL_BACK;
    d.state.frontFace = item.mirrored ? GL_CW : GL_CCW;
    m.draws.push_back(d);
    m.triangles += p.indices.size() / 3;
  }
}

unsigned SceneGL::Impl::uploadTexture(const Texture2D& t, const Sampler& s,
                                      std::map<std::pair<const Texture2D*, int>, unsigned>& cache) {
  const int key = samplerKey(s);
  auto it = cache.find({&t, key});
  if (it != cache.end()) return it->second;
  std::vector<TextureLevel> levels;
  const bool bytes = isByteFormat(t.format());
  for (int l = 0; l < t.levels(); ++l)
    levels.push_back({t.width(l), t.height(l),
                      bytes ? static_cast<const void*>(t.bytes() + t.level(l).offset)
                            : static_cast<const void*>(t.floats() + t.level(l).offset)});
  const GLenum format = !bytes ? GL_RGBA32F : (t.srgb() ? GL_SRGB8_ALPHA8 : GL_RGBA8);
  const unsigned tex = gl.texture2D(levels, format, samplerDesc(s));
  textures.push_back(tex);
  return cache.emplace(std::make_pair(&t, key), tex).first->second;
}

unsigned SceneGL::Impl::uploadCube(const TextureCube& c) {
  if (isByteFormat(c.format()))
    throw std::invalid_argument("SceneGL: the environment cubes are float textures");
  std::vector<std::vector<TextureLevel>> faces(6);
  for (int f = 0; f < 6; ++f)
    for (int l = 0; l < c.levels(); ++l)
      faces[size_t(f)].push_back(
          {c.size(l), c.size(l), c.face(f).floats() + c.face(f).level(l).offset});
  SamplerDesc d;  // trilinear, seamless: CubeSampler's defaults
  const unsigned tex = gl.textureCube(faces, GL_RGBA32F, d);
  textures.push_back(tex);
  return tex;
}

void SceneGL::initShaded(Context& gl, const scene::Scene& sc) {
  Impl& m = *impl_;
  const techniques::Technique* tech = techniques::findTechnique(m.settings.technique);
  if (!tech || tech->glsl.empty())
    throw std::invalid_argument("SceneGL: technique '" + m.settings.technique +
                                "' has no GLSL counterpart");
  shaded_ = std::make_unique<Shaded>();
  Shaded& L = *shaded_;
  L.renderer = std::make_unique<scene::SceneRenderer>(sc, m.settings);
  L.clear = L.renderer->clearColor();
  const techniques::Technique& t = *tech;
  m.program = gl.program(std::string(t.glsl.vertex), std::string(t.glsl.fragment));
  m.framebuffer = gl.framebuffer(m.settings.width, m.settings.height, ColorFormat::rgba32f, true);
  const scene::ResolvedCamera& cam = L.renderer->camera();
  L.env = m.settings.environment.get();
  const techniques::ParameterValues values =
      techniques::parseParameters(t, m.settings.params, L.env != nullptr);
  techniques::FrameInputs viewOnly;
  viewOnly.view = cam.view;
  for (const techniques::Parameter& p : t.parameters) {
    Shaded::Uniform u{p.name, p.type, glm::vec3(0.0f)};
    if (p.use == techniques::ParameterUse::withoutEnvironment && L.env) continue;
    if (p.use == techniques::ParameterUse::withEnvironment && !L.env) continue;
    if (p.type == techniques::ParameterType::image || p.type == techniques::ParameterType::file)
      continue;  // bound as textures, not here
    if (p.type == techniques::ParameterType::direction)
      u.value = techniques::worldDirection(viewOnly, values.vec3(p.name));
    else
      u.value = glm::vec3(values.number(p.name));
    L.parameters.push_back(u);
  }
  L.eye = cam.eye;
  L.orthographic = cam.orthographic;
  L.towardsViewer = techniques::worldDirection(viewOnly, glm::vec3(0.0f, 0.0f, 1.0f));
  if (L.env) {
    L.radiance = m.uploadCube(L.env->radiance);
    L.irradiance = m.uploadCube(L.env->irradiance);
    const techniques::GlslSource bg = techniques::backgroundGlsl();
    L.background = gl.program(std::string(bg.vertex), std::string(bg.fragment));
    techniques::FrameInputs frame;
    frame.view = cam.view;
    frame.projection = cam.projection;
    frame.orthographic = cam.orthographic;
    frame.convention = Convention::gl;
    L.backgroundDirs = techniques::backgroundFor(frame);
    const float dummy[3] = {0, 0, 0};
    MeshDesc md;
    md.vertices = dummy;
    md.vertexBytes = sizeof dummy;
    md.strideBytes = sizeof(float);
    md.attributes = std::vector<Attribute>{{0, 1, 0}};
    md.vertexCount = 3;
    L.backgroundMesh = gl.mesh(md);
    m.meshes.push_back(L.backgroundMesh);
  }
  for (const scene::SceneRenderer::PreparedDraw& pd : L.renderer->preparedDraws()) {
    const techniques::Surface& s = *pd.surface;
    const techniques::VertexInputs& v = s.vertices;
    techniques::GlslBindings bindings = L.renderer->glslBindings(pd);
    const techniques::SurfaceDerivatives* dp = bindings.derivatives.get();
    const size_t stride = dp ? 24 : 18;
    // position, normal, tangent, texcoord0, texcoord1, color, with glTF's defaults, and the
    // tangent vectors dp/du, dp/dv where the technique reads them.
    std::vector<float> data;
    data.reserve(v.positions.size() * stride);
    for (uint32_t i = 0; i < v.positions.size(); ++i) {
      const glm::vec3 p = v.positions[i];
      const glm::vec3 n = i < v.normals.size() ? v.normals[i] : glm::vec3(0.0f);
      const glm::vec4 tg =
          i < v.tangents.size() && i < v.normals.size() ? v.tangents[i] : glm::vec4(0.0f);
      const glm::vec2 t0 = techniques::texcoordOf(v, 0, i), t1 = techniques::texcoordOf(v, 1, i);
      const glm::vec4 c = techniques::colorOf(v, i);
      data.insert(data.end(), {p.x, p.y, p.z, n.x, n.y, n.z, tg.x, tg.y, tg.z, tg.w, t0.x, t0.y,
                               t1.x, t1.y, c.x, c.y, c.z, c.w});
      if (dp) {
        const glm::vec3 du = i < dp->dpdu.size() ? dp->dpdu[i] : glm::vec3(0.0f);
        const glm::vec3 dv = i < dp->dpdv.size() ? dp->dpdv[i] : glm::vec3(0.0f);
        data.insert(data.end(), {du.x, du.y, du.z, dv.x, dv.y, dv.z});
      }
    }
    MeshDesc md;
    md.vertices = data.data();
    md.vertexBytes = data.size() * sizeof(float);
    md.strideBytes = stride * sizeof(float);
    md.attributes = std::vector<Attribute>{{0, 3, 0},
                                           {1, 3, 3 * sizeof(float)},
                                           {2, 4, 6 * sizeof(float)},
                                           {3, 2, 10 * sizeof(float)},
                                           {4, 2, 12 * sizeof(float)},
                                           {5, 4, 14 * sizeof(float)}};
    if (dp) {
      md.attributes.push_back({6, 3, 18 * sizeof(float)});
      md.attributes.push_back({7, 3, 21 * sizeof(float)});
    }
    md.indices = pd.indices.data();
    md.indexCount = pd.indices.size();
    Shaded::Draw d;
    d.surface = &s;
    d.mesh = gl.mesh(md);
    m.meshes.push_back(d.mesh);
    const techniques::Material& mt = s.material;
    const techniques::MaterialTexture* bound[5] = {&mt.baseColor, &mt.normal, &mt.emissive,
                                                   &mt.metallicRoughness, &mt.occlusion};
    for (int k = 0; k < 5; ++k)
      if (*bound[k])
        d.textures[k] = m.uploadTexture(*bound[k]->map.image, bound[k]->map.sampler, L.textures);
    d.state = drawState(*pd.state);
    for (const techniques::GlslBindings::Texture& t : bindings.textures) {
      if (t.textureCube) {
        auto [it, made] = L.cubeOf.try_emplace(t.textureCube, 0u);
        if (made) it->second = m.uploadCube(*t.textureCube);
        d.extra.push_back(it->second);
        continue;
      }
      if (t.texture3D) {
        auto [it, made] = L.volumeOf.try_emplace(t.texture3D, 0u);
        if (made) {
          it->second = uploadVolume(gl, *t.texture3D);
          L.volumes.push_back(it->second);
        }
        d.extra.push_back(it->second);
        continue;
      }
      Sampler smp;
      if (t.nearest) {
        smp.magFilter = smp.minFilter = Filter::nearest;
        smp.mipmapMode = MipmapMode::none;
      }
      if (t.clampToEdge) smp.addressModeU = smp.addressModeV = AddressMode::clampToEdge;
      if (t.sampler) smp = *t.sampler;
      d.extra.push_back(m.uploadTexture(*t.texture2D, smp, L.textures));
    }
    d.bindings = std::move(bindings);
    if (mt.alphaMode != techniques::AlphaMode::blend) L.opaqueDraws = L.draws.size() + 1;
    L.draws.push_back(d);
    m.triangles += pd.indices.size() / 3;
  }
}

void SceneGL::initPrepared(Context& gl, const scene::Scene& sc) {
  Impl& m = *impl_;
  prepared_ = std::make_unique<Prepared>();
  Prepared& P = *prepared_;
  P.renderer = std::make_unique<scene::SceneRenderer>(sc, m.settings);
  const bool lod = m.settings.view == scene::View::lod;
  m.program = gl.program(kPreparedVS, lod ? kLodFS : kNormalFS);
  m.framebuffer = gl.framebuffer(m.settings.width, m.settings.height, ColorFormat::rgba8, true);
  for (const scene::SceneRenderer::PreparedDraw& pd : P.renderer->preparedDraws()) {
    const techniques::Surface& s = *pd.surface;
    const techniques::VertexInputs& v = s.vertices;
    std::vector<float> data;
    data.reserve(v.positions.size() * 8);
    for (uint32_t i = 0; i < v.positions.size(); ++i) {
      const glm::vec3 p = v.positions[i];
      const glm::vec3 n = i < v.normals.size() ? v.normals[i] : glm::vec3(0.0f);
      const glm::vec2 uv = techniques::texcoordOf(v, s.material.baseColor, i);
      data.insert(data.end(), {p.x, p.y, p.z, n.x, n.y, n.z, uv.x, uv.y});
    }
    MeshDesc md;
    md.vertices = data.data();
    md.vertexBytes = data.size() * sizeof(float);
    md.strideBytes = 8 * sizeof(float);
    md.attributes =
        std::vector<Attribute>{{0, 3, 0}, {1, 3, 3 * sizeof(float)}, {2, 2, 6 * sizeof(float)}};
    md.indices = pd.indices.data();
    md.indexCount = pd.indices.size();
    Prepared::Draw d{&s, gl.mesh(md), 0, drawState(*pd.state)};
    m.meshes.push_back(d.mesh);
    if (lod) {
      const sampler2D& base = s.material.baseColor.map;
      d.texture = base ? m.uploadTexture(*base.image, base.sampler, P.textures)
                       : m.uploadTexture(P.renderer->lodFallback(), Sampler{}, P.textures);
    }
    P.draws.push_back(d);
    m.triangles += pd.indices.size() / 3;
  }
}

void SceneGL::renderPrepared() {
  Impl& m = *impl_;
  const float black[4] = {0.0f, 0.0f, 0.0f, 1.0f};
  m.gl.clear(m.framebuffer, black, 1.0f);
  for (const Prepared::Draw& d : prepared_->draws) {
    m.gl.setUniformMat4(m.program, "mvp", &d.surface->mvp[0][0]);
    if (m.gl.hasUniform(m.program, "normalMatrix"))
      m.gl.setUniformMat3(m.program, "normalMatrix", &d.surface->normalMatrix[0][0]);
    if (d.texture) {
      m.gl.bindTexture(0, d.texture);
      m.gl.setUniform(m.program, "lodTexture", 0);
    }
    m.gl.draw(m.framebuffer, m.program, d.mesh, d.state);
  }
}

void SceneGL::renderShaded() {
  Impl& m = *impl_;
  Shaded& L = *shaded_;
  Context& gl = m.gl;
  const unsigned p = m.program;
  gl.clear(m.framebuffer, &L.clear[0], 1.0f);
  auto set3 = [&](const char* name, const glm::vec3& v) {
    if (gl.hasUniform(p, name)) gl.setUniformVec3(p, name, &v[0]);
  };
  auto set1 = [&](const char* name, float v) {
    if (gl.hasUniform(p, name)) gl.setUniform(p, name, v);
  };
  auto seti = [&](const char* name, int v) {
    if (gl.hasUniform(p, name)) gl.setUniform(p, name, v);
  };
  auto setMat3 = [&](const char* name, const glm::mat3& m) {
    if (gl.hasUniform(p, name)) gl.setUniformMat3(p, name, &m[0][0]);
  };
  auto setMat4 = [&](const char* name, const glm::mat4& m) {
    if (gl.hasUniform(p, name)) gl.setUniformMat4(p, name, &m[0][0]);
  };
  for (const Shaded::Uniform& u : L.parameters) {
    switch (u.type) {
      case techniques::ParameterType::direction:
        set3(u.name.c_str(), u.value);
        break;
      case techniques::ParameterType::number:
        set1(u.name.c_str(), u.value.x);
        break;
      case techniques::ParameterType::image:
      case techniques::ParameterType::file:
        break;
      default:  // integer, boolean
        seti(u.name.c_str(), int(u.value.x));
        break;
    }
  }
  seti("imageBased", L.env ? 1 : 0);
  // The viewer, for every technique that reads it (lit only with an environment).
  set3("eye", L.eye);
  seti("orthographic", L.orthographic ? 1 : 0);
  set3("towardsViewer", L.towardsViewer);
  if (L.env) set1("maxLevel", float(L.env->radiance.levels() - 1));
  static const char* samplers[5] = {"baseColorTexture", "normalTexture", "emissiveTexture",
                                    "metallicRoughnessTexture", "occlusionTexture"};
  static const char* has[5] = {"hasBaseColorTexture", "hasNormalTexture", "hasEmissiveTexture",
                               "hasMetallicRoughnessTexture", "hasOcclusionTexture"};
  static const char* coords[5] = {"baseColorCoords", "normalCoords", "emissiveCoords",
                                  "metallicRoughnessCoords", "occlusionCoords"};
  auto drawBackground = [&] {
    const unsigned b = L.background;
    gl.setUniformVec3(b, "dirs[0]", &L.backgroundDirs.dirs[0][0]);
    gl.setUniformVec3(b, "dirs[1]", &L.backgroundDirs.dirs[1][0]);
    gl.setUniformVec3(b, "dirs[2]", &L.backgroundDirs.dirs[2][0]);
    gl.bindTexture(5, L.radiance, true);
    gl.setUniform(b, "environment", 5);
    DrawState st;
    st.depthTest = true;
    st.depthWrite = false;
    st.depthFunc = GL_LEQUAL;
    gl.draw(m.framebuffer, b, L.backgroundMesh, st);
  };
  for (size_t k = 0; k < L.draws.size(); ++k) {
    if (L.env && k == L.opaqueDraws) drawBackground();
    const Shaded::Draw& d = L.draws[k];
    const techniques::Surface& s = *d.surface;
    const techniques::Material& mt = s.material;
    gl.setUniformMat4(p, "mvp", &s.mvp[0][0]);
    setMat4("world", s.world);
    setMat3("model", s.model);
    setMat3("normalMatrix", s.normalMatrix);
    const techniques::MaterialTexture* bound[5] = {&mt.baseColor, &mt.normal, &mt.emissive,
                                                   &mt.metallicRoughness, &mt.occlusion};
    for (int t = 0; t < 5; ++t) {
      seti(has[t], d.textures[t] ? 1 : 0);
      gl.bindTexture(unsigned(t), d.textures[t]);
      seti(samplers[t], t);
      const std::string c = coords[t];
      setMat3((c + ".transform").c_str(), bound[t]->uvTransform);
      seti((c + ".set").c_str(), bound[t]->set);
    }
    if (gl.hasUniform(p, "baseColorFactor"))
      gl.setUniform(p, "baseColorFactor", &mt.baseColorFactor[0]);
    set1("normalScale", mt.normalScale);
    set3("emissiveFactor", mt.emissiveFactor);
    set1("metallicFactor", mt.metallic);
    set1("roughnessFactor", mt.roughness);
    set1("occlusionStrength", mt.occlusionStrength);
    seti("occlusionInMetallicRoughness", mt.occlusionInMetallicRoughness ? 1 : 0);
    seti("alphaMode", int(mt.alphaMode));
    set1("alphaCutoff", mt.alphaCutoff);
    // The cube samplers get units of their own even when unused: two sampler types on one unit
    // make the draw invalid.
    seti("radiance", 5);
    seti("irradiance", 6);
    if (L.env) {
      gl.bindTexture(5, L.radiance, true);
      gl.bindTexture(6, L.irradiance, true);
    }
    // The technique's own textures from unit 7 on, then its uniforms.
    for (size_t k = 0; k < d.extra.size(); ++k) {
      const techniques::GlslBindings::Texture& t = d.bindings.textures[k];
      const unsigned unit = unsigned(7 + k);
      if (t.texture3D) {
        bindVolume(gl, unit, d.extra[k]);
      } else if (t.textureCube) {
        gl.bindTexture(unit, d.extra[k], true);
      } else {
        gl.bindTexture(unit, d.extra[k]);
      }
      seti(t.uniform.c_str(), int(unit));
    }
    for (const auto& [name, v] : d.bindings.uniforms) {
      if (!gl.hasUniform(p, name.c_str())) continue;
      if (v.size() == 3)
        gl.setUniformVec3(p, name.c_str(), v.data());
      else if (v.size() == 2)
        gl.setUniformVec2(p, name.c_str(), v.data());
      else
        gl.setUniform(p, name.c_str(), v[0]);
    }
    for (const auto& [name, v] : d.bindings.intUniforms) seti(name.c_str(), v);
    gl.draw(m.framebuffer, p, d.mesh, d.state);
  }
  if (L.env && L.opaqueDraws == L.draws.size()) drawBackground();
}

SceneGL::~SceneGL() {
  Impl& m = *impl_;
  if (shaded_ && !shaded_->volumes.empty()) {
    auto deleteTextures = reinterpret_cast<PFNGLDELETETEXTURESPROC>(m.gl.proc("glDeleteTextures"));
    deleteTextures(GLsizei(shaded_->volumes.size()), shaded_->volumes.data());
  }
  if (shaded_ && shaded_->background) m.gl.releaseProgram(shaded_->background);
  for (unsigned mesh : m.meshes) m.gl.releaseMesh(mesh);
  for (unsigned t : m.textures) m.gl.releaseTexture(t);
  if (m.program) m.gl.releaseProgram(m.program);
  if (m.framebuffer) m.gl.releaseFramebuffer(m.framebuffer);
}

void SceneGL::render() {
  if (shaded_) return renderShaded();
  if (prepared_) return renderPrepared();
  Impl& m = *impl_;
  const float black[4] = {0.0f, 0.0f, 0.0f,
                          m.settings.view == scene::View::primitive ? 0.0f : 1.0f};
  m.gl.clear(m.framebuffer, black, 1.0f);
  for (const Impl::Draw& d : m.draws) {
    m.gl.setUniformMat4(m.program, "mvp", &d.mvp[0][0]);
    if (m.gl.hasUniform(m.program, "uvTransform"))
      m.gl.setUniformMat3(m.program, "uvTransform", &d.uvTransform[0][0]);
    if (m.settings.view == scene::View::basecolor) {
      m.gl.setUniform(m.program, "baseColorFactor", &d.factor[0]);
      m.gl.setUniform(m.program, "hasTexture", d.texture ? 1 : 0);
      if (d.texture) {
        m.gl.bindTexture(0, d.texture);
        m.gl.setUniform(m.program, "baseColorTexture", 0);
      }
    }
    m.gl.draw(m.framebuffer, m.program, d.mesh, d.state);
  }
}

std::vector<uint8_t> SceneGL::read() {
  if (shaded_) throw std::invalid_argument("SceneGL: the shaded view is float: use readFloat()");
  return impl_->gl.readRGBA8(impl_->framebuffer);
}
std::vector<float> SceneGL::readFloat() {
  if (!shaded_) throw std::invalid_argument("SceneGL: readFloat() is for the shaded view");
  return impl_->gl.readRGBA32F(impl_->framebuffer);
}
uint64_t SceneGL::triangleCount() const { return impl_->triangles; }

}  // namespace tessera::glref
