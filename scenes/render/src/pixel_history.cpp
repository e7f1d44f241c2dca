#include "tessera/scenes/pixel_history.h"

#include <algorithm>
#include <cinttypes>
#include <cstdarg>
#include <cstdio>
#include <nlohmann/json.hpp>

namespace tessera::scene {

namespace {

std::string format(const char* f, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* f, ...) {
  va_list a, b;
  va_start(a, f);
  va_copy(b, a);
  const int n = std::vsnprintf(nullptr, 0, f, a);
  va_end(a);
  std::string s(size_t(n > 0 ? n : 0) + 1, '\0');
  std::vsnprintf(s.data(), s.size(), f, b);
  va_end(b);
  s.pop_back();  // the terminator vsnprintf wrote
  return s;
}

std::string vec4Text(const glm::vec4& v) {
  return format("(%.6g, %.6g, %.6g, %.6g)", v.x, v.y, v.z, v.w);
}

const char* faceName(int f) {
  static const char* names[6] = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};
  return f >= 0 && f < 6 ? names[f] : "?";
}

// One entry of the history: a fragment, a helper lane or a missed primitive.
struct Entry {
  uint32_t sequence;
  uint32_t drawIndex;
  const FragmentRecord* fragment;
  const PrimitiveRecord* missed;
};

std::vector<Entry> entries(const PixelTrace& t) {
  std::vector<Entry> e;
  for (const FragmentRecord& f : t.fragments) e.push_back({f.sequence, f.drawIndex, &f, nullptr});
  for (const FragmentRecord& f : t.helpers) e.push_back({f.sequence, f.drawIndex, &f, nullptr});
  for (const PrimitiveRecord& p : t.missed) e.push_back({p.sequence, p.drawIndex, nullptr, &p});
  std::stable_sort(e.begin(), e.end(),
                   [](const Entry& a, const Entry& b) { return a.sequence < b.sequence; });
  return e;
}

std::string label(const PixelHistoryFrame& frame, uint32_t draw) {
  return draw < frame.drawLabels.size() ? frame.drawLabels[draw] : std::string();
}

std::string laneMaskText(unsigned mask) {
  // Lanes 0 1 / 2 3 as the quad lies in window coordinates: X covered, . not.
  std::string s;
  for (int i = 0; i < 4; ++i) {
    s += ((mask >> i) & 1u) ? 'X' : '.';
    if (i == 1) s += '/';
  }
  return s;
}

void lookupText(std::string& out, const TextureLookup& l, size_t index) {
  const char* kind = l.kind == TextureLookup::Kind::cube
                         ? "cube"
                         : (l.kind == TextureLookup::Kind::texture3D ? "3D" : "2D");
  out += format("      texture lookup %zu: %s at ", index + 1, kind);
  if (l.kind == TextureLookup::Kind::texture2D) {
    out += format("(s, t) = (%.6g, %.6g)", l.coord.x, l.coord.y);
  } else if (l.kind == TextureLookup::Kind::texture3D) {
    out += format("(s, t, r) = (%.6g, %.6g, %.6g)", l.coord.x, l.coord.y, l.coord.z);
  } else {
    out += format("direction (%.6g, %.6g, %.6g), face %s at (%.6g, %.6g)", l.coord.x, l.coord.y,
                  l.coord.z, faceName(l.face), l.faceCoord.x, l.faceCoord.y);
  }
  out += format("\n        lambda %.6g (%s, %s filter); ", l.lambda,
                l.magnified ? "magnified" : "minified", l.linear ? "linear" : "nearest");
  if (l.levelHi == l.levelLo) {
    out += format("level %d\n", l.levelHi);
  } else {
    out += format("levels %d (weight %.6g) and %d (weight %.6g)\n", l.levelHi, 1.0f - l.levelDelta,
                  l.levelLo, l.levelDelta);
  }
  for (const TexelRead& r : l.texels) {
    out += format("        level %d", r.level);
    if (r.face >= 0) out += format(" face %s", faceName(r.face));
    if (r.cornerAverage) {
      out += " cube corner (the average of the other three)";
    } else if (r.border) {
      out += " outside: border colour";
    } else if (l.kind == TextureLookup::Kind::texture3D) {
      out += format(" texel (%d, %d, %d)", r.x, r.y, r.z);
    } else {
      out += format(" texel (%d, %d)", r.x, r.y);
    }
    out += format("  weight %.6g  value %s\n", r.weight, vec4Text(r.value).c_str());
  }
  out += "        result " + vec4Text(l.result) + "\n";
}

void fragmentText(std::string& out, const FragmentRecord& f) {
  const FragmentRecord::Outcome o = f.outcome();
  out += format("    %s: primitive %u (%s), lane %d of the quad at window (%d, %d), coverage %s\n",
                outcomeName(o), f.primitiveId, f.frontFacing ? "front-facing" : "back-facing",
                f.lane, f.quadX, f.quadY, laneMaskText(f.coverageMask).c_str());
  out += format("      barycentrics (%.6g, %.6g, %.6g), in screen space (%.6g, %.6g, %.6g)\n",
                f.barycentric.x, f.barycentric.y, f.barycentric.z, f.screenBarycentric.x,
                f.screenBarycentric.y, f.screenBarycentric.z);
  if (f.helper) {
    out +=
        "      (not covered here, or not this fragment's to write: the functor ran for its "
        "quad's derivatives and its output was not used)\n";
  } else if (f.depthTested) {
    out += format("      depth %.9g against %.9g: %s (%s test)\n", f.depth, f.storedDepth,
                  f.depthPassed ? "passed" : (f.discarded ? "not tested (discarded)" : "failed"),
                  f.earlyDepth ? "early" : "late");
  } else {
    out += format("      depth %.9g (no depth test)\n", f.depth);
  }
  if (!f.shaded) {
    if (o == FragmentRecord::Outcome::depthOnly)
      out += "      not shaded: the draw has no colour target (hidden-surface removal wrote the "
             "depth without running the functor)\n";
    else if (o == FragmentRecord::Outcome::occluded)
      out +=
          "      not shaded: a later fragment of this draw covered it (hidden-surface "
          "removal)\n";
    else
      out += "      not shaded: rejected before the functor ran\n";
    return;
  }
  if (!f.varyings.empty()) {
    out += "      inputs       value          dFdx           dFdy\n";
    for (size_t k = 0; k < f.varyings.size(); ++k)
      out += format("        [%2zu]  %13.7g  %13.7g  %13.7g\n", k, f.varyings[k],
                    k < f.ddx.size() ? f.ddx[k] : 0.0f, k < f.ddy.size() ? f.ddy[k] : 0.0f);
  }
  for (size_t i = 0; i < f.lookups.size(); ++i) lookupText(out, f.lookups[i], i);
  out += "      output " + vec4Text(f.color) + "\n";
  if (f.written)
    out += "      colour " + vec4Text(f.colorBefore) + " -> " + vec4Text(f.colorAfter) + "\n";
}

nlohmann::ordered_json vec4Json(const glm::vec4& v) { return {v.x, v.y, v.z, v.w}; }

nlohmann::ordered_json lookupJson(const TextureLookup& l) {
  nlohmann::ordered_json j;
  j["kind"] = l.kind == TextureLookup::Kind::cube
                  ? "cube"
                  : (l.kind == TextureLookup::Kind::texture3D ? "3d" : "2d");
  j["coord"] = {l.coord.x, l.coord.y, l.coord.z};
  if (l.kind == TextureLookup::Kind::cube) {
    j["face"] = l.face;
    j["face_coord"] = {l.faceCoord.x, l.faceCoord.y};
  }
  j["lambda"] = l.lambda;
  j["magnified"] = l.magnified;
  j["filter"] = l.linear ? "linear" : "nearest";
  j["levels"] = {l.levelHi, l.levelLo};
  j["level_weights"] = {l.levelHi == l.levelLo ? 1.0f : 1.0f - l.levelDelta,
                        l.levelHi == l.levelLo ? 0.0f : l.levelDelta};
  nlohmann::ordered_json texels = nlohmann::ordered_json::array();
  for (const TexelRead& r : l.texels) {
    nlohmann::ordered_json t;
    t["level"] = r.level;
    if (r.face >= 0) t["face"] = r.face;
    t["x"] = r.x;
    t["y"] = r.y;
    if (l.kind == TextureLookup::Kind::texture3D) t["z"] = r.z;
    t["weight"] = r.weight;
    t["value"] = vec4Json(r.value);
    if (r.border) t["border"] = true;
    if (r.cornerAverage) t["corner_average"] = true;
    texels.push_back(t);
  }
  j["texels"] = texels;
  j["result"] = vec4Json(l.result);
  return j;
}

nlohmann::ordered_json fragmentJson(const FragmentRecord& f) {
  nlohmann::ordered_json j;
  j["type"] = f.helper ? "helper" : "fragment";
  j["outcome"] = outcomeName(f.outcome());
  j["draw"] = f.drawIndex;
  j["primitive"] = f.primitiveId;
  j["front_facing"] = f.frontFacing;
  j["window_quad"] = {f.quadX, f.quadY};
  j["lane"] = f.lane;
  j["coverage"] = f.coverageMask;
  j["barycentric"] = {f.barycentric.x, f.barycentric.y, f.barycentric.z};
  j["screen_barycentric"] = {f.screenBarycentric.x, f.screenBarycentric.y, f.screenBarycentric.z};
  j["depth"] = f.depth;
  j["depth_tested"] = f.depthTested;
  if (f.depthTested) {
    j["stored_depth"] = f.storedDepth;
    j["early_depth"] = f.earlyDepth;
    j["depth_passed"] = f.depthPassed;
  }
  j["shaded"] = f.shaded;
  j["discarded"] = f.discarded;
  if (f.shaded) {
    j["inputs"] = f.varyings;
    j["dfdx"] = f.ddx;
    j["dfdy"] = f.ddy;
    nlohmann::ordered_json lookups = nlohmann::ordered_json::array();
    for (const TextureLookup& l : f.lookups) lookups.push_back(lookupJson(l));
    j["texture_lookups"] = lookups;
    j["output"] = vec4Json(f.color);
  }
  if (f.written) {
    j["color_before"] = vec4Json(f.colorBefore);
    j["color_after"] = vec4Json(f.colorAfter);
  }
  return j;
}

}  // namespace

