#include "tessera/shading/format.h"

namespace tessera {

const char* formatName(Format f) {
  switch (f) {
    case Format::r8Unorm:
      return "r8Unorm";
    case Format::rg8Unorm:
      return "rg8Unorm";
    case Format::rgba8Unorm:
      return "rgba8Unorm";
    case Format::rgba8Srgb:
      return "rgba8Srgb";
    case Format::r16Unorm:
      return "r16Unorm";
    case Format::rgba16Unorm:
      return "rgba16Unorm";
    case Format::r16Float:
      return "r16Float";
    case Format::rgba16Float:
      return "rgba16Float";
    case Format::r32Float:
      return "r32Float";
    case Format::rgba32Float:
      return "rgba32Float";
  }
  return "?";
}

}  // namespace tessera
