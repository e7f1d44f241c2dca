// Tests of the computed vertex attributes (tessera/scenes/tangents.h): flat normals and the
// MikkTSpace tangent generator.
//
// - Hand-set quads whose tangent frame is known from the definition (tangent = dP/du, the
//   bitangent cross(n, t) * w pointing up the texture image, i.e. towards decreasing v in glTF).
// - The real models that supply TANGENTs (written by their exporters with MikkTSpace): the
//   generator's tangents against the supplied ones, as an angle distribution and the handedness.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "tessera/scenes/scene.h"
#include "tessera/scenes/tangents.h"

using namespace tessera::scene;

namespace {

const std::string kModels = std::string(TESSERA_SOURCE_DIR) + "/scenes/assets/models";

double angleDegrees(glm::vec3 a, glm::vec3 b) {
  const double la = std::sqrt(double(glm::dot(a, a))), lb = std::sqrt(double(glm::dot(b, b)));
  if (la == 0.0 || lb == 0.0) return 180.0;
  double c = double(glm::dot(a, b)) / (la * lb);
  c = std::clamp(c, -1.0, 1.0);
  return std::acos(c) * 180.0 / M_PI;
}

/// A quad in the z = 0 plane (normal +z) spanning x, y in [x0, x0 + 1] x [0, 1], two triangles
/// counter-clockwise; uvs given for the corners (x0, 0), (x0 + 1, 0), (x0 + 1, 1), (x0, 1).
void addQuad(Primitive& p, float x0, glm::vec2 uv00, glm::vec2 uv10, glm::vec2 uv11,
             glm::vec2 uv01) {
  const uint32_t b = uint32_t(p.positions.size());
  p.positions.insert(p.positions.end(), {{x0, 0, 0}, {x0 + 1, 0, 0}, {x0 + 1, 1, 0}, {x0, 1, 0}});
  p.normals.insert(p.normals.end(), 4, glm::vec3(0, 0, 1));
  p.texcoords[0].insert(p.texcoords[0].end(), {uv00, uv10, uv11, uv01});
  p.indices.insert(p.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
}

struct Stats {
  std::vector<double> angles;  // per vertex: the largest angle over its corners
  size_t vertices = 0, handednessMismatch = 0;
  double percentile(double q) const {
    std::vector<double> s = angles;
    std::sort(s.begin(), s.end());
    if (s.empty()) return 0;
    return s[std::min(s.size() - 1, size_t(q * double(s.size() - 1) + 0.5))];
  }
  double within(double deg) const {
    size_t n = 0;
    for (double a : angles) n += a <= deg;
    return angles.empty() ? 1.0 : double(n) / double(angles.size());
  }
};

/// Generated corner tangents against the primitive's supplied TANGENTs, per vertex.
Stats compareWithSupplied(const Primitive& p, int uvSet) {
  const std::vector<glm::vec4> gen = mikkTSpaceCornerTangents(p, uvSet);
  std::vector<double> worst(p.positions.size(), -1.0);
  std::vector<char> mismatch(p.positions.size(), 0);
  for (size_t c = 0; c < p.indices.size(); ++c) {
    const uint32_t v = p.indices[c];
    worst[v] = std::max(worst[v], angleDegrees(glm::vec3(gen[c]), glm::vec3(p.tangents[v])));
    if (gen[c].w != p.tangents[v].w) mismatch[v] = 1;
  }
  Stats s;
  for (size_t v = 0; v < worst.size(); ++v) {
    if (worst[v] < 0) continue;  // not referenced
    ++s.vertices;
    s.angles.push_back(worst[v]);
    s.handednessMismatch += mismatch[v];
  }
  return s;
}

void report(const char* name, const Stats& s) {
  std::printf(
      "%s: %zu vertices; angle to the supplied tangent (degrees): median %.4g, p90 %.4g, p99 %.4g, "
      "p99.9 %.4g, max %.4g; within 0.1 deg %.2f%%, within 1 deg %.2f%%; handedness differs on "
      "%zu\n",
      name, s.vertices, s.percentile(0.5), s.percentile(0.9), s.percentile(0.99),
      s.percentile(0.999), s.percentile(1.0), 100.0 * s.within(0.1), 100.0 * s.within(1.0),
      s.handednessMismatch);
}

}  // namespace

TEST(tangentsQuad, AlignedUvGivesPlusXAndPlusW) {
  // The image's top (v = 0) at y = 1: u grows with x, "up the image" is +y.
  Primitive p;
  addQuad(p, 0, {0, 1}, {1, 1}, {1, 0}, {0, 0});
  const std::vector<glm::vec4> t = mikkTSpaceCornerTangents(p, 0);
  ASSERT_EQ(t.size(), 6u);
  for (const glm::vec4& c : t) {
    EXPECT_NEAR(c.x, 1.0f, 1e-6f);
    EXPECT_NEAR(c.y, 0.0f, 1e-6f);
    EXPECT_NEAR(c.z, 0.0f, 1e-6f);
    EXPECT_EQ(c.w, 1.0f) << "bitangent cross(n, t) * w must be +y, up the image";
  }
}

TEST(tangentsQuad, MirroredUGivesMinusXAndMinusW) {
  Primitive p;
  addQuad(p, 0, {1, 1}, {0, 1}, {0, 0}, {1, 0});
  for (const glm::vec4& c : mikkTSpaceCornerTangents(p, 0)) {
    EXPECT_NEAR(c.x, -1.0f, 1e-6f);
    EXPECT_EQ(c.w, -1.0f) << "cross(+z, -x) * -1 = +y: still up the image";
  }
}

TEST(tangentsQuad, RotatedUvFollowsDpDu) {
  // u grows with y, v grows with x: dP/du = +y; up the image (decreasing v) is -x.
  Primitive p;
  addQuad(p, 0, {0, 0}, {0, 1}, {1, 1}, {1, 0});
  for (const glm::vec4& c : mikkTSpaceCornerTangents(p, 0)) {
    EXPECT_NEAR(c.y, 1.0f, 1e-6f);
    const glm::vec3 b = glm::cross(glm::vec3(0, 0, 1), glm::vec3(c)) * c.w;
    EXPECT_NEAR(b.x, -1.0f, 1e-6f);
  }
}

TEST(tangentsQuad, VertexSplitWhereHandednessDiffers) {
  // Two quads sharing the edge x = 1; the right one mirrors u (u runs 0 -> 1 -> 0), as a mirrored
  // half of a symmetric model does. The shared vertices have one position, normal and uv, but
  // belong to two groups of opposite orientation: the generator must split them.
  Primitive p;
  p.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}};
  p.normals.assign(6, glm::vec3(0, 0, 1));
  p.texcoords[0] = {{0, 1}, {1, 1}, {0, 1}, {0, 0}, {1, 0}, {0, 0}};
  p.indices = {0, 1, 4, 0, 4, 3, 1, 2, 5, 1, 5, 4};
  const Primitive q = withGeneratedTangents(p, 0);
  EXPECT_EQ(q.positions.size(), 8u) << "vertices 1 and 4 are each split in two";
  ASSERT_EQ(q.indices.size(), p.indices.size());
  for (size_t c = 0; c < q.indices.size(); ++c) {
    const glm::vec4 t = q.tangents[q.indices[c]];
    const bool left = c < 6;
    EXPECT_NEAR(t.x, left ? 1.0f : -1.0f, 1e-6f) << "corner " << c;
    EXPECT_EQ(t.w, left ? 1.0f : -1.0f) << "corner " << c;
    EXPECT_EQ(q.positions[q.indices[c]], p.positions[p.indices[c]]);
    EXPECT_EQ(q.texcoords[0][q.indices[c]], p.texcoords[0][p.indices[c]]);
  }
}

