#include "tessera/glref/scene_gl.h"

#include <map>
#include <stdexcept>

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

}  // namespace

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
};

SceneGL::SceneGL(Context& gl, const scene::Scene& sc, const scene::RenderSettings& settingsIn)
    : impl_(new Impl{gl, settingsIn, 0, 0, {}, {}, {}, 0}) {
  Impl& m = *impl_;
  m.settings.convention = Convention::gl;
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
    md.attributes = {{0, 3, 0}, {1, 2, 3 * sizeof(float)}, {2, 4, 5 * sizeof(float)}};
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
      int key2 = int(s.magFilter) | int(s.minFilter) << 2 | int(s.mipmapMode) << 4 |
                 int(s.addressModeU) << 6 | int(s.addressModeV) << 9;
      auto it = textureCache.find({ref.image, key2});
      if (it == textureCache.end()) {
        const bool srgb = !m.settings.linear;
        Texture2D t = scene::toTexture(sc.images[size_t(ref.image)], srgb);
        if (!isByteFormat(t.format()))
          throw std::invalid_argument("SceneGL: only 8-bit base colour textures are supported");
        std::vector<TextureLevel> levels;
        for (int l = 0; l < t.levels(); ++l)
          levels.push_back({t.width(l), t.height(l), t.bytes() + t.level(l).offset});
        SamplerDesc sd;
        sd.magFilter = s.magFilter == Filter::nearest ? GL_NEAREST : GL_LINEAR;
        sd.minFilter = glFilter(s.minFilter, s.mipmapMode);
        sd.wrapS = glWrap(s.addressModeU);
        sd.wrapT = glWrap(s.addressModeV);
        unsigned tex = gl.texture2D(levels, srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8, sd);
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

SceneGL::~SceneGL() {
  Impl& m = *impl_;
  for (unsigned mesh : m.meshes) m.gl.releaseMesh(mesh);
  for (unsigned t : m.textures) m.gl.releaseTexture(t);
  if (m.program) m.gl.releaseProgram(m.program);
  if (m.framebuffer) m.gl.releaseFramebuffer(m.framebuffer);
}

void SceneGL::render() {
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

std::vector<uint8_t> SceneGL::read() { return impl_->gl.readRGBA8(impl_->framebuffer); }
uint64_t SceneGL::triangleCount() const { return impl_->triangles; }

}  // namespace tessera::glref
