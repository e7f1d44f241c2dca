// Cube maps: construction from faces, strips and crosses, and the per-lane lookup kernel.
// See texture_cube.h and docs/sampling.md for the rules.
#include "tessera/shading/texture_cube.h"

#include <stdexcept>
#include <string>

#include "sampling_common.h"
#include "tessera/shading/color.h"

namespace tessera {

// --- Construction -------------------------------------------------------------------------------

TextureCube TextureCube::fromFaces(std::array<Texture2D, 6> faces) {
  const Texture2D& f0 = faces[0];
  if (f0.empty()) throw std::invalid_argument("cube map: face 0 is empty");
  for (int f = 0; f < 6; ++f) {
    const Texture2D& t = faces[size_t(f)];
    if (t.empty() || t.width() != t.height())
      throw std::invalid_argument("cube map: face " + std::to_string(f) + " is not square");
    if (t.width() != f0.width() || t.format() != f0.format() || t.levels() != f0.levels())
      throw std::invalid_argument("cube map: face " + std::to_string(f) +
                                  " differs from face 0 in size, format or level count");
  }
  TextureCube c;
  c.faces_ = std::move(faces);
  return c;
}

TextureCube TextureCube::fromPixels(int32_t size, int channels, int componentBytes,
                                    const std::array<const void*, 6>& faces, bool srgb,
                                    bool mipmaps) {
  std::array<Texture2D, 6> t;
  for (size_t f = 0; f < 6; ++f)
    t[f] = Texture2D::fromPixels(size, size, channels, componentBytes, faces[f], srgb, mipmaps);
  return fromFaces(std::move(t));
}

TextureCube TextureCube::fromLevels(
    Format format, const std::array<std::vector<std::vector<glm::vec4>>, 6>& levels, int32_t size) {
  std::array<Texture2D, 6> t;
  for (size_t f = 0; f < 6; ++f) t[f] = Texture2D::fromLevels(format, levels[f], size, size);
  return fromFaces(std::move(t));
}

TextureCube TextureCube::load(const std::array<std::string, 6>& paths, bool srgb, bool mipmaps) {
  std::array<Texture2D, 6> t;
  for (size_t f = 0; f < 6; ++f) t[f] = Texture2D::load(paths[f], srgb, mipmaps);
  return fromFaces(std::move(t));
}

TextureCube TextureCube::create(Format format, int32_t size, bool mipmaps) {
  std::array<Texture2D, 6> t;
  for (size_t f = 0; f < 6; ++f) t[f] = Texture2D::create(format, size, size, mipmaps);
  return fromFaces(std::move(t));
}

void TextureCube::generateMipmaps(MipFilter filter) {
  if (empty()) return;
  for (Texture2D& f : faces_) f.generateMipmaps(filter);
}

void* TextureCube::levelData(CubeFace face, int level) {
  const int f = int(face);
  if (f < 0 || f >= 6)
    throw std::invalid_argument("cube map: face " + std::to_string(f) + " is not one of 0..5");
  return faces_[size_t(f)].levelData(level);
}

namespace {

// A size x size square of level 0 of `src` starting at texel (x0, y0), in src's format, exactly
// (byte formats keep their codes, float formats their floats).
Texture2D cropFace(const Texture2D& src, int32_t x0, int32_t y0, int32_t size, bool mipmaps) {
  const int32_t w = src.width();
  if (isByteFormat(src.format())) {
    std::vector<uint8_t> px(size_t(size) * size_t(size) * 4);
    for (int32_t y = 0; y < size; ++y)
      for (int32_t x = 0; x < size; ++x) {
        const uint32_t p = src.bytes()[size_t(y0 + y) * size_t(w) + size_t(x0 + x)];
        uint8_t* d = &px[(size_t(y) * size_t(size) + size_t(x)) * 4];
        d[0] = uint8_t(p), d[1] = uint8_t(p >> 8), d[2] = uint8_t(p >> 16), d[3] = uint8_t(p >> 24);
      }
    return Texture2D::fromPixels(size, size, 4, 1, px.data(), src.srgb(), mipmaps);
  }
  std::vector<glm::vec4> level0(size_t(size) * size_t(size));
  for (int32_t y = 0; y < size; ++y)
    for (int32_t x = 0; x < size; ++x)
      level0[size_t(y) * size_t(size) + size_t(x)] =
          src.floats()[size_t(y0 + y) * size_t(w) + size_t(x0 + x)];
  Texture2D t = Texture2D::fromLevels(src.format(), {level0}, size, size);
  if (mipmaps) t.generateMipmaps();
  return t;
}

}  // namespace

TextureCube TextureCube::fromVerticalStrip(const Texture2D& strip, bool mipmaps) {
  const int32_t s = strip.width();
  if (strip.empty() || strip.height() != 6 * s)
    throw std::invalid_argument("cube map strip: " + std::to_string(strip.width()) + "x" +
                                std::to_string(strip.height()) + " is not s x 6s");
  std::array<Texture2D, 6> t;
  for (int f = 0; f < 6; ++f) t[size_t(f)] = cropFace(strip, 0, f * s, s, mipmaps);
  return fromFaces(std::move(t));
}

TextureCube TextureCube::fromHorizontalCross(const Texture2D& cross, bool mipmaps) {
  const int32_t s = cross.width() / 4;
  if (cross.empty() || cross.width() != 4 * s || cross.height() != 3 * s || s < 1)
    throw std::invalid_argument("cube map cross: " + std::to_string(cross.width()) + "x" +
                                std::to_string(cross.height()) + " is not 4s x 3s");
  // (column, row) of +X, -X, +Y, -Y, +Z, -Z in the cross.
  const int32_t cell[6][2] = {{2, 1}, {0, 1}, {1, 0}, {1, 2}, {1, 1}, {3, 1}};
  std::array<Texture2D, 6> t;
  for (int f = 0; f < 6; ++f)
    t[size_t(f)] = cropFace(cross, cell[f][0] * s, cell[f][1] * s, s, mipmaps);
  return fromFaces(std::move(t));
}

TextureCube TextureCube::loadVerticalStrip(const std::string& path, bool srgb, bool mipmaps) {
  return fromVerticalStrip(Texture2D::load(path, srgb, false), mipmaps);
}

TextureCube TextureCube::loadHorizontalCross(const std::string& path, bool srgb, bool mipmaps) {
  return fromHorizontalCross(Texture2D::load(path, srgb, false), mipmaps);
}

// --- Face selection and edges -------------------------------------------------------------------

CubeCoords cubeFaceCoords(glm::vec3 dir) {
  const float ax = abs(dir.x), ay = abs(dir.y), az = abs(dir.z);
  CubeCoords c;
  float rc;
  // Ties: z wins over y and x, y wins over x (the spec's recommended rule). NaN lanes fall
  // through to x.
  if (az >= ax && az >= ay) {
    rc = dir.z;
    const bool neg = std::signbit(rc);
    c.face = neg ? 5 : 4;
    c.sc = neg ? -dir.x : dir.x;
    c.tc = -dir.y;
  } else if (ay >= ax) {
    rc = dir.y;
    const bool neg = std::signbit(rc);
    c.face = neg ? 3 : 2;
    c.sc = dir.x;
    c.tc = neg ? -dir.z : dir.z;
  } else {
    rc = dir.x;
    const bool neg = std::signbit(rc);
    c.face = neg ? 1 : 0;
    c.sc = neg ? dir.z : -dir.z;
    c.tc = -dir.y;
  }
  c.absRc = abs(rc);
  c.s = 0.5f * (c.sc / c.absRc) + 0.5f;
  c.t = 0.5f * (c.tc / c.absRc) + 0.5f;
  return c;
}

namespace {

// Texel centres in "doubled" integer coordinates on the cube [-n, n]^3: texel (i, j) of a face
// has sc = 2i + 1 - n, tc = 2j + 1 - n and its major coordinate at +-n.
struct IPoint {
  int32_t v[3];
};

IPoint faceToPoint(int face, int32_t i, int32_t j, int32_t n) {
  const int32_t sc = 2 * i + 1 - n, tc = 2 * j + 1 - n;
  switch (face) {
    case 0:
      return {{n, -tc, -sc}};
    case 1:
      return {{-n, -tc, sc}};
    case 2:
      return {{sc, n, tc}};
    case 3:
      return {{sc, -n, -tc}};
    case 4:
      return {{sc, -tc, n}};
    default:
      return {{-sc, -tc, -n}};
  }
}

void pointToFace(const IPoint& p, int32_t n, int& face, int32_t& i, int32_t& j) {
  int32_t sc, tc;
  if (p.v[0] == n) {
    face = 0, sc = -p.v[2], tc = -p.v[1];
  } else if (p.v[0] == -n) {
    face = 1, sc = p.v[2], tc = -p.v[1];
  } else if (p.v[1] == n) {
    face = 2, sc = p.v[0], tc = p.v[2];
  } else if (p.v[1] == -n) {
    face = 3, sc = p.v[0], tc = -p.v[2];
  } else if (p.v[2] == n) {
    face = 4, sc = p.v[0], tc = -p.v[1];
  } else {
    face = 5, sc = -p.v[0], tc = -p.v[1];
  }
  i = (sc + n - 1) / 2;
  j = (tc + n - 1) / 2;
}

}  // namespace

bool cubeAdjacentTexel(int face, int32_t i, int32_t j, int32_t size, int& outFace, int32_t& outI,
                       int32_t& outJ) {
  const bool offI = i < 0 || i >= size, offJ = j < 0 || j >= size;
  if (offI == offJ) return false;  // inside, or a corner
  if (offI ? (i != -1 && i != size) : (j != -1 && j != size)) return false;
  IPoint p = faceToPoint(face, i, j, size);
  const int major = face / 2;
  // The coordinate that left the face (|value| = size + 1) becomes the new major axis at +-size;
  // the old major coordinate moves half a texel inside the new face, to +-(size - 1).
  for (int a = 0; a < 3; ++a) {
    if (a == major) continue;
    if (p.v[a] > size)
      p.v[a] = size;
    else if (p.v[a] < -size)
      p.v[a] = -size;
    else
      continue;
    p.v[major] = p.v[major] > 0 ? size - 1 : -(size - 1);
    break;
  }
  pointToFace(p, size, outFace, outI, outJ);
  return true;
}

namespace detail {

float cubeLambdaBase(const Sampler& s, int32_t size, glm::vec3 dir, glm::vec3 dPdx,
                     glm::vec3 dPdy) {
  const CubeCoords c = cubeFaceCoords(dir);
  // The spec's derivative selection table: dsc, dtc and drc (the derivative of |rc|) per face.
  auto select = [&](glm::vec3 d, float& dsc, float& dtc, float& drc) {
    switch (c.face) {
      case 0:
        dsc = -d.z, dtc = -d.y, drc = d.x;
        break;
      case 1:
        dsc = d.z, dtc = -d.y, drc = -d.x;
        break;
      case 2:
        dsc = d.x, dtc = d.z, drc = d.y;
        break;
      case 3:
        dsc = d.x, dtc = -d.z, drc = -d.y;
        break;
      case 4:
        dsc = d.x, dtc = -d.y, drc = d.z;
        break;
      default:
        dsc = -d.x, dtc = -d.y, drc = -d.z;
        break;
    }
  };
  float dscx, dtcx, drcx, dscy, dtcy, drcy;
  select(dPdx, dscx, dtcx, drcx);
  select(dPdy, dscy, dtcy, drcy);
  const float rc2 = c.absRc * c.absRc;
  const float dsdx = 0.5f * ((c.absRc * dscx - c.sc * drcx) / rc2);
  const float dtdx = 0.5f * ((c.absRc * dtcx - c.tc * drcx) / rc2);
  const float dsdy = 0.5f * ((c.absRc * dscy - c.sc * drcy) / rc2);
  const float dtdy = 0.5f * ((c.absRc * dtcy - c.tc * drcy) / rc2);
  return lambdaBase(s, dsdx, dtdx, dsdy, dtdy, float(size), float(size));
}

namespace {

// One face level's bilinear or nearest sample in stored units (see sampling_common.h).
template <class Log = NoTexelLog>
glm::vec4 sampleFaceLevel(const TextureCube& tex, const CubeSampler& cs, int face, int level,
                          Filter filter, float s, float t, const glm::vec4& border, Log log = {}) {
  const LevelView lv = view(tex.face(face), level);
  const int32_t n = lv.width;
  const Sampler& sm = cs.sampler;
  // The face coordinates are in [0, 1] by construction; the clamp keeps NaN (and any rounding
  // surprise) from producing texel indices outside -1..n.
  s = s > 0.0f ? (s < 1.0f ? s : 1.0f) : 0.0f;
  t = t > 0.0f ? (t < 1.0f ? t : 1.0f) : 0.0f;
  const float u = s * float(n), v = t * float(n);
  if (filter == Filter::nearest) {
    if (!cs.seamless) {
      const int32_t i = wrap(sm.addressModeU, toTexelInt(floor(u)), n);
      const int32_t j = wrap(sm.addressModeV, toTexelInt(floor(v)), n);
      if constexpr (logs<Log>)
        log.read(face, i, j, 0, 1.0f, (i < 0 || j < 0) ? border : decode(lv, i, j), i < 0 || j < 0);
      return (i < 0 || j < 0) ? border : decode(lv, i, j);
    }
    // Nearest filtering within a level clamps to the edge (the spec).
    int32_t i = toTexelInt(floor(u)), j = toTexelInt(floor(v));
    i = i < 0 ? 0 : (i >= n ? n - 1 : i);
    j = j < 0 ? 0 : (j >= n ? n - 1 : j);
    if constexpr (logs<Log>) log.read(face, i, j, 0, 1.0f, decode(lv, i, j), false);
    return decode(lv, i, j);
  }
  const float up = linearCoord(sm, u), vp = linearCoord(sm, v);  // subTexelPrecisionBits
  const float fu = floor(up), fv = floor(vp);
  const float a = up - fu, b = vp - fv;
  const int32_t i0 = toTexelInt(fu), j0 = toTexelInt(fv);
  glm::vec4 c[4];  // (i0, j0), (i0 + 1, j0), (i0, j0 + 1), (i0 + 1, j0 + 1)
  // Where each was read (for the trace): face, i, j; face -1 with i = -1: the border colour.
  [[maybe_unused]] int rf[4];
  [[maybe_unused]] int32_t ri[4], rj[4];
  if (!cs.seamless) {
    const int32_t iw0 = wrap(sm.addressModeU, i0, n), iw1 = wrap(sm.addressModeU, i0 + 1, n);
    const int32_t jw0 = wrap(sm.addressModeV, j0, n), jw1 = wrap(sm.addressModeV, j0 + 1, n);
    auto fetch = [&](int32_t i, int32_t j) { return (i < 0 || j < 0) ? border : decode(lv, i, j); };
    c[0] = fetch(iw0, jw0), c[1] = fetch(iw1, jw0), c[2] = fetch(iw0, jw1), c[3] = fetch(iw1, jw1);
    for (int k = 0; k < 4; ++k) {
      rf[k] = face;
      ri[k] = (k & 1) ? iw1 : iw0;
      rj[k] = (k >> 1) ? jw1 : jw0;
    }
  } else {
    int corner = -1;
    for (int k = 0; k < 4; ++k) {
      const int32_t i = i0 + (k & 1), j = j0 + (k >> 1);
      const bool offI = i < 0 || i >= n, offJ = j < 0 || j >= n;
      rf[k] = face, ri[k] = i, rj[k] = j;
      if (!offI && !offJ) {
        c[k] = decode(lv, i, j);
      } else if (offI && offJ) {
        corner = k;
      } else {
        int f2;
        int32_t i2, j2;
        cubeAdjacentTexel(face, i, j, n, f2, i2, j2);
        c[k] = decode(view(tex.face(f2), level), i2, j2);
        rf[k] = f2, ri[k] = i2, rj[k] = j2;
      }
    }
    if (corner >= 0) {
      // The missing corner texel: the average of the three that exist (in this order).
      const glm::vec4& p = c[(corner + 1) & 3];
      const glm::vec4& q = c[(corner + 2) & 3];
      const glm::vec4& r = c[(corner + 3) & 3];
      for (int ch = 0; ch < 4; ++ch) c[corner][ch] = ((p[ch] + q[ch]) + r[ch]) / 3.0f;
    }
  }
  const float w00 = (1.0f - a) * (1.0f - b), w10 = a * (1.0f - b);
  const float w01 = (1.0f - a) * b, w11 = a * b;
  if constexpr (logs<Log>) {
    const float w[4] = {w00, w10, w01, w11};
    for (int k = 0; k < 4; ++k) {
      const bool border = !cs.seamless && (ri[k] < 0 || rj[k] < 0);
      const bool corner = cs.seamless && (ri[k] < 0 || ri[k] >= n) && (rj[k] < 0 || rj[k] >= n);
      log.read(rf[k], ri[k], rj[k], 0, w[k], c[k], border, corner);
    }
  }
  glm::vec4 r;
  for (int ch = 0; ch < 4; ++ch)
    r[ch] = (w00 * c[0][ch] + w10 * c[1][ch]) + (w01 * c[2][ch] + w11 * c[3][ch]);
  return r;
}

template <class Record = NoRecord>
glm::vec4 sampleCube(const TextureCube& tex, const CubeSampler& cs, glm::vec3 dir, float lambda,
                     Record rec = {}) {
  const CubeCoords cc = cubeFaceCoords(dir);
  const LevelChoice lc = chooseLevels(tex.levels(), cs.sampler, lambda);
  rec.choice(lc, lambda);
  const glm::vec4 div = divisorOf(tex.face(0));
  const glm::vec4 border = cs.sampler.borderColor * div;
  glm::vec4 r = sampleFaceLevel(tex, cs, cc.face, lc.hi, lc.filter, cc.s, cc.t, border,
                                rec.level(lc.hi, lc.lo != lc.hi ? 1.0f - lc.delta : 1.0f, div));
  if (lc.lo != lc.hi) {
    const glm::vec4 lo = sampleFaceLevel(tex, cs, cc.face, lc.lo, lc.filter, cc.s, cc.t, border,
                                         rec.level(lc.lo, lc.delta, div));
    for (int ch = 0; ch < 4; ++ch) r[ch] = (1.0f - lc.delta) * r[ch] + lc.delta * lo[ch];
  }
  for (int ch = 0; ch < 4; ++ch) r[ch] = r[ch] / div[ch];
  rec.result(r);
  return r;
}

}  // namespace

glm::vec4 sampleCubeLane(const TextureCube& tex, const CubeSampler& cs, glm::vec3 dir,
                         float lambda) {
  return sampleCube(tex, cs, dir, lambda);
}

glm::vec4 sampleCubeLaneTraced(const TextureCube& tex, const CubeSampler& cs, glm::vec3 dir,
                               float lambda, LookupTrace& trace) {
  TextureLookup l;
  l.kind = TextureLookup::Kind::cube;
  l.coord = dir;
  const CubeCoords cc = cubeFaceCoords(dir);
  l.face = cc.face;
  l.faceCoord = glm::vec2(cc.s, cc.t);
  const glm::vec4 r = sampleCube(tex, cs, dir, lambda, LookupRecord{&l});
  trace.lookups.push_back(std::move(l));
  return r;
}

}  // namespace detail
}  // namespace tessera
