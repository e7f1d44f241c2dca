// Flat normals and MikkTSpace tangents (see tangents.h for the algorithm and its sources).
//
// The steps and their names follow the reference implementation's documentation (welding,
// InitTriInfo, neighbours, Build4RuleGroups, EvalTspace, DegenEpilogue), restricted to triangles:
// glTF has no quads, so the reference's quad rules (joining the two triangles of a quad, one
// orientation per quad) have nothing to act on here.
#include "tessera/scenes/tangents.h"

#include <algorithm>
#include <bit>
#include <cfloat>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "tessera/shading/exactmath.h"

namespace tessera::scene {
namespace {

using glm::vec3;

// --- The reference's small helpers, with its float operations in its order --------------------

bool notZero(float x) { return __builtin_fabsf(x) > FLT_MIN; }
bool vNotZero(vec3 v) { return notZero(v.x) || notZero(v.y) || notZero(v.z); }
float dot3(vec3 a, vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
float length3(vec3 v) { return __builtin_sqrtf(dot3(v, v)); }
vec3 normalize3(vec3 v) { return v * (1.0f / length3(v)); }
/// v minus its component along the unit vector n, normalised when not zero.
vec3 projectOnPlane(vec3 v, vec3 n) {
  vec3 r = v - n * dot3(n, v);
  return vNotZero(r) ? normalize3(r) : r;
}

/// acos(x) for x in [-1, 1], from basic IEEE operations only: acos(x) = 2 atan(sqrt((1-x)/(1+x)))
/// with tessera::exact's atan. Double precision, then rounded to float as the reference rounds
/// libm's acos.
float acosExact(float xf) {
  const double x = double(xf);
  if (!(x > -1.0)) return float(3.14159265358979323846);  // x = -1 (and NaN: never reached)
  if (x >= 1.0) return 0.0f;
  return float(2.0 * exact::atan(__builtin_sqrt((1.0 - x) / (1.0 + x))));
}

// --- Welding
// --------------------------------------------------------------------------------------

struct VertexKey {
  uint32_t bits[8];
  bool operator==(const VertexKey& o) const { return std::memcmp(bits, o.bits, sizeof bits) == 0; }
};
struct VertexKeyHash {
  size_t operator()(const VertexKey& k) const {
    uint64_t h = 1469598103934665603ull;
    for (uint32_t b : k.bits) h = (h ^ b) * 1099511628211ull;
    return size_t(h);
  }
};
// Float equality, as the reference compares: +0 and -0 are the same value.
uint32_t keyBits(float f) { return f == 0.0f ? 0u : std::bit_cast<uint32_t>(f); }

// --- Per-triangle data (the reference's STriInfo) ----------------------------------------------

struct TriInfo {
  int neighbour[3] = {-1, -1, -1};  ///< across edge (i, i + 1)
  int group[3] = {-1, -1, -1};      ///< the group of corner i
  vec3 os{0.0f}, ot{0.0f};          ///< normalised dP/ds and dP/dt, times the orientation sign
  float magS = 0, magT = 0;
  bool orientPreserving = false;
  bool groupWithAny = true;  ///< zero texture area or derivatives: joins whichever group reaches it
  bool degenerate = false;   ///< two coincident positions
};

struct Group {
  uint32_t vertex;  ///< the welded vertex it belongs to (the reference's vertex representative)
  bool orientPreserving;
  std::vector<uint32_t> triangles;
};

struct TSpace {
  vec3 os{1.0f, 0.0f, 0.0f};
  bool orientPreserving = false;
};

void checkInputs(const Primitive& p, int uvSet) {
  if (uvSet < 0 || uvSet > 1) throw std::invalid_argument("tangents: TEXCOORD set must be 0 or 1");
  if (p.normals.size() != p.positions.size())
    throw std::invalid_argument("tangents: the primitive needs a normal for every position");
  if (p.texcoords[uvSet].size() != p.positions.size())
    throw std::invalid_argument("tangents: the primitive needs TEXCOORD_" + std::to_string(uvSet) +
                                " for every position");
  if (p.indices.size() % 3) throw std::invalid_argument("tangents: not a triangle list");
  for (uint32_t i : p.indices)
    if (i >= p.positions.size()) throw std::invalid_argument("tangents: index past the vertices");
}

template <class T>
void appendVertex(std::vector<T>& v, uint32_t from) {
  if (from < v.size()) v.push_back(v[from]);
}

/// Appends a copy of vertex `from` (every attribute it has) and returns its index.
uint32_t copyVertex(Primitive& p, uint32_t from) {
  appendVertex(p.positions, from);
  appendVertex(p.normals, from);
  appendVertex(p.tangents, from);
  appendVertex(p.texcoords[0], from);
  appendVertex(p.texcoords[1], from);
  appendVertex(p.colors, from);
  return uint32_t(p.positions.size() - 1);
}

}  // namespace

std::vector<glm::vec4> mikkTSpaceCornerTangents(const Primitive& p, int uvSet) {
  checkInputs(p, uvSet);
  const size_t triCount = p.indices.size() / 3;
  const std::vector<glm::vec2>& uvs = p.texcoords[uvSet];

  // 1. Weld: corners with equal position, normal and texture coordinate are one vertex.
  std::vector<uint32_t> welded(p.indices.size());
  std::vector<uint32_t> weldedSource;  // welded vertex -> an original vertex with its data
  {
    std::unordered_map<VertexKey, uint32_t, VertexKeyHash> ids;
    std::vector<int64_t> byOriginal(p.positions.size(), -1);
    for (size_t c = 0; c < p.indices.size(); ++c) {
      const uint32_t v = p.indices[c];
      if (byOriginal[v] < 0) {
        const vec3 pos = p.positions[v], n = p.normals[v];
        const glm::vec2 uv = uvs[v];
        VertexKey k{{keyBits(pos.x), keyBits(pos.y), keyBits(pos.z), keyBits(n.x), keyBits(n.y),
                     keyBits(n.z), keyBits(uv.x), keyBits(uv.y)}};
        auto [it, inserted] = ids.emplace(k, uint32_t(weldedSource.size()));
        if (inserted) weldedSource.push_back(v);
        byOriginal[v] = it->second;
      }
      welded[c] = uint32_t(byOriginal[v]);
    }
  }
  auto position = [&](uint32_t w) { return p.positions[weldedSource[w]]; };
  auto texcoord = [&](uint32_t w) { return uvs[weldedSource[w]]; };
  // The reference expects unit normals; files are supposed to have them, and normalising makes
  // slightly-off ones harmless.
  std::vector<vec3> normals(weldedSource.size());
  for (size_t w = 0; w < normals.size(); ++w) {
    vec3 n = p.normals[weldedSource[w]];
    normals[w] = vNotZero(n) ? normalize3(n) : n;
  }

  // 2. Per triangle: degeneracy, first-order derivatives, orientation (InitTriInfo).
  std::vector<TriInfo> tris(triCount);
  for (size_t f = 0; f < triCount; ++f) {
    TriInfo& t = tris[f];
    const uint32_t* w = &welded[3 * f];
    const vec3 v1 = position(w[0]), v2 = position(w[1]), v3 = position(w[2]);
    t.degenerate = v1 == v2 || v1 == v3 || v2 == v3;
    if (t.degenerate) continue;
    const glm::vec2 t1 = texcoord(w[0]), t2 = texcoord(w[1]), t3 = texcoord(w[2]);
    const float t21x = t2.x - t1.x, t21y = t2.y - t1.y, t31x = t3.x - t1.x, t31y = t3.y - t1.y;
    const vec3 d1 = v2 - v1, d2 = v3 - v1;
    const float signedAreaSTx2 = t21x * t31y - t21y * t31x;
    const vec3 os = d1 * t31y - d2 * t21y;
    const vec3 ot = d1 * -t31x + d2 * t21x;
    t.orientPreserving = signedAreaSTx2 > 0.0f;
    if (notZero(signedAreaSTx2)) {
      const float absArea = __builtin_fabsf(signedAreaSTx2);
      const float lenOs = length3(os), lenOt = length3(ot);
      const float s = t.orientPreserving ? 1.0f : -1.0f;
      if (notZero(lenOs)) t.os = os * (s / lenOs);
      if (notZero(lenOt)) t.ot = ot * (s / lenOt);
      t.magS = lenOs / absArea;
      t.magT = lenOt / absArea;
      if (notZero(t.magS) && notZero(t.magT)) t.groupWithAny = false;
    }
  }

  // 3a. Neighbours across edges: an edge (a, b) of one triangle meets (b, a) of another; among
  // several candidates (non-manifold edges) the first unpaired one in triangle order, as the
  // reference's sorted edge list pairs them. Degenerate triangles have no neighbours.
  {
    struct Edge {
      uint64_t key;  // (min, max) of the welded ends
      uint32_t tri, edge;
    };
    std::vector<Edge> edges;
    edges.reserve(triCount * 3);
    for (size_t f = 0; f < triCount; ++f) {
      if (tris[f].degenerate) continue;
      for (uint32_t e = 0; e < 3; ++e) {
        const uint32_t a = welded[3 * f + e], b = welded[3 * f + (e + 1) % 3];
        edges.push_back({uint64_t(std::min(a, b)) << 32 | std::max(a, b), uint32_t(f), e});
      }
    }
    std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) {
      return x.key != y.key ? x.key < y.key : (x.tri != y.tri ? x.tri < y.tri : x.edge < y.edge);
    });
    for (size_t i = 0; i < edges.size(); ++i) {
      const Edge& A = edges[i];
      if (tris[A.tri].neighbour[A.edge] != -1) continue;
      const uint32_t a0 = welded[3 * A.tri + A.edge], a1 = welded[3 * A.tri + (A.edge + 1) % 3];
      for (size_t j = i + 1; j < edges.size() && edges[j].key == A.key; ++j) {
        const Edge& B = edges[j];
        const uint32_t b0 = welded[3 * B.tri + B.edge], b1 = welded[3 * B.tri + (B.edge + 1) % 3];
        if (a0 == b1 && a1 == b0 && tris[B.tri].neighbour[B.edge] == -1) {
          tris[A.tri].neighbour[A.edge] = int(B.tri);
          tris[B.tri].neighbour[B.edge] = int(A.tri);
          break;
        }
      }
    }
  }