const char* outcomeName(FragmentRecord::Outcome o) {
  switch (o) {
    case FragmentRecord::Outcome::written:
      return "written";
    case FragmentRecord::Outcome::blended:
      return "blended";
    case FragmentRecord::Outcome::depthFailed:
      return "depth test failed";
    case FragmentRecord::Outcome::discarded:
      return "discarded";
    case FragmentRecord::Outcome::occluded:
      return "occluded";
    case FragmentRecord::Outcome::depthOnly:
      return "depth only";
    case FragmentRecord::Outcome::helper:
      return "helper lane";
  }
  return "?";
}

const char* reasonName(PrimitiveRecord::Reason r) {
  switch (r) {
    case PrimitiveRecord::Reason::culledBackFacing:
      return "culled (back-facing)";
    case PrimitiveRecord::Reason::culledFrontFacing:
      return "culled (front-facing)";
    case PrimitiveRecord::Reason::clipped:
      return "clipped (near or far plane)";
    case PrimitiveRecord::Reason::outsideViewport:
      return "outside the viewport";
    case PrimitiveRecord::Reason::scissored:
      return "scissored";
  }
  return "?";
}

std::string pixelHistoryText(const PixelTrace& trace, const PixelHistoryFrame& frame) {
  std::string out;
  const int32_t wy = frame.convention == Convention::gl ? frame.height - 1 - trace.y : trace.y;
  out += format(
      "pixel (%d, %d) of %dx%d (output-image coordinates, (0, 0) top-left; window (%d, "
      "%d) in the %s convention)",
      trace.x, trace.y, frame.width, frame.height, trace.x, wy,
      frame.convention == Convention::gl ? "gl" : "vulkan");
  if (!frame.shading.empty()) out += ", " + frame.shading;
  out += "\n";
  const std::vector<Entry> all = entries(trace);
  size_t fragments = 0;
  for (const FragmentRecord& f : trace.fragments) fragments += f.written ? 1 : 0;
  out += format(
      "%zu fragment(s), %zu written; %zu helper-lane run(s); %zu primitive(s) culled, "
      "clipped or scissored\n",
      trace.fragments.size(), fragments, trace.helpers.size(), trace.missed.size());
  out += "final colour " + vec4Text(frame.finalColor) + "\n";
  for (uint32_t d : trace.untracedDraws)
    out += format("note: draw %u (%s) was not traced: its fragments are missing\n", d,
                  label(frame, d).c_str());
  uint32_t current = ~0u;
  for (const Entry& e : all) {
    if (e.drawIndex != current) {
      current = e.drawIndex;
      const std::string l = label(frame, current);
      out += format("draw %u%s%s\n", current, l.empty() ? "" : ": ", l.c_str());
    }
    if (e.missed) {
      out += format("    %s: primitive %u (%s)\n", reasonName(e.missed->reason),
                    e.missed->primitiveId, e.missed->frontFacing ? "front-facing" : "back-facing");
    } else {
      fragmentText(out, *e.fragment);
    }
  }
  if (all.empty()) out += "nothing reached this pixel: it shows the clear colour\n";
  return out;
}

std::string pixelHistoryJson(const PixelTrace& trace, const PixelHistoryFrame& frame) {
  nlohmann::ordered_json j;
  j["pixel"] = {trace.x, trace.y};
  j["size"] = {frame.width, frame.height};
  j["convention"] = frame.convention == Convention::gl ? "gl" : "vulkan";
  j["shading"] = frame.shading;
  j["final_color"] = vec4Json(frame.finalColor);
  j["draws"] = frame.drawLabels;
  j["untraced_draws"] = trace.untracedDraws;
  nlohmann::ordered_json events = nlohmann::ordered_json::array();
  for (const Entry& e : entries(trace)) {
    if (e.missed) {
      nlohmann::ordered_json m;
      m["type"] = "primitive";
      m["outcome"] = reasonName(e.missed->reason);
      m["draw"] = e.missed->drawIndex;
      m["primitive"] = e.missed->primitiveId;
      m["front_facing"] = e.missed->frontFacing;
      events.push_back(m);
    } else {
      events.push_back(fragmentJson(*e.fragment));
    }
  }
  j["history"] = events;
  return j.dump(2) + "\n";
}

}  // namespace tessera::scene
