// libFuzzer target: arbitrary bytes as a glTF file through tessera::scene::loadGltf
// (docs/fuzzing.md).
//
// The loader reads from a path only, so each input is written to a file in a private temporary
// folder: "in.glb" when the bytes start with the GLB magic, "in.gltf" otherwise (a GLB's magic is
// what decides, not the name; the .glb name adds only the "bad magic" check, done for JSON inputs
// too through a second name for the same file). Relative URIs resolve into that folder, which
// holds nothing else, so external buffers and images are always missing files.
//
// scene.h's contract: success, or a LoadError naming the file; never a crash, UB (ASan + UBSan),
// a hang (-timeout) or unbounded memory (-rss_limit_mb). Any other exception type aborts, and so
// does a LoadError that the loader made from an unexpected std::exception ("unexpected error: "),
// which means some check is missing before the code that threw. A loaded scene is checked
// against the invariants scene.h documents (indices below the vertex count, attribute sizes).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include "tessera/scenes/scene.h"

// OpenImageIO 2.4's PNG reader leaks one std::string when libpng longjmps out of a corrupt PNG
// (tests/data/gltf/lsan_suppressions.txt); libFuzzer's leak check would report it as ours.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOpenImageIO.so\n"; }

namespace {

std::string gDir, gGltf, gGlb;
// TESSERA_FUZZ_VERBOSE=1: what the loader made of an input, for reading a reproducer.
const bool gVerbose = std::getenv("TESSERA_FUZZ_VERBOSE") != nullptr;

[[noreturn]] void violation(const std::string& what) {
  std::fprintf(stderr, "fuzz_gltf: INVARIANT VIOLATED: %s\n", what.c_str());
  std::fflush(stderr);
  __builtin_trap();
}

void removeDir() {
  ::unlink(gGltf.c_str());
  ::unlink(gGlb.c_str());
  ::rmdir(gDir.c_str());
}

void writeFile(const std::string& path, const uint8_t* data, size_t size) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || (size && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) {
    std::perror(path.c_str());
    std::abort();  // the fuzzer's own failure, not the loader's
  }
}

void checkScene(const tessera::scene::Scene& s) {
  using namespace tessera::scene;
  for (size_t m = 0; m < s.meshes.size(); ++m) {
    for (const Primitive& p : s.meshes[m].primitives) {
      const size_t n = p.positions.size();
      if (p.indices.size() % 3 != 0) violation("index count not a multiple of 3");
      for (uint32_t i : p.indices)
        if (i >= n) violation("index past the vertex count in mesh " + std::to_string(m));
      auto sameSize = [&](size_t k, const char* what) {
        if (k != 0 && k != n) violation(std::string(what) + " count differs from POSITION's");
      };
      sameSize(p.normals.size(), "NORMAL");
      sameSize(p.tangents.size(), "TANGENT");
      sameSize(p.texcoords[0].size(), "TEXCOORD_0");
      sameSize(p.texcoords[1].size(), "TEXCOORD_1");
      sameSize(p.colors.size(), "COLOR_0");
      if (p.material < -1 || p.material >= int(s.materials.size()))
        violation("primitive material out of range");
    }
  }
  for (const DrawItem& d : s.draws) {
    if (d.node < 0 || size_t(d.node) >= s.nodes.size() || d.mesh < 0 ||
        size_t(d.mesh) >= s.meshes.size() || d.primitive < 0 ||
        size_t(d.primitive) >= s.meshes[size_t(d.mesh)].primitives.size())
      violation("draw item out of range");
  }
  for (const Image& im : s.images) {
    const size_t bytes = im.type == Image::Type::u8 ? 1 : im.type == Image::Type::u16 ? 2 : 4;
    if (im.data.size() != size_t(im.width) * size_t(im.height) * size_t(im.channels) * bytes)
      violation("image data size does not match its header");
  }
}

void load(const std::string& path) {
  tessera::scene::LoadOptions options;
  // Small image limits: decoding is OpenImageIO's (not instrumented); a hostile header must be
  // refused before the pixels, which these limits exercise with small files.
  options.maxImagePixels = size_t(1) << 16;
  options.maxTotalImagePixels = size_t(1) << 18;
  try {
    const tessera::scene::Scene s = tessera::scene::loadGltf(path, options);
    checkScene(s);
    if (gVerbose) {
      std::fprintf(stderr, "%s: loaded, %zu meshes, %zu draws, %zu images\n", path.c_str(),
                   s.meshes.size(), s.draws.size(), s.images.size());
      for (const std::string& w : s.warnings) std::fprintf(stderr, "  warning: %s\n", w.c_str());
    }
  } catch (const tessera::scene::LoadError& e) {
    if (gVerbose) std::fprintf(stderr, "LoadError: %s\n", e.what());
    if (e.file() != path) violation("LoadError names '" + e.file() + "', not the file");
    // loadGltf's catch-all: LoadError(path, "", "unexpected error: " + what). Matched as a prefix
    // with no element, since other messages quote the input, which may hold the same words.
    const std::string unexpected = path + ": unexpected error: ";
    if (e.element().empty() && std::string(e.what()).rfind(unexpected, 0) == 0)
      violation(std::string("an unexpected exception became a LoadError: ") + e.what());
  } catch (const std::exception& e) {
    violation(std::string("loadGltf threw something other than LoadError: ") + e.what());
  } catch (...) {
    violation("loadGltf threw a non-std exception");
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* tmp = std::getenv("TMPDIR");
  std::string templ = std::string(tmp && *tmp ? tmp : "/tmp") + "/tessera-fuzz-gltf-XXXXXX";
  if (!::mkdtemp(templ.data())) {
    std::perror("mkdtemp");
    std::abort();
  }
  gDir = templ;
  gGltf = gDir + "/in.gltf";
  gGlb = gDir + "/in.glb";
  writeFile(gGltf, nullptr, 0);
  if (::link(gGltf.c_str(), gGlb.c_str()) != 0) {  // one file, two names
    std::perror("link");
    std::abort();
  }
  std::atexit(removeDir);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  writeFile(gGltf, data, size);  // through the shared inode, in.glb has the same bytes
  const bool glbMagic = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  if (glbMagic) {
    load(gGlb);
  } else {
    load(gGltf);
    load(gGlb);  // must fail fast: bad magic
  }
  return 0;
}