  // 3b. Groups (Build4RuleGroups): from every corner not yet in a group, walk the triangles around
  // its vertex across shared edges while the orientation matches. The walk is the reference's
  // recursion (left neighbour first, then right) with an explicit stack, so that a vertex with very
  // many triangles cannot overflow the call stack.
  std::vector<Group> groups;
  auto cornerOf = [&](uint32_t f, uint32_t vertex) -> uint32_t {
    const uint32_t* w = &welded[3 * f];
    return w[0] == vertex ? 0 : (w[1] == vertex ? 1 : 2);
  };
  std::vector<int> stack;
  for (uint32_t f = 0; f < triCount; ++f) {
    if (tris[f].degenerate || tris[f].groupWithAny) continue;
    for (uint32_t i = 0; i < 3; ++i) {
      if (tris[f].group[i] != -1) continue;
      const int g = int(groups.size());
      groups.push_back({welded[3 * f + i], tris[f].orientPreserving, {f}});
      tris[f].group[i] = g;
      stack.clear();
      stack.push_back(tris[f].neighbour[i > 0 ? i - 1 : 2]);  // right: visited second
      stack.push_back(tris[f].neighbour[i]);                  // left: visited first
      while (!stack.empty()) {
        const int n = stack.back();
        stack.pop_back();
        if (n < 0) continue;
        TriInfo& t = tris[size_t(n)];
        const uint32_t c = cornerOf(uint32_t(n), groups[size_t(g)].vertex);
        if (t.group[c] != -1) continue;  // this group's already, or another's
        if (t.groupWithAny && t.group[0] == -1 && t.group[1] == -1 && t.group[2] == -1)
          t.orientPreserving = groups[size_t(g)].orientPreserving;  // the first group decides
        if (t.orientPreserving != groups[size_t(g)].orientPreserving) continue;
        groups[size_t(g)].triangles.push_back(uint32_t(n));
        t.group[c] = g;
        stack.push_back(t.neighbour[c > 0 ? c - 1 : 2]);
        stack.push_back(t.neighbour[c]);
      }
    }
  }

