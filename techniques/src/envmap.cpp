#include "tessera/techniques/envmap.h"

#include "tessera/shading/exactmath.h"

namespace tessera::techniques::env {

namespace {

constexpr double kPi = 3.14159265358979323846;

double sqrtD(double x) { return __builtin_sqrt(x); }
double clamp01(double x) { return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x); }

}  // namespace

const char* mappingName(Mapping m) {
  switch (m) {
    case Mapping::cube:
      return "cube";
    case Mapping::latLong:
      return "latlong";
    case Mapping::sphere:
      return "sphere";
    case Mapping::paraboloid:
      return "paraboloid";
  }
  return "?";
}

std::optional<Mapping> parseMapping(std::string_view name) {
  for (Mapping m : {Mapping::cube, Mapping::latLong, Mapping::sphere, Mapping::paraboloid})
    if (name == mappingName(m)) return m;
  return std::nullopt;
}

glm::dvec2 mapUvD(Mapping m, glm::dvec3 dir) {
  const double len = sqrtD(glm::dot(dir, dir));
  const glm::dvec3 d = len > 0.0 ? dir / len : glm::dvec3(0.0, 0.0, 1.0);
  switch (m) {
    case Mapping::sphere: {
      const double k = 2.0 * sqrtD(d.x * d.x + d.y * d.y + (d.z + 1.0) * (d.z + 1.0));
      if (k == 0.0) return {1.0, 0.5};  // -Z: any point of the rim
      return {0.5 + d.x / k, 0.5 - d.y / k};
    }
    case Mapping::paraboloid: {
      const bool front = d.z >= 0.0;
      const double k = 1.0 + (front ? d.z : -d.z);
      const double a = (front ? d.x : -d.x) / k, b = d.y / k;
      return {(front ? 0.25 : 0.75) + 0.25 * a, 0.5 - 0.5 * b};
    }
    default: {
      const double horizontal = sqrtD(d.x * d.x + d.z * d.z);
      return {0.5 + exact::atan2(d.z, d.x) / (2.0 * kPi), exact::atan2(horizontal, d.y) / kPi};
    }
  }
}

glm::dvec3 mapDirection(Mapping m, glm::dvec2 uv) {
  switch (m) {
    case Mapping::sphere: {
      // The mirror ball's normal at (a, b) reflects the view ray (0, 0, -1).
      double a = 2.0 * uv.x - 1.0, b = 1.0 - 2.0 * uv.y;
      double r2 = a * a + b * b;
      if (r2 > 1.0) {
        const double r = sqrtD(r2);
        a /= r, b /= r, r2 = 1.0;
      }
      const double nz = sqrtD(1.0 - r2);
      return {2.0 * nz * a, 2.0 * nz * b, 1.0 - 2.0 * r2};
    }
    case Mapping::paraboloid: {
      const double u = clamp01(uv.x);
      const bool front = u < 0.5;
      const double a = front ? 4.0 * u - 1.0 : 4.0 * (u - 0.5) - 1.0, b = 1.0 - 2.0 * uv.y;
      const double r2 = a * a + b * b, k = 1.0 / (1.0 + r2);
      return front ? glm::dvec3(2.0 * a * k, 2.0 * b * k, (1.0 - r2) * k)
                   : glm::dvec3(-2.0 * a * k, 2.0 * b * k, (r2 - 1.0) * k);
    }
    default: {
      const double phi = 2.0 * kPi * (uv.x - 0.5), theta = kPi * uv.y;
      const double s = exact::sin(theta);
      return {s * exact::cos(phi), exact::cos(theta), s * exact::sin(phi)};
    }
  }
}

