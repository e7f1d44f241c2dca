// summary and jsonReport: a CompareResult as text and as JSON.
#include "tessera/imagecompare/report.h"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

namespace tessera {
namespace {

template <class... Args>
std::string format(const char* fmt, Args... args) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, fmt, args...);
  return buffer;
}

/// A difference or tolerance in the comparison's unit: "12/255" for 8-bit, "0.0125" for float.
std::string amount(double d, bool eightBit) {
  if (std::isinf(d)) return "inf";
  if (!eightBit) return format("%.6g", d);
  return format("%.4g/255", d * 255.0);
}

/// A pixel's values: codes (x 255) for 8-bit comparisons, floats otherwise.
std::string values(const std::vector<float>& v, bool eightBit) {
  std::string s = "(";
  for (size_t i = 0; i < v.size(); ++i) {
    if (i) s += ", ";
    s += eightBit ? format("%.4g", double(v[i]) * 255.0) : format("%.9g", double(v[i]));
  }
  return s + ")";
}

std::string percent(uint64_t n, uint64_t of) {
  return format("%.3f%%", of == 0 ? 100.0 : 100.0 * double(n) / double(of));
}

std::string count(uint64_t n, const char* one, const char* many) {
  return format("%" PRIu64 " %s", n, n == 1 ? one : many);
}

/// The tolerance in the comparison's unit (Threshold::tol is already counted in it).
std::string tolerance(const CompareResult& r) {
  return amount(r.threshold.tol / (r.eightBit ? 255.0 : 1.0), r.eightBit);
}

std::string modeText(const CompareResult& r) {
  const Threshold& t = r.threshold;
  std::string s = compareModeName(t.mode);
  if (t.mode == CompareMode::threshold || t.mode == CompareMode::fuzzy)
    s += ", tolerance " + tolerance(r);
  if (t.mode == CompareMode::ulp) s += format(", at most %" PRIu64 " ulp", t.ulps);
  s += format(", min-match %.9g", t.minMatch);
  if (t.minPsnr > 0.0) s += format(", min-psnr %.9g dB", t.minPsnr);
  return s;
}

std::string psnrText(double psnr) {
  if (psnr == HUGE_VAL) return "inf (identical)";
  if (psnr == -HUGE_VAL) return "-inf (an infinite difference)";
  return format("%.2f dB", psnr);
}

/// The least number of passing pixels the threshold's minMatch needs.
uint64_t needed(const CompareResult& r) {
  return uint64_t(std::ceil(r.threshold.minMatch * double(r.pixels)));
}

std::string verdict(const CompareResult& r) {
  if (!r.error.empty()) return "FAIL: " + r.error;
  const Threshold& t = r.threshold;
  const bool enough = r.withinThreshold >= needed(r);
  const bool psnrOk = t.minPsnr <= 0.0 || r.psnr >= t.minPsnr;
  if (r.passed) {
    if (r.identical == r.pixels) return "PASS: the images are identical";
    return "PASS: " + count(r.withinThreshold, "pixel passes", "pixels pass") + " (" +
           percent(r.withinThreshold, r.pixels) + "), " + format("%" PRIu64, needed(r)) + " needed";
  }
  std::string s = "FAIL:";
  if (!enough)
    s += " " + count(r.failing(), "pixel fails", "pixels fail") + " (" +
         percent(r.failing(), r.pixels) + "), " + format("%" PRIu64, r.pixels - needed(r)) +
         " allowed by min-match " + format("%.9g", t.minMatch);
  if (!psnrOk)
    s += (enough ? " PSNR " : "; PSNR ") + psnrText(r.psnr) + " below " +
         format("%.9g dB", t.minPsnr);
  return s;
}

}  // namespace

std::string summary(const CompareResult& r) {
  std::string s;
  if (!r.error.empty()) return "FAIL: " + r.error + "\n";
  s += format("size             %dx%d, %d channel%s", r.width, r.height, r.channels,
              r.channels == 1 ? "" : "s");
  s += r.eightBit ? ", 8-bit (differences in 1/255 steps)\n" : ", float\n";
  s += "mode             " + modeText(r) + "\n";
  s += "identical        " + format("%" PRIu64 " of %" PRIu64, r.identical, r.pixels) +
       " pixels (" + percent(r.identical, r.pixels) + ")\n";
  s += "within threshold " + format("%" PRIu64 " of %" PRIu64, r.withinThreshold, r.pixels) +
       " pixels (" + percent(r.withinThreshold, r.pixels) + ")\n";
  s += "max difference   " + amount(r.maxDifferenceAll, r.eightBit);
  if (r.channels > 1) {
    s += " (per channel:";
    for (double d : r.maxDifference) {
      s += ' ';  // appended piecewise: GCC 12 misreports " " + string (-Wrestrict)
      s += amount(d, r.eightBit);
    }
    s += ")";
  }
  s += "\n";
  if (r.threshold.mode == CompareMode::ulp)
    s +=
        "max ulps         " + format("%" PRIu64, r.maxUlps) + (r.eightBit ? " code steps\n" : "\n");
  s += "PSNR             " + psnrText(r.psnr) + "\n";
  if (!r.worst.empty()) {
    s += r.eightBit ? "worst pixels     (x, y) from the top-left; values x 255\n"
                    : "worst pixels     (x, y) from the top-left\n";
    for (const PixelDifference& p : r.worst) {
      s += format("  (%d, %d) ", p.x, p.y) + "difference " + amount(p.difference, r.eightBit) +
           (r.threshold.mode == CompareMode::ulp ? format(" (%" PRIu64 " ulp)", p.ulps) : "") +
           (p.passes ? ", passes" : ", fails") + ": actual " + values(p.actual, r.eightBit) +
           " expected " + values(p.expected, r.eightBit) + "\n";
    }
  }
  return s + verdict(r) + "\n";
}

std::string jsonReport(const CompareResult& r) {
  using nlohmann::json;
  auto number = [](double v) -> json {
    if (v == HUGE_VAL) return "inf";
    if (v == -HUGE_VAL) return "-inf";
    return v;
  };
  json j;
  j["passed"] = r.passed;
  j["error"] = r.error;
  j["width"] = r.width;
  j["height"] = r.height;
  j["channels"] = r.channels;
  j["eight_bit"] = r.eightBit;
  j["mode"] = compareModeName(r.threshold.mode);
  j["tol"] = r.threshold.tol;
  j["ulps"] = r.threshold.ulps;
  j["min_match"] = r.threshold.minMatch;
  j["min_psnr"] = r.threshold.minPsnr;
  j["pixels"] = r.pixels;
  j["identical"] = r.identical;
  j["within_threshold"] = r.withinThreshold;
  j["match_fraction"] = r.matchFraction();
  json perChannel = json::array();
  for (double d : r.maxDifference) perChannel.push_back(number(d));
  j["max_difference"] = perChannel;
  j["max_difference_all"] = number(r.maxDifferenceAll);
  j["max_ulps"] = r.maxUlps;
  j["psnr"] = number(r.psnr);
  json worst = json::array();
  for (const PixelDifference& p : r.worst)
    worst.push_back({{"x", p.x},
                     {"y", p.y},
                     {"actual", p.actual},
                     {"expected", p.expected},
                     {"difference", number(p.difference)},
                     {"ulps", p.ulps},
                     {"passes", p.passes}});
  j["worst"] = worst;
  return j.dump();
}

}  // namespace tessera
