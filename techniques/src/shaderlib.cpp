#include "tessera/techniques/shaderlib.h"

#include "tessera/raster/pipeline.h"
#include "tessera/techniques/technique.h"

namespace tessera::techniques {

namespace glsl {
extern const char background_vert[];
extern const char background_frag[];
}  // namespace glsl

GlslSource backgroundGlsl() { return {glsl::background_vert, glsl::background_frag}; }

BackgroundVS backgroundFor(const FrameInputs& frame) {
  // The view matrix is a rotation and a translation: its transpose takes view directions to world
  // space.
  const glm::mat3 toWorld = glm::transpose(glm::mat3(frame.view));
  const glm::mat4 inverseProjection = glm::inverse(frame.projection);
  const float nearZ = frame.convention == Convention::vulkan ? 0.0f : -1.0f;
  static const glm::vec2 corner[3] = {{-1.0f, -1.0f}, {3.0f, -1.0f}, {-1.0f, 3.0f}};
  BackgroundVS vs;
  for (int i = 0; i < 3; ++i) {
    glm::vec3 dir(0.0f, 0.0f, -1.0f);
    if (!frame.orthographic) {
      const glm::vec4 p = inverseProjection * glm::vec4(corner[i], nearZ, 1.0f);
      dir = glm::vec3(p) / p.w;
    }
    vs.dirs[i] = toWorld * dir;
  }
  return vs;
}

DrawStats drawEnvironmentBackground(const Framebuffer& fb, const FrameInputs& frame,
                                    const samplerCube& environment, PixelTrace* trace) {
  DrawCall call;
  call.state.convention = frame.convention;
  call.state.raster.cullMode = CullMode::none;
  call.state.depth = {true, false, CompareOp::lessOrEqual};
  call.vertexCount = 3;
  return drawTraceable(call, fb, backgroundFor(frame), BackgroundFS{environment}, trace);
}

}  // namespace tessera::techniques
