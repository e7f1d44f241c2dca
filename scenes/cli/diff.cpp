// tessera diff: see diff.h and `tessera diff --help`.
#include "diff.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "tessera/imagecompare/compare.h"
#include "tessera/imagecompare/heat_map.h"
#include "tessera/imagecompare/image.h"
#include "tessera/imagecompare/report.h"

namespace {

const char* kDiffUsage = R"(usage: tessera diff A B [options]

Compares the image files A (actual) and B (expected): PNG, HDR, EXR or any format OpenImageIO
reads. 8-bit images are compared by their code values, so tolerances count 1/255 steps; float
images by their values (docs/image-compare.md).

options:
  --mode M          exact (every bit; the default), threshold (each channel within --tol), ulp
                    (each channel within --ulp floats), or fuzzy (within --tol of a pixel or a
                    bilinear blend of pixels in the 3x3 neighbourhood, both ways round: edges
                    that moved by less than a pixel pass)
  --tol N           threshold and fuzzy: the largest difference per channel (1/255 steps for
                    8-bit images, absolute for float; default 0); alone, it means --mode threshold
  --ulp N           ulp: the most units in the last place per channel (code steps for 8-bit);
                    alone, it means --mode ulp
  --min-match F     the fraction of pixels (0..1) that must pass (default 1)
  --min-psnr DB     also require a PSNR of at least DB decibels
  --worst N         list the N worst pixels (default 10)
  -o, --out PATH    write the heat map of the differences (black where identical)
  --json            print the report as one JSON object

exit status: 0 the images agree, 3 they do not, 1 a file cannot be read or written,
2 bad arguments
)";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double parseNumber(const std::string& flag, const std::string& v) {
  char* end = nullptr;
  errno = 0;
  const double d = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(d))
    throw UsageError(flag + ": '" + v + "' is not a number");
  return d;
}

uint64_t parseCount(const std::string& flag, const std::string& v) {
  char* end = nullptr;
  errno = 0;
  const unsigned long long n = std::strtoull(v.c_str(), &end, 10);
  if (v.empty() || v[0] == '-' || v[0] == '+' || *end != '\0' || errno == ERANGE)
    throw UsageError(flag + ": '" + v + "' is not a whole number (0 or more)");
  return n;
}

std::optional<tessera::CompareMode> modeNamed(const std::string& name) {
  for (tessera::CompareMode m : {tessera::CompareMode::exact, tessera::CompareMode::threshold,
                                 tessera::CompareMode::ulp, tessera::CompareMode::fuzzy})
    if (name == tessera::compareModeName(m)) return m;
  return std::nullopt;
}

struct DiffOptions {
  std::vector<std::string> images;
  tessera::Threshold threshold;
  std::optional<tessera::CompareMode> mode;
  std::optional<double> tol;
  std::optional<uint64_t> ulps;
  size_t worst = 10;
  std::string out;
  bool json = false;
  bool help = false;
};

DiffOptions parseDiff(const std::vector<std::string>& args) {
  DiffOptions o;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw UsageError("diff: " + a + " needs a value");
      return args[++i];
    };
    if (a == "-h" || a == "--help") {
      o.help = true;
    } else if (a == "--mode") {
      const std::string& v = value();
      o.mode = modeNamed(v);
      if (!o.mode)
        throw UsageError("--mode: expected exact, threshold, ulp or fuzzy, got '" + v + "'");
    } else if (a == "--tol") {
      o.tol = parseNumber(a, value());
      if (*o.tol < 0.0) throw UsageError("--tol: must be 0 or more");
    } else if (a == "--ulp") {
      o.ulps = parseCount(a, value());
    } else if (a == "--min-match") {
      o.threshold.minMatch = parseNumber(a, value());
      if (!(o.threshold.minMatch >= 0.0 && o.threshold.minMatch <= 1.0))
        throw UsageError("--min-match: must lie in 0..1");
    } else if (a == "--min-psnr") {
      o.threshold.minPsnr = parseNumber(a, value());
    } else if (a == "--worst") {
      o.worst = size_t(parseCount(a, value()));
    } else if (a == "-o" || a == "--out") {
      o.out = value();
      if (o.out.empty()) throw UsageError(a + ": empty path");
    } else if (a == "--json") {
      o.json = true;
    } else if (a.size() > 1 && a[0] == '-') {
      throw UsageError("diff: unknown option '" + a + "'");
    } else {
      o.images.push_back(a);
    }
  }
  if (o.help) return o;
  if (o.images.size() != 2)
    throw UsageError("diff takes two images, A and B (" + std::to_string(o.images.size()) +
                     " given)");
  using tessera::CompareMode;
  const CompareMode mode = o.mode   ? *o.mode
                           : o.ulps ? CompareMode::ulp
                           : o.tol  ? CompareMode::threshold
                                    : CompareMode::exact;
  if (o.tol && mode != CompareMode::threshold && mode != CompareMode::fuzzy)
    throw UsageError(std::string("--tol applies to --mode threshold and fuzzy, not ") +
                     tessera::compareModeName(mode));
  if (o.ulps && mode != CompareMode::ulp)
    throw UsageError(std::string("--ulp applies to --mode ulp, not ") +
                     tessera::compareModeName(mode));
  o.threshold.mode = mode;
  o.threshold.tol = o.tol.value_or(0.0);
  o.threshold.ulps = o.ulps.value_or(0);
  return o;
}

int diff(const DiffOptions& o) {
  const tessera::Image a = tessera::loadImage(o.images[0]);
  const tessera::Image b = tessera::loadImage(o.images[1]);
  const tessera::CompareResult r = tessera::compareImages(a, b, o.threshold, o.worst);
  if (o.json) {
    nlohmann::json j = nlohmann::json::parse(tessera::jsonReport(r));
    j["a"] = o.images[0];
    j["b"] = o.images[1];
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("Comparing %s and %s\n%s", o.images[0].c_str(), o.images[1].c_str(),
                tessera::summary(r).c_str());
  }
  std::fflush(stdout);
  if (!o.out.empty()) {
    if (r.error.empty()) {
      tessera::saveImage(tessera::heatMap(a, b, o.threshold), o.out);
      std::fprintf(stderr, "tessera diff: wrote the heat map %s\n", o.out.c_str());
    } else {
      std::fprintf(stderr, "tessera diff: no heat map written: %s\n", r.error.c_str());
    }
  }
  return r.passed ? 0 : 3;
}

}  // namespace

int runDiff(const std::vector<std::string>& args) {
  try {
    const DiffOptions o = parseDiff(args);
    if (o.help) {
      std::fputs(kDiffUsage, stdout);
      return 0;
    }
    return diff(o);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "tessera: %s\n(tessera diff --help lists its options)\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "tessera: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tessera: %s\n", e.what());
    return 1;
  }
}