  // 4. Per group, the tangent space (EvalTspace). The reference splits a group further into
  // sub-groups whose projected derivatives lie within an angular threshold; its default threshold
  // is 180 degrees (cos = -1), which every pair passes, so a group is one sub-group: its triangles
  // in ascending order, the order of the reference's sorted member list.
  std::vector<TSpace> groupSpace(groups.size());
  for (size_t g = 0; g < groups.size(); ++g) {
    std::vector<uint32_t> members = groups[g].triangles;
    std::sort(members.begin(), members.end());
    const uint32_t vertex = groups[g].vertex;
    const vec3 n = normals[vertex];
    vec3 sumOs(0.0f);
    for (uint32_t f : members) {
      const TriInfo& t = tris[f];
      if (t.groupWithAny) continue;  // joined, but contributes nothing
      const uint32_t i = cornerOf(f, vertex);
      const vec3 os = projectOnPlane(t.os, n);
      const uint32_t* w = &welded[3 * f];
      const vec3 p0 = position(w[i > 0 ? i - 1 : 2]), p1 = position(w[i]),
                 p2 = position(w[i < 2 ? i + 1 : 0]);
      const vec3 e1 = projectOnPlane(p0 - p1, n), e2 = projectOnPlane(p2 - p1, n);
      float c = dot3(e1, e2);
      c = c > 1.0f ? 1.0f : (c < -1.0f ? -1.0f : c);
      const float angle = acosExact(c);
      sumOs = sumOs + os * angle;
    }
    groupSpace[g].os = vNotZero(sumOs) ? normalize3(sumOs) : vec3(1.0f, 0.0f, 0.0f);
    groupSpace[g].orientPreserving = groups[g].orientPreserving;
  }

