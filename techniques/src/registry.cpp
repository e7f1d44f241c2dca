#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <sstream>

#include "tessera/techniques/technique.h"

namespace tessera::techniques {

// The built-in techniques, one file each (src/<name>.cpp).
const Technique& litTechnique();
const Technique& toonTechnique();
const Technique& normalMapTechnique();
const Technique& emnmTechnique();
const Technique& mirrorTechnique();
const Technique& glassTechnique();
const Technique& diffuseTechnique();
const Technique& glossyTechnique();
const Technique& pbrTechnique();
const Technique& parallaxTechnique();
const Technique& offsetLimitedTechnique();
const Technique& pomTechnique();
const Technique& reliefTechnique();
const Technique& coneTechnique();
const Technique& relaxedConeTechnique();
const Technique& sphereTraceTechnique();
const Technique& horizonTechnique();
const Technique& dualDepthReliefTechnique();
const Technique& reliefPrewarpTechnique();

namespace {

struct Registry {
  std::deque<Technique> own;  // registered by users (stable addresses)
  std::vector<const Technique*> all;
  Registry() {
    all = {
        &litTechnique(),
        &toonTechnique(),
        &normalMapTechnique(),
        &emnmTechnique(),
        &mirrorTechnique(),
        &glassTechnique(),
        &diffuseTechnique(),
        &glossyTechnique(),
        &pbrTechnique(),
        &horizonTechnique(),
        &parallaxTechnique(),
        &offsetLimitedTechnique(),
        &pomTechnique(),
        &reliefTechnique(),
        &reliefPrewarpTechnique(),
        &dualDepthReliefTechnique(),
        &coneTechnique(),
        &relaxedConeTechnique(),
        &sphereTraceTechnique(),
    };
  }
};
Registry& theRegistry() {
  static Registry r;
  return r;
}

std::string formatValue(const std::vector<float>& v) {
  std::ostringstream s;
  for (size_t i = 0; i < v.size(); ++i) s << (i ? "," : "") << v[i];
  return s.str();
}

std::string rangeText(const Parameter& p) {
  std::ostringstream s;
  switch (p.type) {
    case ParameterType::number:
    case ParameterType::integer:
      s << p.min << ".." << p.max;
      break;
    case ParameterType::direction:
      s << "x,y,z, not zero";
      break;
    case ParameterType::boolean:
      s << "0 or 1";
      break;
    case ParameterType::image:
    case ParameterType::file:
      s << "file";
      break;
    case ParameterType::choice:
      for (size_t i = 0; i < p.choices.size(); ++i) s << (i ? "|" : "") << p.choices[i];
      break;
  }
  return s.str();
}

/// "light (direction x,y,z, default -0.4,0.6,0.7), ambient (number 0..1, default 0.15)".
/// A parameter's default as the user writes it (a choice's name, numbers otherwise).
std::string defaultText(const Parameter& p) {
  if (p.type == ParameterType::choice) return p.choices.at(size_t(p.defaultValue.at(0)));
  return formatValue(p.defaultValue);
}

std::string parameterList(const Technique& t) {
  if (t.parameters.empty()) return t.name + " has no parameters";
  std::string s = t.name + "'s parameters: ";
  for (size_t i = 0; i < t.parameters.size(); ++i) {
    const Parameter& p = t.parameters[i];
    s += (i ? ", " : "") + p.name + " (" + parameterTypeName(p.type) + " " + rangeText(p) +
         (p.type == ParameterType::image || p.type == ParameterType::file
              ? ""
              : ", default " + defaultText(p)) +
         ")";
  }
  return s;
}

[[noreturn]] void fail(const Technique& t, const std::string& what) {
  throw ParameterError(what + "; " + parameterList(t));
}

std::vector<float> parseNumbers(const Technique& t, const std::string& key,
                                const std::string& value, size_t n) {
  std::vector<float> r;
  size_t pos = 0;
  while (pos <= value.size()) {
    size_t comma = value.find(',', pos);
    if (comma == std::string::npos) comma = value.size();
    const std::string item = value.substr(pos, comma - pos);
    char* end = nullptr;
    const float f = std::strtof(item.c_str(), &end);
    if (item.empty() || *end || !std::isfinite(f))
      fail(t, key + ": '" + item + "' is not a number");
    r.push_back(f);
    pos = comma + 1;
  }
  if (r.size() != n)
    fail(t, key + ": expected " + std::to_string(n) +
                (n == 1 ? " number" : " comma-separated numbers") + ", got '" + value + "'");
  return r;
}

}  // namespace

const char* parameterTypeName(ParameterType t) {
  switch (t) {
    case ParameterType::number:
      return "number";
    case ParameterType::integer:
      return "integer";
    case ParameterType::direction:
      return "direction";
    case ParameterType::boolean:
      return "boolean";
    case ParameterType::image:
      return "image";
    case ParameterType::file:
      return "baked";
    case ParameterType::choice:
      return "one of";
  }
  return "?";
}

float ParameterValues::number(const std::string& name) const {
  auto it = values.find(name);
  if (it == values.end() || it->second.empty())
    throw std::logic_error("technique parameter '" + name + "' is not declared");
  return it->second[0];
}
glm::vec3 ParameterValues::vec3(const std::string& name) const {
  auto it = values.find(name);
  if (it == values.end() || it->second.size() != 3)
    throw std::logic_error("technique parameter '" + name + "' is not a declared direction");
  return {it->second[0], it->second[1], it->second[2]};
}
std::string ParameterValues::path(const std::string& name) const {
  auto it = paths.find(name);
  return it == paths.end() ? std::string() : it->second;
}
bool ParameterValues::given(const std::string& name) const {
  return std::find(givenNames.begin(), givenNames.end(), name) != givenNames.end();
}

const std::vector<const Technique*>& registry() { return theRegistry().all; }

DrawStats Program::drawTraced(const DrawCall& call, const Framebuffer& fb, const Surface& surface,
                              PixelTrace& trace) const {
  trace.untracedDraws.push_back(trace.drawIndex);
  return draw(call, fb, surface);
}

DrawStats Program::drawBackgroundTraced(const Framebuffer& fb, PixelTrace& trace) const {
  trace.untracedDraws.push_back(trace.drawIndex);
  return drawBackground(fb);
}

const Technique* findTechnique(std::string_view name) {
  for (const Technique* t : registry())
    if (t->name == name) return t;
  return nullptr;
}

void registerTechnique(Technique technique) {
  if (technique.name.empty()) throw std::invalid_argument("registerTechnique: empty name");
  if (findTechnique(technique.name))
    throw std::invalid_argument("registerTechnique: a technique named '" + technique.name +
                                "' exists");
  if (!technique.create)
    throw std::invalid_argument("registerTechnique: '" + technique.name + "' has no create()");
  Registry& r = theRegistry();
  r.own.push_back(std::move(technique));
  r.all.push_back(&r.own.back());
}

std::string techniqueNameList() {
  std::string s;
  for (const Technique* t : registry()) s += (s.empty() ? "" : ", ") + t->name;
  return s;
}

ParameterValues parseParameters(const Technique& t, const std::map<std::string, std::string>& given,
                                bool withEnvironment) {
  ParameterValues v;
  for (const Parameter& p : t.parameters) v.values[p.name] = p.defaultValue;
  for (const auto& [key, value] : given) {
    auto it = std::find_if(t.parameters.begin(), t.parameters.end(),
                           [&](const Parameter& p) { return p.name == key; });
    if (it == t.parameters.end()) fail(t, key + ": " + t.name + " has no such parameter");
    const Parameter& p = *it;
    if (p.use == ParameterUse::withoutEnvironment && withEnvironment)
      fail(t, key + ": not used with an environment (--env): the environment is the light");
    if (p.use == ParameterUse::withEnvironment && !withEnvironment)
      fail(t, key + ": only used with an environment (--env)");
    if (p.type == ParameterType::image || p.type == ParameterType::file) {
      if (value.empty()) fail(t, key + ": expected a file name");
      v.paths[key] = value;
      v.givenNames.push_back(key);
      continue;
    }
    if (p.type == ParameterType::choice) {
      auto c = std::find(p.choices.begin(), p.choices.end(), value);
      if (c == p.choices.end()) fail(t, key + ": must be one of " + rangeText(p));
      v.values[key] = {float(c - p.choices.begin())};
      v.givenNames.push_back(key);
      continue;
    }
    std::vector<float> x = parseNumbers(t, key, value, p.type == ParameterType::direction ? 3 : 1);
    switch (p.type) {
      case ParameterType::number:
        if (!(x[0] >= p.min && x[0] <= p.max))
          fail(t,
               key + ": must be between " + formatValue({p.min}) + " and " + formatValue({p.max}));
        break;
      case ParameterType::integer:
        if (x[0] != std::floor(x[0]) || !(x[0] >= p.min && x[0] <= p.max))
          fail(t, key + ": must be an integer in " + rangeText(p));
        break;
      case ParameterType::boolean:
        if (x[0] != 0.0f && x[0] != 1.0f) fail(t, key + ": must be 0 or 1");
        break;
      case ParameterType::direction:
        if (x[0] == 0.0f && x[1] == 0.0f && x[2] == 0.0f)
          fail(t, key + ": the direction must not be zero");
        break;
      case ParameterType::image:
      case ParameterType::file:
      case ParameterType::choice:
        break;
    }
    v.values[key] = x;
    v.givenNames.push_back(key);
  }
  return v;
}

std::vector<Parameter> directionalLightParameters(ParameterUse use) {
  return {
      {"light",
       ParameterType::direction,
       "direction towards the light in view space (x right, y up, z towards the viewer)",
       {-0.4f, 0.6f, 0.7f},
       0.0f,
       0.0f,
       use},
      {"ambient",
       ParameterType::number,
       "the constant term; the light contributes (1 - ambient) * max(dot(n, light), 0)",
       {0.15f},
       0.0f,
       1.0f,
       use},
  };
}

glm::vec3 worldDirection(const FrameInputs& frame, glm::vec3 viewDirection) {
  // The view matrix is a rotation and a translation: its transpose takes view directions to
  // world space.
  return glm::normalize(glm::transpose(glm::mat3(frame.parameterView.value_or(frame.view))) *
                        viewDirection);
}

std::string describe(const Technique& t) {
  std::ostringstream s;
  s << t.name << "\n  " << t.description << "\n";
  if (t.parameters.empty()) s << "  parameters: none\n";
  for (size_t i = 0; i < t.parameters.size(); ++i) {
    const Parameter& p = t.parameters[i];
    if (i == 0) s << "  parameters:\n";
    std::string lhs = "    " + p.name + "=" +
                      (p.type == ParameterType::direction                                ? "x,y,z"
                       : p.type == ParameterType::image || p.type == ParameterType::file ? "PATH"
                       : p.type == ParameterType::choice                                 ? "NAME"
                                                                                         : "v");
    if (lhs.size() < 20) lhs.resize(20, ' ');
    s << lhs << parameterTypeName(p.type) << " " << rangeText(p);
    if (p.type != ParameterType::image && p.type != ParameterType::file)
      s << ", default " << defaultText(p);
    if (p.use == ParameterUse::withoutEnvironment) s << "; only without --env";
    if (p.use == ParameterUse::withEnvironment) s << "; only with --env";
    s << "\n" << std::string(20, ' ') << p.description << "\n";
  }
  std::string needs;
  if (t.needs.environment == Needs::Environment::required) needs += "an environment (--env); ";
  if (t.needs.environment == Needs::Environment::optional)
    needs += "an environment (--env), optional; ";
  if (t.needs.tangents) needs += "tangents (MikkTSpace when the file has none); ";
  if (!t.needs.materialTextures.empty()) {
    needs += "material textures ";
    for (size_t i = 0; i < t.needs.materialTextures.size(); ++i)
      needs += (i ? ", " : "") + t.needs.materialTextures[i];
    needs += "; ";
  }
  if (!needs.empty()) s << "  needs: " << needs.substr(0, needs.size() - 2) << "\n";
  s << "  GLSL: " << (t.glsl.empty() ? "none" : "tessera techniques " + t.name + " --glsl") << "\n";
  return s.str();
}

}  // namespace tessera::techniques