TEST(tangentsQuad, SmoothAcrossASharedEdge) {
  // Two quads at a 90 degree fold with averaged normals along the fold: the fold's vertices get one
  // tangent, orthogonal to their normal, and no split.
  Primitive p;
  const glm::vec3 fold = glm::normalize(glm::vec3(0, 1, 1));
  p.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 1, -1}, {1, 1, -1}};
  p.normals = {{0, 0, 1}, {0, 0, 1}, fold, fold, {0, 1, 0}, {0, 1, 0}};
  p.texcoords[0] = {{0, 1}, {1, 1}, {0, 0.5f}, {1, 0.5f}, {0, 0}, {1, 0}};
  p.indices = {0, 1, 3, 0, 3, 2, 2, 3, 5, 2, 5, 4};
  const Primitive q = withGeneratedTangents(p, 0);
  EXPECT_EQ(q.positions.size(), 6u);
  for (size_t v = 0; v < q.positions.size(); ++v) {
    EXPECT_NEAR(q.tangents[v].x, 1.0f, 1e-6f);
    EXPECT_NEAR(glm::dot(glm::vec3(q.tangents[v]), q.normals[v]), 0.0f, 1e-6f);
    EXPECT_EQ(q.tangents[v].w, 1.0f);
  }
}

TEST(tangentsQuad, DegenerateAndNonFiniteInputStayDefined) {
  Primitive p;
  addQuad(p, 0, {0, 1}, {1, 1}, {1, 0}, {0, 0});
  // A triangle with two coincident positions (copies a neighbour's result), one with zero UV area,
  // and one with a NaN position.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  p.positions.insert(p.positions.end(), {{0, 0, 0}, {0, 0, 0}, {1, 1, 0}, {nan, 0, 0}});
  p.normals.insert(p.normals.end(), 4, glm::vec3(0, 0, 1));
  p.texcoords[0].insert(p.texcoords[0].end(), {{0, 1}, {0, 1}, {1, 0}, {0.5f, 0.5f}});
  p.indices.insert(p.indices.end(), {4, 5, 6, 0, 1, 1, 0, 1, 7});
  const std::vector<glm::vec4> t = mikkTSpaceCornerTangents(p, 0);
  ASSERT_EQ(t.size(), p.indices.size());
  for (size_t c = 0; c < 9; ++c) {
    EXPECT_TRUE(std::isfinite(t[c].x) && std::isfinite(t[c].y) && std::isfinite(t[c].z)) << c;
    EXPECT_TRUE(t[c].w == 1.0f || t[c].w == -1.0f);
  }
  EXPECT_NEAR(t[6].x, 1.0f, 1e-6f) << "a degenerate triangle copies the vertex's tangent";
  Primitive noNormals = p;
  noNormals.normals.clear();
  EXPECT_THROW(mikkTSpaceCornerTangents(noNormals, 0), std::invalid_argument);
  EXPECT_THROW(mikkTSpaceCornerTangents(p, 1), std::invalid_argument) << "no TEXCOORD_1";
}