  // 5. Output per corner; degenerate triangles copy the first good corner of the same vertex
  // (DegenEpilogue); corners no group reached keep the reference's default, (1, 0, 0).
  std::vector<TSpace> corner(p.indices.size());
  std::vector<int64_t> firstGoodCorner(weldedSource.size(), -1);
  for (size_t f = 0; f < triCount; ++f) {
    if (tris[f].degenerate) continue;
    for (size_t i = 0; i < 3; ++i) {
      const size_t c = 3 * f + i;
      if (tris[f].group[i] >= 0) corner[c] = groupSpace[size_t(tris[f].group[i])];
      if (firstGoodCorner[welded[c]] < 0) firstGoodCorner[welded[c]] = int64_t(c);
    }
  }
  for (size_t f = 0; f < triCount; ++f) {
    if (!tris[f].degenerate) continue;
    for (size_t i = 0; i < 3; ++i) {
      const int64_t src = firstGoodCorner[welded[3 * f + i]];
      if (src >= 0) corner[3 * f + i] = corner[size_t(src)];
    }
  }
  // The reference's orientation is that of (s, t) with t pointing up the image. glTF's texture
  // coordinates point down it (origin top-left), which mirrors every triangle in texture space:
  // the derivative along s (the tangent) is unchanged, the orientation flips. So glTF's w is
  // -1 where the reference's sign is +1.
  std::vector<glm::vec4> out(p.indices.size());
  for (size_t c = 0; c < out.size(); ++c)
    out[c] = glm::vec4(corner[c].os, corner[c].orientPreserving ? -1.0f : 1.0f);
  return out;
}

Primitive withGeneratedTangents(const Primitive& in, int uvSet) {
  const std::vector<glm::vec4> corners = mikkTSpaceCornerTangents(in, uvSet);
  Primitive p = in;
  p.tangents.assign(p.positions.size(), glm::vec4(1.0f, 0.0f, 0.0f, 1.0f));
  // Per original vertex: the corner results seen so far and the vertex that carries each.
  std::vector<std::vector<std::pair<glm::vec4, uint32_t>>> seen(in.positions.size());
  auto same = [](const glm::vec4& a, const glm::vec4& b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
  };
  for (size_t c = 0; c < p.indices.size(); ++c) {
    const uint32_t v = in.indices[c];
    auto& list = seen[v];
    auto it = std::find_if(list.begin(), list.end(),
                           [&](const auto& e) { return same(e.first, corners[c]); });
    if (it != list.end()) {
      p.indices[c] = it->second;
      continue;
    }
    const uint32_t target = list.empty() ? v : copyVertex(p, v);
    p.tangents[target] = corners[c];
    list.push_back({corners[c], target});
    p.indices[c] = target;
  }
  return p;
}

Primitive withFlatNormals(const Primitive& in) {
  Primitive p;
  p.material = in.material;
  p.originalMode = in.originalMode;
  const size_t n = in.indices.size();
  auto gather = [&](const auto& src, auto& dst) {
    if (src.size() != in.positions.size()) return;
    dst.resize(n);
    for (size_t c = 0; c < n; ++c) dst[c] = src[in.indices[c]];
  };
  gather(in.positions, p.positions);
  gather(in.tangents, p.tangents);
  gather(in.texcoords[0], p.texcoords[0]);
  gather(in.texcoords[1], p.texcoords[1]);
  gather(in.colors, p.colors);
  p.normals.resize(n);
  p.indices.resize(n);
  for (size_t f = 0; f + 2 < n; f += 3) {
    const vec3 a = p.positions[f], b = p.positions[f + 1], c = p.positions[f + 2];
    const vec3 x = glm::cross(b - a, c - a);
    const float len = length3(x);
    const vec3 nrm = len > 0.0f && len <= FLT_MAX ? x * (1.0f / len) : vec3(0.0f);
    for (size_t k = 0; k < 3; ++k) {
      p.normals[f + k] = nrm;
      p.indices[f + k] = uint32_t(f + k);
    }
  }
  return p;
}

}  // namespace tessera::scene