double solidAngleDensity(Mapping m, glm::dvec2 uv) {
  switch (m) {
    case Mapping::sphere: {
      const double a = 2.0 * uv.x - 1.0, b = 1.0 - 2.0 * uv.y;
      return a * a + b * b <= 1.0 ? 16.0 : 0.0;  // dOmega = 4 da db, da db = 4 du dv
    }
    case Mapping::paraboloid: {
      const double u = clamp01(uv.x);
      const double a = u < 0.5 ? 4.0 * u - 1.0 : 4.0 * u - 3.0, b = 1.0 - 2.0 * uv.y;
      const double r2 = a * a + b * b;
      // dOmega = 4 / (1 + r^2)^2 da db, and da db = 8 du dv (a spans a quarter of u).
      return r2 <= 1.0 ? 32.0 / ((1.0 + r2) * (1.0 + r2)) : 0.0;
    }
    default:
      // dOmega = sin(theta) dtheta dphi, theta = pi v, phi = 2 pi u.
      return 2.0 * kPi * kPi * exact::sin(kPi * clamp01(uv.y));
  }
}

double cubeTexelSolidAngle(int32_t i, int32_t j, int32_t size) {
  // The integral of (1 + x^2 + y^2)^(-3/2) over [x0, x1] x [y0, y1] of the face's [-1, 1]^2 is
  // F(x1, y1) - F(x0, y1) - F(x1, y0) + F(x0, y0), F(x, y) = atan2(x y, sqrt(x^2 + y^2 + 1)).
  auto F = [](double x, double y) { return exact::atan2(x * y, sqrtD(x * x + y * y + 1.0)); };
  const double inv = 2.0 / double(size);
  const double x0 = double(i) * inv - 1.0, x1 = double(i + 1) * inv - 1.0;
  const double y0 = double(j) * inv - 1.0, y1 = double(j + 1) * inv - 1.0;
  return F(x1, y1) - F(x0, y1) - F(x1, y0) + F(x0, y0);
}

glm::dvec3 cubeFaceDirection(int face, double s, double t) {
  // (sc, tc) from the face coordinates, then the face table of texture_cube.h read backwards.
  const double sc = 2.0 * s - 1.0, tc = 2.0 * t - 1.0;
  switch (face) {
    case 0:
      return {1.0, -tc, -sc};  // +X: sc = -rz, tc = -ry
    case 1:
      return {-1.0, -tc, sc};  // -X: sc = +rz, tc = -ry
    case 2:
      return {sc, 1.0, tc};  // +Y: sc = +rx, tc = +rz
    case 3:
      return {sc, -1.0, -tc};  // -Y: sc = +rx, tc = -rz
    case 4:
      return {sc, -tc, 1.0};  // +Z: sc = +rx, tc = -ry
    default:
      return {-sc, -tc, -1.0};  // -Z: sc = -rx, tc = -ry
  }
}

glm::dvec3 cubeTexelDirection(int face, int32_t i, int32_t j, int32_t size) {
  return cubeFaceDirection(face, (double(i) + 0.5) / double(size),
                           (double(j) + 0.5) / double(size));
}

Sampler envSampler2D(Mapping m) {
  Sampler s;
  s.magFilter = Filter::linear;
  s.minFilter = Filter::linear;
  s.mipmapMode = MipmapMode::linear;
  s.addressModeU = m == Mapping::latLong ? AddressMode::repeat : AddressMode::clampToEdge;
  s.addressModeV = AddressMode::clampToEdge;
  return s;
}

samplerEnv bindEnv(const EnvMap& m) {
  samplerEnv e;
  e.mapping = m.mapping;
  if (m.mapping == Mapping::cube) {
    e.cube.image = &m.cube;
    e.cube.sampler.sampler.magFilter = Filter::linear;
    e.cube.sampler.sampler.minFilter = Filter::linear;
    e.cube.sampler.sampler.mipmapMode = MipmapMode::linear;
    e.cube.sampler.seamless = true;
  } else {
    e.image.image = &m.image;
    e.image.sampler = envSampler2D(m.mapping);
  }
  return e;
}

}  // namespace tessera::techniques::env