TEST(tangentsFlatNormals, FaceNormalsAndUnwelding) {
  Primitive p;
  p.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  p.texcoords[0] = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};
  p.indices = {0, 1, 2, 0, 3,
               1, 0, 0, 1};  // +z face, +y face (counter-clockwise seen from +y), degenerate
  const Primitive q = withFlatNormals(p);
  ASSERT_EQ(q.positions.size(), 9u);
  ASSERT_EQ(q.normals.size(), 9u);
  for (size_t c = 0; c < 9; ++c) {
    EXPECT_EQ(q.indices[c], c);
    EXPECT_EQ(q.positions[c], p.positions[p.indices[c]]);
    EXPECT_EQ(q.texcoords[0][c], p.texcoords[0][p.indices[c]]);
  }
  EXPECT_EQ(q.normals[0], glm::vec3(0, 0, 1));
  EXPECT_EQ(q.normals[3], glm::vec3(0, 1, 0));
  EXPECT_EQ(q.normals[6], glm::vec3(0, 0, 0)) << "no area: no direction";
}

// The accuracy the issue asks about: NormalTangentMirrorTest supplies TANGENTs with w = +1 and -1
// (mirrored UVs). Generated from its positions, normals and uvs, how close do we come?
TEST(tangentsModels, NormalTangentMirrorTestAgainstSupplied) {
  const Scene s = loadGltf(kModels + "/NormalTangentMirrorTest/NormalTangentMirrorTest.glb",
                           LoadOptions{false});
  const Primitive& p = s.meshes[0].primitives[0];
  ASSERT_EQ(p.tangents.size(), p.positions.size());
  const Stats st = compareWithSupplied(p, s.materials[0].normalTexture.texCoord);
  report("NormalTangentMirrorTest", st);
  EXPECT_EQ(st.handednessMismatch, 0u) << "the handedness sign must match on every vertex";
  EXPECT_LT(st.percentile(0.5), 0.01) << "median angle";
  EXPECT_GE(st.within(1.0), 0.99) << "the issue's goal: 99% of vertices within 1 degree";
}

// FlightHelmet supplies TANGENTs too, but not from MikkTSpace (they match an unweighted average of
// per-triangle tangents; docs/scenes.md): the distribution shows how far two generators differ.
TEST(tangentsModels, FlightHelmetAgainstSupplied) {
  const Scene s = loadGltf(kModels + "/FlightHelmet/FlightHelmet.gltf", LoadOptions{false});
  Stats all;
  for (const Mesh& m : s.meshes)
    for (const Primitive& p : m.primitives) {
      if (p.tangents.empty()) continue;
      const Stats st =
          compareWithSupplied(p, s.materials[size_t(p.material)].normalTexture.texCoord);
      all.vertices += st.vertices;
      all.handednessMismatch += st.handednessMismatch;
      all.angles.insert(all.angles.end(), st.angles.begin(), st.angles.end());
    }
  report("FlightHelmet", all);
  ASSERT_GT(all.vertices, 0u);
  EXPECT_LT(double(all.handednessMismatch), 0.01 * double(all.vertices));
  EXPECT_LT(all.percentile(0.5), 1.0);
}
