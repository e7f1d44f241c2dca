#include "tessera/shading/color.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>

#include "tessera/shading/exactmath.h"

namespace tessera {
namespace {

double decodeCurve(double e) {
  return e <= 0.04045 ? e / 12.92 : exact::pow((e + 0.055) / 1.055, 2.4);
}
double encodeCurve(double l) {
  return l <= 0.0031308 ? l * 12.92 : 1.055 * exact::pow(l, 1.0 / 2.4) - 0.055;
}

struct SrgbTables {
  std::array<float, 256> decode;
  std::array<float, 255> threshold;  // threshold[k]: smallest linear value encoded as k + 1
  std::array<float, 256> unorm;
  SrgbTables() {
    for (int c = 0; c < 256; ++c) {
      decode[c] = float(decodeCurve(double(c) / 255.0));
      unorm[c] = float(c) / 255.0f;
    }
    for (int k = 0; k < 255; ++k) threshold[k] = float(decodeCurve((double(k) + 0.5) / 255.0));
  }
};

const SrgbTables& tables() {
  static const SrgbTables t;
  return t;
}

}  // namespace

float srgb8ToLinear(uint8_t code) { return tables().decode[code]; }

uint8_t linearToSrgb8(float linear) {
  if (!(linear > 0.0f)) return 0;
  const auto& t = tables().threshold;
  return uint8_t(std::upper_bound(t.begin(), t.end(), linear) - t.begin());
}

float srgbToLinear(float e) { return float(decodeCurve(double(e))); }
float linearToSrgb(float l) { return float(encodeCurve(double(l))); }

float unorm8ToFloat(uint8_t code) { return tables().unorm[code]; }

uint16_t floatToHalf(float f) {
  uint32_t x = std::bit_cast<uint32_t>(f);
  uint32_t sign = (x >> 16) & 0x8000u;
  uint32_t absx = x & 0x7fffffffu;
  if (absx >= 0x7f800000u) {  // Inf or NaN (keep NaN quiet and non-zero)
    return uint16_t(sign | 0x7c00u | (absx > 0x7f800000u ? 0x200u | ((absx >> 13) & 0x3ffu) : 0u));
  }
  if (absx >= 0x477ff000u) return uint16_t(sign | 0x7c00u);  // rounds past 65504: infinity
  if (absx < 0x38800000u) {                                  // half subnormal or zero
    if (absx < 0x33000000u) return uint16_t(sign);           // below half the smallest subnormal
    uint32_t mant = (absx & 0x7fffffu) | 0x800000u;
    int shift = 126 - int(absx >> 23);  // 14 .. 24
    uint32_t q = mant >> shift;
    uint32_t rem = mant & ((1u << shift) - 1u);
    uint32_t halfway = 1u << (shift - 1);
    if (rem > halfway || (rem == halfway && (q & 1u))) ++q;
    return uint16_t(sign | q);
  }
  uint32_t q = (absx - 0x38000000u) >> 13;  // rebias exponent 127 -> 15
  uint32_t rem = absx & 0x1fffu;
  if (rem > 0x1000u || (rem == 0x1000u && (q & 1u))) ++q;
  return uint16_t(sign | q);
}

float halfToFloat(uint16_t h) {
  uint32_t sign = uint32_t(h & 0x8000u) << 16;
  uint32_t e = (h >> 10) & 0x1fu;
  uint32_t m = h & 0x3ffu;
  uint32_t bits;
  if (e == 0) {
    if (m == 0) {
      bits = sign;
    } else {  // subnormal: normalise
      int shift = 0;
      while (!(m & 0x400u)) {
        m <<= 1;
        ++shift;
      }
      bits = sign | (uint32_t(127 - 15 - shift + 1) << 23) | ((m & 0x3ffu) << 13);
    }
  } else if (e == 31) {
    bits = sign | 0x7f800000u | (m << 13);
  } else {
    bits = sign | ((e + 112u) << 23) | (m << 13);
  }
  return std::bit_cast<float>(bits);
}

}  // namespace tessera
