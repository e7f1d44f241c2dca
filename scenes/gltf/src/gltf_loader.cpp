// The glTF 2.0 loader (see tessera/scenes/scene.h).
//
// How it stays safe on hostile input:
//  1. It reads the file itself (regular files only, so a FIFO or device never blocks it), checks a
//     GLB's header and chunk layout completely, bounds the JSON nesting depth, and parses the JSON
//     with nlohmann::json to check every property it will use for presence and type, every
//     buffer's source (data: URI or a file next to the glTF) and the required extensions.
//  2. Only then does tinygltf parse the same bytes (LoadBinaryFromMemory / LoadASCIIFromString:
//     the code paths tinygltf's *FromFile functions use, on the bytes already checked). tinygltf
//     reads files only through callbacks that serve exactly the buffer files checked in step 1,
//     and its image decoding is replaced by a callback that does nothing.
//  3. Every index, byte range, component type, the node hierarchy and the scenes are validated on
//     tinygltf's model before any vertex data is read; index values are checked as they are read.
//     Decoded geometry has a byte budget proportional to the input, so that reuse of one big
//     accessor by many primitives cannot exhaust memory.
//  4. Images are decoded with OpenImageIO (image_decode.cpp) from their bufferView, data: URI or
//     file, with the size from the header checked before pixels are read.
#include <fcntl.h>
#include <sys/stat.h>
#include <tiny_gltf.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string_view>

#include "tessera/scenes/image_io.h"
#include "tessera/scenes/scene.h"

namespace tessera::scene {

namespace {
std::string composeMessage(const std::string& file, const std::string& element,
                           const std::string& problem) {
  std::string s = file + ": ";
  if (!element.empty()) s += element + ": ";
  return s + problem;
}
}  // namespace

LoadError::LoadError(const std::string& file, const std::string& element,
                     const std::string& problem)
    : std::runtime_error(composeMessage(file, element, problem)), file_(file), element_(element) {}

namespace {

using json = nlohmann::json;

constexpr uint64_t kMaxFileBytes = (uint64_t(1) << 32) - 1;  // GLB lengths are 32-bit
constexpr int kMaxJsonDepth = 128;
constexpr int kMaxIndex = std::numeric_limits<int>::max();

// glTF enums.
constexpr int kByte = 5120, kUByte = 5121, kShort = 5122, kUShort = 5123, kUInt = 5125,
              kFloat = 5126;
constexpr uint32_t kGlbMagic = 0x46546C67, kChunkJson = 0x4E4F534A, kChunkBin = 0x004E4942;

const std::set<std::string> kSupportedExtensions = {
    "KHR_texture_transform", "KHR_materials_emissive_strength", "KHR_mesh_quantization"};

int componentSize(int type) {
  switch (type) {
    case kByte:
    case kUByte:
      return 1;
    case kShort:
    case kUShort:
      return 2;
    case kUInt:
    case kFloat:
      return 4;
    default:
      return 0;
  }
}

std::string idx(const char* what, size_t i) { return std::string(what) + " " + std::to_string(i); }

uint32_t le32(const uint8_t* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}
uint16_t le16(const uint8_t* p) { return uint16_t(p[0] | p[1] << 8); }

std::string hex32(uint32_t v) {
  std::ostringstream s;
  s << "0x" << std::hex << v;
  return s.str();
}

// ---------------------------------------------------------------------------------------------
// Files, URIs, base64

/// Reads a regular file entirely. Never blocks on FIFOs or devices (they are refused).
bool readRegularFile(const std::string& path, std::vector<uint8_t>& out, std::string& err,
                     uint64_t maxBytes = kMaxFileBytes) {
  out.clear();
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    err = std::strerror(errno);
    return false;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    err = std::strerror(errno);
    ::close(fd);
    return false;
  }
  if (!S_ISREG(st.st_mode)) {
    err = "not a regular file";
    ::close(fd);
    return false;
  }
  if (uint64_t(st.st_size) > maxBytes) {
    err = "file is too large (" + std::to_string(st.st_size) + " bytes)";
    ::close(fd);
    return false;
  }
  try {
    out.resize(size_t(st.st_size));
  } catch (const std::bad_alloc&) {
    err = "out of memory";
    ::close(fd);
    return false;
  }
  size_t got = 0;
  while (got < out.size()) {
    const ssize_t r = ::read(fd, out.data() + got, out.size() - got);
    if (r < 0) {
      if (errno == EINTR) continue;
      err = std::strerror(errno);
      ::close(fd);
      return false;
    }
    if (r == 0) break;  // the file shrank meanwhile
    got += size_t(r);
  }
  out.resize(got);
  ::close(fd);
  return true;
}

bool statRegular(const std::string& path, uint64_t& size, std::string& err) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    err = std::strerror(errno);
    return false;
  }
  if (!S_ISREG(st.st_mode)) {
    err = "not a regular file";
    return false;
  }
  size = uint64_t(st.st_size);
  return true;
}

int hexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

/// RFC 3986 percent-decoding ('+' stays '+'; malformed escapes stay as they are).
std::string percentDecode(const std::string& s) {
  std::string r;
  r.reserve(s.size());
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size()) {
      const int a = hexDigit(s[i + 1]), b = hexDigit(s[i + 2]);
      if (a >= 0 && b >= 0) {
        r += char(a * 16 + b);
        i += 2;
        continue;
      }
    }
    r += s[i];
  }
  return r;
}

/// What tinygltf (dlib::urldecode) makes of a URI before it joins it to the base directory.
std::string tinygltfUrlDecode(const std::string& s) {
  std::string r;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '+') {
      r += ' ';
    } else if (s[i] == '%' && s.size() > i + 2) {
      auto fromHex = [](char c) -> unsigned {
        const int d = hexDigit(c);
        return d < 0 ? 0u : unsigned(d);
      };
      r += char((fromHex(s[i + 1]) << 4) | fromHex(s[i + 2]));
      i += 2;
    } else {
      r += s[i];
    }
  }
  return r;
}

std::string tinygltfJoinPath(const std::string& a, const std::string& b) {
  if (a.empty()) return b;
  return a.back() == '/' ? a + b : a + "/" + b;
}

bool isDataUri(const std::string& uri) { return uri.rfind("data:", 0) == 0; }

std::string shortUri(const std::string& uri) {
  if (!isDataUri(uri) || uri.size() <= 48) return uri;
  const size_t comma = uri.find(',');
  return uri.substr(0, std::min<size_t>(comma == std::string::npos ? 40 : comma + 1, 64)) + "...(" +
         std::to_string(uri.size()) + " characters)";
}

/// Decodes a base64 data: URI. Returns false with `err` on malformed input.
bool decodeDataUri(const std::string& uri, std::vector<uint8_t>& out, std::string& mime,
                   std::string& err) {
  const size_t comma = uri.find(',');
  if (comma == std::string::npos) {
    err = "data: URI has no ','";
    return false;
  }
  const std::string header = uri.substr(5, comma - 5);
  const std::string b64tag = ";base64";
  if (header.size() < b64tag.size() ||
      header.compare(header.size() - b64tag.size(), b64tag.size(), b64tag) != 0) {
    err = "only base64 data: URIs are supported";
    return false;
  }
  mime = header.substr(0, header.find(';'));
  const std::string_view data(uri.data() + comma + 1, uri.size() - comma - 1);
  size_t n = data.size();
  while (n > 0 && data[n - 1] == '=') --n;
  if (data.size() - n > 2 || n % 4 == 1) {
    err = "malformed base64 data (bad length or padding)";
    return false;
  }
  out.clear();
  out.reserve(n / 4 * 3 + 2);
  uint32_t acc = 0;
  int bits = 0;
  for (size_t i = 0; i < n; ++i) {
    const char c = data[i];
    int v;
    if (c >= 'A' && c <= 'Z')
      v = c - 'A';
    else if (c >= 'a' && c <= 'z')
      v = c - 'a' + 26;
    else if (c >= '0' && c <= '9')
      v = c - '0' + 52;
    else if (c == '+')
      v = 62;
    else if (c == '/')
      v = 63;
    else {
      err = "invalid base64 character at offset " + std::to_string(i);
      return false;
    }
    acc = (acc << 6) | uint32_t(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(uint8_t(acc >> bits));
    }
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// tinygltf callbacks

/// The files tinygltf may read: tinygltf's own path string -> (real path, bytes to serve).
struct FileRegistry {
  std::map<std::string, std::pair<std::string, uint64_t>> files;
};

bool fsFileExists(const std::string& path, void* user) {
  const auto* reg = static_cast<const FileRegistry*>(user);
  return reg->files.count(path) != 0;
}
std::string fsExpandFilePath(const std::string& path, void*) { return path; }
bool fsReadWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                     void* user) {
  const auto* reg = static_cast<const FileRegistry*>(user);
  const auto it = reg->files.find(path);
  if (it == reg->files.end()) {
    if (err) *err += "not a file this loader checked: " + path + "\n";
    return false;
  }
  std::string e;
  if (!readRegularFile(it->second.first, *out, e)) {
    if (err) *err += path + ": " + e + "\n";
    return false;
  }
  // Serve exactly byteLength bytes (tinygltf wants them equal; a longer file is fine for glTF).
  if (out->size() < it->second.second) {
    if (err) *err += path + ": file shrank while loading\n";
    return false;
  }
  out->resize(size_t(it->second.second));
  return true;
}
bool fsWriteWholeFile(std::string* err, const std::string&, const std::vector<unsigned char>&,
                      void*) {
  if (err) *err += "writing is disabled\n";
  return false;
}
bool noImageDecode(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                   const unsigned char*, int, void*) {
  return true;  // images are decoded with OpenImageIO afterwards
}

// ---------------------------------------------------------------------------------------------
// The loader

struct AccessorInfo {
  int componentType = 0;
  int components = 0;  // 1..16
  int type = 0;        // TINYGLTF_TYPE_*
  bool normalized = false;
  size_t compSize = 0, elemSize = 0, stride = 0, count = 0;
  const uint8_t* base = nullptr;  // first element; nullptr: zeros (no bufferView)
  // sparse
  size_t sparseCount = 0;
  int sparseIndexType = 0;
  const uint8_t* sparseIndices = nullptr;
  const uint8_t* sparseValues = nullptr;
};

struct ImageSource {
  int bufferView = -1;
  std::string uri, mimeType, name;
};

class Loader {
 public:
  Loader(const std::string& path, const LoadOptions& opt) : file_(path), opt_(opt) {
    const size_t slash = path.find_last_of('/');
    baseDir_ = slash == std::string::npos ? "" : slash == 0 ? "/" : path.substr(0, slash);
    out_.path = path;
  }

  Scene run();

 private:
  [[noreturn]] void fail(const std::string& element, const std::string& problem) const {
    throw LoadError(file_, element, problem);
  }
  void warn(const std::string& element, const std::string& problem) {
    if (out_.warnings.size() < 1000)
      out_.warnings.push_back(element.empty() ? problem : element + ": " + problem);
  }
  void note(const std::string& what) { ++notes_[what]; }  // aggregated warnings

  void charge(uint64_t bytes, const std::string& el) {
    used_ += bytes;
    if (used_ > budget_)
      fail(el, "decoded geometry exceeds the budget of " + std::to_string(budget_) +
                   " bytes (256 MiB + 32 x the input's size): the file asks for far more data "
                   "than it holds");
  }

  // Step 1: bytes, GLB, JSON.
  void readInput();
  void checkGlb();
  void parseJson();
  void checkExtensions();
  void checkSchema();
  void checkBuffersAndRegister();
  // Step 2.
  void runTinygltf();
  // Step 3.
  void validateBufferViews();
  void validateAccessors();
  void validateSparse(size_t i, const tinygltf::Accessor& a, AccessorInfo& info);
  void convertSamplersTexturesImages();
  void convertMaterials();
  TextureRef textureRef(int index, int texCoord, double scale, const tinygltf::ExtensionMap& ext,
                        const std::string& el);
  void convertCameras();
  void validateNodes();
  void validateScenes();
  // Data.
  void convertMeshes();
  bool convertPrimitive(const tinygltf::Primitive& p, const std::string& el, Primitive& out);
  void checkAttribute(const std::string& name, int accessor, const std::string& el);
  template <class V>
  std::vector<V> readVectors(int accessor, const std::string& el);
  std::vector<uint32_t> readIndices(int accessor, const std::string& el);
  void computeTransforms();
  void buildDraws();
  void decodeImages();

  const AccessorInfo& accessor(int i, const std::string& el) const {
    if (i < 0 || size_t(i) >= acc_.size())
      fail(el, "accessor " + std::to_string(i) + " does not exist (the file has " +
                   std::to_string(acc_.size()) + ")");
    return acc_[size_t(i)];
  }

  // json helpers (schema checks)
  const json& arrayMember(const json& o, const char* key, const std::string& el);
  void needObject(const json& v, const std::string& el);
  void checkIndexProp(const json& o, const char* key, const std::string& el, bool required);
  void checkUIntProp(const json& o, const char* key, const std::string& el, bool required,
                     uint64_t min = 0);
  void checkIntProp(const json& o, const char* key, const std::string& el, bool required);
  void checkNumberProp(const json& o, const char* key, const std::string& el, bool required);
  void checkStringProp(const json& o, const char* key, const std::string& el, bool required);
  void checkBoolProp(const json& o, const char* key, const std::string& el);
  void checkNumberArrayProp(const json& o, const char* key, const std::string& el, size_t n);
  void checkIndexArrayProp(const json& o, const char* key, const std::string& el);
  void checkObjectProp(const json& o, const char* key, const std::string& el, bool required);
  void checkTextureInfo(const json& o, const char* key, const std::string& el, const char* extra);

  std::string file_, baseDir_;
  LoadOptions opt_;
  Scene out_;
  std::vector<uint8_t> bytes_;  // the whole input file
  bool glb_ = false;
  size_t jsonOff_ = 0, jsonLen_ = 0, glbLength_ = 0;
  size_t binLen_ = 0;
  bool hasBin_ = false;
  json j_;
  FileRegistry registry_;
  std::vector<ImageSource> imageSources_;
  tinygltf::Model m_;
  std::vector<AccessorInfo> acc_;
  std::vector<Sampler> samplers_;
  std::map<std::string, size_t> notes_;
  std::vector<int> parent_;
  uint64_t budget_ = 0, used_ = 0;
  bool quantization_ = false;
};

// ---------------------------------------------------------------------------------------------
// Step 1

void Loader::readInput() {
  std::string err;
  if (!readRegularFile(file_, bytes_, err)) fail("", "cannot read the file: " + err);
  if (bytes_.size() >= 4 && le32(bytes_.data()) == kGlbMagic) {
    glb_ = true;
    checkGlb();
  } else {
    std::string ext;
    const size_t dot = file_.find_last_of('.');
    if (dot != std::string::npos) ext = file_.substr(dot + 1);
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext == "glb")
      fail("GLB header", bytes_.size() < 4 ? "file is " + std::to_string(bytes_.size()) +
                                                 " bytes, too short for a GLB header"
                                           : "bad magic (not a binary glTF file)");
    jsonOff_ = 0;
    jsonLen_ = bytes_.size();
  }
}

void Loader::checkGlb() {
  const size_t size = bytes_.size();
  const uint8_t* b = bytes_.data();
  if (size < 12)
    fail("GLB header",
         "file is " + std::to_string(size) + " bytes, shorter than the 12-byte header");
  const uint32_t version = le32(b + 4);
  if (version != 2) fail("GLB header", "version " + std::to_string(version) + " is not 2");
  const uint64_t length = le32(b + 8);
  if (length > size)
    fail("GLB header", "header says " + std::to_string(length) + " bytes but the file has " +
                           std::to_string(size) + " (truncated?)");
  if (length < size)
    warn("GLB header",
         std::to_string(size - length) + " bytes after the length given by the header are ignored");
  if (length < 20) fail("GLB JSON chunk", "missing (the file ends after the header)");
  const uint64_t jsonLen = le32(b + 12);
  const uint32_t jsonType = le32(b + 16);
  if (jsonType != kChunkJson)
    fail("GLB JSON chunk", "first chunk has type " + hex32(jsonType) + ", not JSON");
  if (jsonLen == 0) fail("GLB JSON chunk", "is empty");
  if (20 + jsonLen > length)
    fail("GLB JSON chunk",
         "length " + std::to_string(jsonLen) + " runs past the end of the file (truncated?)");
  if (jsonLen % 4 != 0) warn("GLB JSON chunk", "length is not a multiple of 4");
  // Some exporters pad the JSON chunk with NULs instead of spaces; JSON parsers (ours and
  // tinygltf's) reject those, so they become spaces.
  size_t nuls = 0;
  for (size_t i = 20 + size_t(jsonLen); i > 20 && bytes_[i - 1] == 0; --i, ++nuls)
    bytes_[i - 1] = ' ';
  if (nuls) warn("GLB JSON chunk", "padded with NUL bytes instead of spaces");
  jsonOff_ = 20;
  jsonLen_ = size_t(jsonLen);
  glbLength_ = size_t(length);
  const uint64_t pos = 20 + jsonLen;
  if (pos < length) {
    if (length - pos < 8) fail("GLB BIN chunk", "truncated chunk header");
    const uint64_t binLen = le32(b + pos);
    const uint32_t type = le32(b + pos + 4);
    if (type != kChunkBin)
      fail("GLB chunk 1", "type " + hex32(type) + " is not BIN (unsupported chunk layout)");
    if (pos + 8 + binLen > length)
      fail("GLB BIN chunk", "length " + std::to_string(binLen) +
                                " runs past the end of the file (" +
                                std::to_string(length - pos - 8) + " bytes left; truncated?)");
    if (binLen < 4) fail("GLB BIN chunk", "is empty or shorter than 4 bytes");
    if (binLen % 4 != 0)
      fail("GLB BIN chunk", "length " + std::to_string(binLen) + " is not a multiple of 4");
    if (pos + 8 + binLen < length) warn("GLB", "chunks after the BIN chunk are ignored");
    hasBin_ = true;
    binLen_ = size_t(binLen);
  }
}

void Loader::parseJson() {
  const char* text = reinterpret_cast<const char*>(bytes_.data()) + jsonOff_;
  // Bound the nesting depth first: deep nesting would recurse in tinygltf.
  int depth = 0;
  bool inString = false, escaped = false;
  for (size_t i = 0; i < jsonLen_; ++i) {
    const char c = text[i];
    if (inString) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        inString = false;
    } else if (c == '"') {
      inString = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth)
        fail("JSON", "nesting is deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  try {
    j_ = json::parse(text, text + jsonLen_);
  } catch (const json::exception& e) {
    std::string what = e.what();
    const size_t close = what.find("] ");
    if (what.rfind("[json.exception", 0) == 0 && close != std::string::npos)
      what = what.substr(close + 2);
    fail("JSON", what);
  }
  if (!j_.is_object()) fail("JSON", "the top level is not an object");
  const auto asset = j_.find("asset");
  if (asset == j_.end() || !asset->is_object()) fail("asset", "missing or not an object");
  const auto version = asset->find("version");
  if (version == asset->end() || !version->is_string()) fail("asset", "version is missing");
  const std::string v = version->get<std::string>();
  if (v.rfind("2.", 0) != 0) fail("asset", "version \"" + v + "\" is not glTF 2.x");
  const auto minVersion = asset->find("minVersion");
  if (minVersion != asset->end() &&
      (!minVersion->is_string() || minVersion->get<std::string>() != "2.0"))
    fail("asset", "minVersion " + minVersion->dump() + " is not supported (only 2.0)");
}

void Loader::checkExtensions() {
  std::set<std::string> used;
  for (const char* key : {"extensionsUsed", "extensionsRequired"}) {
    const json& a = arrayMember(j_, key, key);
    for (size_t i = 0; i < a.size(); ++i)
      if (!a[i].is_string()) fail(key, "entry " + std::to_string(i) + " is not a string");
  }
  for (const json& e : arrayMember(j_, "extensionsRequired", "extensionsRequired")) {
    const std::string name = e.get<std::string>();
    if (!kSupportedExtensions.count(name))
      fail("extensionsRequired", "unsupported required extension '" + name + "'");
    if (name == "KHR_mesh_quantization") quantization_ = true;
  }
  for (const json& e : arrayMember(j_, "extensionsUsed", "extensionsUsed")) {
    const std::string name = e.get<std::string>();
    if (name == "KHR_mesh_quantization") quantization_ = true;
    if (!kSupportedExtensions.count(name))
      warn("extensionsUsed", "extension '" + name + "' is not supported and is ignored");
  }
}

const json& Loader::arrayMember(const json& o, const char* key, const std::string& el) {
  static const json empty = json::array();
  const auto it = o.find(key);
  if (it == o.end()) return empty;
  if (!it->is_array()) fail(el, std::string("'") + key + "' is not an array");
  return *it;
}

void Loader::needObject(const json& v, const std::string& el) {
  if (!v.is_object()) fail(el, "is not a JSON object");
}

void Loader::checkIndexProp(const json& o, const char* key, const std::string& el, bool required) {
  const auto it = o.find(key);
  if (it == o.end()) {
    if (required) fail(el, std::string("'") + key + "' is missing");
    return;
  }
  if (!it->is_number_integer() || it->get<int64_t>() < 0 || it->get<int64_t>() > kMaxIndex ||
      (it->is_number_unsigned() && it->get<uint64_t>() > uint64_t(kMaxIndex)))
    fail(el, std::string("'") + key + "' is " + it->dump() + ", not an index");
}

void Loader::checkUIntProp(const json& o, const char* key, const std::string& el, bool required,
                           uint64_t min) {
  const auto it = o.find(key);
  if (it == o.end()) {
    if (required) fail(el, std::string("'") + key + "' is missing");
    return;
  }
  if (!it->is_number_integer() || (!it->is_number_unsigned() && it->get<int64_t>() < 0) ||
      it->get<uint64_t>() > (uint64_t(1) << 53) || it->get<uint64_t>() < min)
    fail(el, std::string("'") + key + "' is " + it->dump() +
                 (min > 0 ? ", not an integer >= " + std::to_string(min)
                          : ", not a non-negative integer"));
}

void Loader::checkIntProp(const json& o, const char* key, const std::string& el, bool required) {
  const auto it = o.find(key);
  if (it == o.end()) {
    if (required) fail(el, std::string("'") + key + "' is missing");
    return;
  }
  if (!it->is_number_integer() ||
      (it->is_number_unsigned()
           ? it->get<uint64_t>() > uint64_t(kMaxIndex)
           : (it->get<int64_t>() > kMaxIndex || it->get<int64_t>() < -kMaxIndex)))
    fail(el, std::string("'") + key + "' is " + it->dump() + ", not an integer");
}

void Loader::checkNumberProp(const json& o, const char* key, const std::string& el, bool required) {
  const auto it = o.find(key);
  if (it == o.end()) {
    if (required) fail(el, std::string("'") + key + "' is missing");
    return;
  }
  if (!it->is_number() || !std::isfinite(it->get<double>()))
    fail(el, std::string("'") + key + "' is " + it->dump() + ", not a finite number");
}

void Loader::checkStringProp(const json& o, const char* key, const std::string& el, bool required) {
  const auto it = o.find(key);
  if (it == o.end()) {
    if (required) fail(el, std::string("'") + key + "' is missing");
    return;
  }
  if (!it->is_string()) fail(el, std::string("'") + key + "' is not a string");
}

void Loader::checkBoolProp(const json& o, const char* key, const std::string& el) {
  const auto it = o.find(key);
  if (it != o.end() && !it->is_boolean())
    fail(el, std::string("'") + key + "' is not true or false");
}

void Loader::checkNumberArrayProp(const json& o, const char* key, const std::string& el, size_t n) {
  const auto it = o.find(key);
  if (it == o.end()) return;
  if (!it->is_array() || (n != 0 && it->size() != n))
    fail(el, std::string("'") + key + "' is not an array of " +
                 (n ? std::to_string(n) + " numbers" : "numbers"));
  for (const json& v : *it)
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      fail(el, std::string("'") + key + "' holds " + v.dump() + ", not a finite number");
}

void Loader::checkIndexArrayProp(const json& o, const char* key, const std::string& el) {
  const auto it = o.find(key);
  if (it == o.end()) return;
  if (!it->is_array()) fail(el, std::string("'") + key + "' is not an array");
  for (const json& v : *it)
    if (!v.is_number_integer() || (!v.is_number_unsigned() && v.get<int64_t>() < 0) ||
        v.get<uint64_t>() > uint64_t(kMaxIndex))
      fail(el, std::string("'") + key + "' holds " + v.dump() + ", not an index");
}

void Loader::checkObjectProp(const json& o, const char* key, const std::string& el, bool required) {
  const auto it = o.find(key);
  if (it == o.end()) {
    if (required) fail(el, std::string("'") + key + "' is missing");
    return;
  }
  if (!it->is_object()) fail(el, std::string("'") + key + "' is not an object");
}

void Loader::checkTextureInfo(const json& o, const char* key, const std::string& el,
                              const char* extra) {
  const auto it = o.find(key);
  if (it == o.end()) return;
  const std::string e = el + " " + key;
  needObject(*it, e);
  checkIndexProp(*it, "index", e, true);
  checkIndexProp(*it, "texCoord", e, false);
  if (extra) checkNumberProp(*it, extra, e, false);
  checkObjectProp(*it, "extensions", e, false);
  const auto ext = it->find("extensions");
  if (ext != it->end()) {
    const auto tt = ext->find("KHR_texture_transform");
    if (tt != ext->end()) {
      const std::string te = e + " KHR_texture_transform";
      needObject(*tt, te);
      checkNumberArrayProp(*tt, "offset", te, 2);
      checkNumberArrayProp(*tt, "scale", te, 2);
      checkNumberProp(*tt, "rotation", te, false);
      checkIndexProp(*tt, "texCoord", te, false);
    }
  }
}

/// Presence and type of every property the loader uses (ranges come later, on the model).
void Loader::checkSchema() {
  static const char* topArrays[] = {"accessors", "animations", "buffers", "bufferViews", "cameras",
                                    "images",    "materials",  "meshes",  "nodes",       "samplers",
                                    "scenes",    "skins",      "textures"};
  for (const char* key : topArrays) {
    const json& a = arrayMember(j_, key, "JSON");
    for (size_t i = 0; i < a.size(); ++i) {
      std::string what = key;
      what.pop_back();  // "accessors" -> "accessor"
      if (what == "meshe") what = "mesh";
      needObject(a[i], idx(what.c_str(), i));
    }
  }
  checkIndexProp(j_, "scene", "scene", false);

  const json& buffers = arrayMember(j_, "buffers", "JSON");
  for (size_t i = 0; i < buffers.size(); ++i) {
    const std::string el = idx("buffer", i);
    checkUIntProp(buffers[i], "byteLength", el, true, 1);
    checkStringProp(buffers[i], "uri", el, false);
  }
  const json& views = arrayMember(j_, "bufferViews", "JSON");
  for (size_t i = 0; i < views.size(); ++i) {
    const std::string el = idx("bufferView", i);
    checkIndexProp(views[i], "buffer", el, true);
    checkUIntProp(views[i], "byteOffset", el, false);
    checkUIntProp(views[i], "byteLength", el, true, 1);
    checkUIntProp(views[i], "byteStride", el, false);
    checkIntProp(views[i], "target", el, false);
    const uint64_t stride = views[i].value("byteStride", uint64_t(0));
    if (views[i].contains("byteStride") && (stride < 4 || stride > 252 || stride % 4 != 0))
      fail(el, "byteStride " + std::to_string(stride) + " is not a multiple of 4 in 4..252");
  }
  const json& accessors = arrayMember(j_, "accessors", "JSON");
  for (size_t i = 0; i < accessors.size(); ++i) {
    const std::string el = idx("accessor", i);
    const json& a = accessors[i];
    checkIndexProp(a, "bufferView", el, false);
    checkUIntProp(a, "byteOffset", el, false);
    checkIntProp(a, "componentType", el, true);
    checkBoolProp(a, "normalized", el);
    checkUIntProp(a, "count", el, true);
    checkStringProp(a, "type", el, true);
    const int ct = a["componentType"].get<int>();
    if (componentSize(ct) == 0)
      fail(el, "componentType " + std::to_string(ct) + " is not valid in glTF 2.0");
    static const std::set<std::string> types = {"SCALAR", "VEC2", "VEC3", "VEC4",
                                                "MAT2",   "MAT3", "MAT4"};
    if (!types.count(a["type"].get<std::string>()))
      fail(el, "type \"" + a["type"].get<std::string>() + "\" is not valid");
    checkNumberArrayProp(a, "min", el, 0);
    checkNumberArrayProp(a, "max", el, 0);
    checkObjectProp(a, "sparse", el, false);
    const auto sp = a.find("sparse");
    if (sp != a.end()) {
      const std::string se = el + " sparse";
      checkUIntProp(*sp, "count", se, true, 1);
      checkObjectProp(*sp, "indices", se, true);
      checkObjectProp(*sp, "values", se, true);
      const json& ind = (*sp)["indices"];
      checkIndexProp(ind, "bufferView", se + " indices", true);
      checkIndexProp(ind, "byteOffset", se + " indices", false);
      checkIntProp(ind, "componentType", se + " indices", true);
      const json& val = (*sp)["values"];
      checkIndexProp(val, "bufferView", se + " values", true);
      checkIndexProp(val, "byteOffset", se + " values", false);
    }
  }
  const json& meshes = arrayMember(j_, "meshes", "JSON");
  for (size_t i = 0; i < meshes.size(); ++i) {
    const std::string el = idx("mesh", i);
    const json& prims = arrayMember(meshes[i], "primitives", el);
    if (meshes[i].find("primitives") == meshes[i].end()) fail(el, "'primitives' is missing");
    checkStringProp(meshes[i], "name", el, false);
    checkNumberArrayProp(meshes[i], "weights", el, 0);
    for (size_t p = 0; p < prims.size(); ++p) {
      const std::string pe = el + " primitive " + std::to_string(p);
      needObject(prims[p], pe);
      checkObjectProp(prims[p], "attributes", pe, true);
      for (const auto& [name, value] : prims[p]["attributes"].items()) {
        json holder = json::object();
        holder[name] = value;
        checkIndexProp(holder, name.c_str(), pe + " attributes", true);
      }
      checkIndexProp(prims[p], "indices", pe, false);
      checkIndexProp(prims[p], "material", pe, false);
      checkIntProp(prims[p], "mode", pe, false);
      const json& targets = arrayMember(prims[p], "targets", pe);
      for (size_t t = 0; t < targets.size(); ++t) {
        const std::string te = pe + " target " + std::to_string(t);
        needObject(targets[t], te);
        for (const auto& [name, value] : targets[t].items()) {
          json holder = json::object();
          holder[name] = value;
          checkIndexProp(holder, name.c_str(), te, true);
        }
      }
    }
  }
  const json& nodes = arrayMember(j_, "nodes", "JSON");
  for (size_t i = 0; i < nodes.size(); ++i) {
    const std::string el = idx("node", i);
    const json& n = nodes[i];
    checkStringProp(n, "name", el, false);
    checkIndexProp(n, "mesh", el, false);
    checkIndexProp(n, "camera", el, false);
    checkIndexProp(n, "skin", el, false);
    checkIndexArrayProp(n, "children", el);
    checkNumberArrayProp(n, "matrix", el, 16);
    checkNumberArrayProp(n, "translation", el, 3);
    checkNumberArrayProp(n, "rotation", el, 4);
    checkNumberArrayProp(n, "scale", el, 3);
    checkNumberArrayProp(n, "weights", el, 0);
  }
  const json& scenes = arrayMember(j_, "scenes", "JSON");
  for (size_t i = 0; i < scenes.size(); ++i)
    checkIndexArrayProp(scenes[i], "nodes", idx("scene", i));
  const json& cameras = arrayMember(j_, "cameras", "JSON");
  for (size_t i = 0; i < cameras.size(); ++i) {
    const std::string el = idx("camera", i);
    checkStringProp(cameras[i], "type", el, true);
    const std::string type = cameras[i]["type"].get<std::string>();
    if (type != "perspective" && type != "orthographic")
      fail(el, "type \"" + type + "\" is neither perspective nor orthographic");
    checkObjectProp(cameras[i], type.c_str(), el, true);
    const json& c = cameras[i][type];
    if (type == "perspective") {
      checkNumberProp(c, "yfov", el, true);
      checkNumberProp(c, "znear", el, true);
      checkNumberProp(c, "zfar", el, false);
      checkNumberProp(c, "aspectRatio", el, false);
    } else {
      for (const char* k : {"xmag", "ymag", "znear", "zfar"}) checkNumberProp(c, k, el, true);
    }
  }
  const json& samplers = arrayMember(j_, "samplers", "JSON");
  for (size_t i = 0; i < samplers.size(); ++i)
    for (const char* k : {"magFilter", "minFilter", "wrapS", "wrapT"})
      checkIntProp(samplers[i], k, idx("sampler", i), false);
  const json& textures = arrayMember(j_, "textures", "JSON");
  for (size_t i = 0; i < textures.size(); ++i) {
    checkIndexProp(textures[i], "sampler", idx("texture", i), false);
    checkIndexProp(textures[i], "source", idx("texture", i), false);
  }
  const json& images = arrayMember(j_, "images", "JSON");
  imageSources_.resize(images.size());
  for (size_t i = 0; i < images.size(); ++i) {
    const std::string el = idx("image", i);
    checkStringProp(images[i], "uri", el, false);
    checkIndexProp(images[i], "bufferView", el, false);
    checkStringProp(images[i], "mimeType", el, false);
    checkStringProp(images[i], "name", el, false);
    const bool hasUri = images[i].contains("uri"), hasView = images[i].contains("bufferView");
    if (hasUri == hasView) fail(el, "needs exactly one of 'uri' and 'bufferView'");
    ImageSource& s = imageSources_[i];
    if (hasUri) s.uri = images[i]["uri"].get<std::string>();
    if (hasView) s.bufferView = images[i]["bufferView"].get<int>();
    if (images[i].contains("mimeType")) s.mimeType = images[i]["mimeType"].get<std::string>();
    if (images[i].contains("name")) s.name = images[i]["name"].get<std::string>();
  }
  // What tinygltf itself dereferences while it parses (index accessors' bufferViews, images'
  // bufferViews and their buffers): checked here first, so that tinygltf never indexes out of
  // range and the messages name the element.
  auto checkView = [&](uint64_t view, const std::string& el) {
    if (view >= views.size())
      fail(el, "bufferView " + std::to_string(view) + " does not exist (the file has " +
                   std::to_string(views.size()) + ")");
    const json& v = views[view];
    const uint64_t buffer = v["buffer"].get<uint64_t>();
    const std::string ve = idx("bufferView", view);
    if (buffer >= buffers.size()) fail(ve, "buffer " + std::to_string(buffer) + " does not exist");
    const uint64_t offset = v.value("byteOffset", uint64_t(0)),
                   length = v["byteLength"].get<uint64_t>();
    const uint64_t size = buffers[buffer]["byteLength"].get<uint64_t>();
    if (offset > size || length > size - offset)
      fail(ve, "byteOffset " + std::to_string(offset) + " + byteLength " + std::to_string(length) +
                   " runs past buffer " + std::to_string(buffer) + " (" + std::to_string(size) +
                   " bytes)");
  };
  for (size_t i = 0; i < meshes.size(); ++i) {
    const json& prims = meshes[i]["primitives"];
    for (size_t p = 0; p < prims.size(); ++p) {
      if (!prims[p].contains("indices")) continue;
      const std::string pe = idx("mesh", i) + " primitive " + std::to_string(p);
      const uint64_t a = prims[p]["indices"].get<uint64_t>();
      if (a >= accessors.size())
        fail(pe + " indices", "accessor " + std::to_string(a) + " does not exist (the file has " +
                                  std::to_string(accessors.size()) + ")");
      if (!accessors[a].contains("bufferView"))
        fail(pe + " indices (accessor " + std::to_string(a) + ")",
             "has no bufferView (index accessors made only of sparse data are not supported)");
      checkView(accessors[a]["bufferView"].get<uint64_t>(), idx("accessor", a));
    }
  }
  for (size_t i = 0; i < images.size(); ++i)
    if (imageSources_[i].bufferView >= 0)
      checkView(uint64_t(imageSources_[i].bufferView), idx("image", i));

  const json& materials = arrayMember(j_, "materials", "JSON");
  for (size_t i = 0; i < materials.size(); ++i) {
    const std::string el = idx("material", i);
    const json& mat = materials[i];
    checkStringProp(mat, "name", el, false);
    checkObjectProp(mat, "pbrMetallicRoughness", el, false);
    if (mat.contains("pbrMetallicRoughness")) {
      const json& pbr = mat["pbrMetallicRoughness"];
      checkNumberArrayProp(pbr, "baseColorFactor", el, 4);
      checkNumberProp(pbr, "metallicFactor", el, false);
      checkNumberProp(pbr, "roughnessFactor", el, false);
      checkTextureInfo(pbr, "baseColorTexture", el, nullptr);
      checkTextureInfo(pbr, "metallicRoughnessTexture", el, nullptr);
    }
    checkTextureInfo(mat, "normalTexture", el, "scale");
    checkTextureInfo(mat, "occlusionTexture", el, "strength");
    checkTextureInfo(mat, "emissiveTexture", el, nullptr);
    checkNumberArrayProp(mat, "emissiveFactor", el, 3);
    checkStringProp(mat, "alphaMode", el, false);
    checkNumberProp(mat, "alphaCutoff", el, false);
    checkBoolProp(mat, "doubleSided", el);
    checkObjectProp(mat, "extensions", el, false);
    if (mat.contains("extensions")) {
      const auto es = mat["extensions"].find("KHR_materials_emissive_strength");
      if (es != mat["extensions"].end()) {
        needObject(*es, el + " KHR_materials_emissive_strength");
        checkNumberProp(*es, "emissiveStrength", el + " KHR_materials_emissive_strength", false);
      }
    }
  }
}

std::string uriProblem(const std::string& uri) {
  if (uri.empty()) return "empty URI";
  size_t i = 0;
  if (std::isalpha(static_cast<unsigned char>(uri[0]))) {
    while (i < uri.size() && (std::isalnum(static_cast<unsigned char>(uri[i])) || uri[i] == '+' ||
                              uri[i] == '-' || uri[i] == '.'))
      ++i;
    if (i < uri.size() && uri[i] == ':')
      return "URI '" + uri.substr(0, 80) + "' has the scheme '" + uri.substr(0, i) +
             "': only relative file paths and data: URIs are supported";
  }
  if (uri[0] == '/')
    return "URI '" + uri + "' is an absolute path: only relative paths are supported";
  if (percentDecode(uri).find('\0') != std::string::npos) return "URI contains a NUL character";
  return "";
}

void Loader::checkBuffersAndRegister() {
  const json& buffers = arrayMember(j_, "buffers", "JSON");
  static const char* tinygltfDataPrefixes[] = {"data:application/octet-stream;base64,",
                                               "data:application/gltf-buffer;base64,",
                                               "data:image/jpeg;base64,",
                                               "data:image/png;base64,",
                                               "data:image/bmp;base64,",
                                               "data:image/gif;base64,",
                                               "data:text/plain;base64,"};
  for (size_t i = 0; i < buffers.size(); ++i) {
    const std::string el = idx("buffer", i);
    const uint64_t byteLength = buffers[i]["byteLength"].get<uint64_t>();
    if (!buffers[i].contains("uri")) {
      if (!glb_) fail(el, "has no uri (only a GLB's buffer 0 may omit it)");
      if (i != 0) fail(el, "has no uri (only buffer 0 may use the GLB's BIN chunk)");
      if (!hasBin_) fail(el, "has no uri and the GLB has no BIN chunk");
      if (byteLength > binLen_)
        fail(el, "byteLength " + std::to_string(byteLength) +
                     " is larger than the GLB's BIN chunk (" + std::to_string(binLen_) + " bytes)");
      continue;
    }
    const std::string uri = buffers[i]["uri"].get<std::string>();
    if (isDataUri(uri)) {
      bool accepted = false;
      for (const char* p : tinygltfDataPrefixes) accepted = accepted || uri.rfind(p, 0) == 0;
      if (!accepted)
        fail(el, "data: URI '" + shortUri(uri) +
                     "' is not supported for buffers (use application/octet-stream or "
                     "application/gltf-buffer with base64)");
      std::vector<uint8_t> data;
      std::string mime, err;
      if (!decodeDataUri(uri, data, mime, err)) fail(el, err);
      if (data.size() != byteLength)
        fail(el, "data: URI holds " + std::to_string(data.size()) + " bytes but byteLength is " +
                     std::to_string(byteLength));
      continue;
    }
    const std::string problem = uriProblem(uri);
    if (!problem.empty()) fail(el, problem);
    const std::string real = tinygltfJoinPath(baseDir_, percentDecode(uri));
    uint64_t size = 0;
    std::string err;
    if (!statRegular(real, size, err)) fail(el, "cannot read '" + uri + "' (" + real + "): " + err);
    if (size < byteLength)
      fail(el, "'" + uri + "' has " + std::to_string(size) + " bytes but byteLength is " +
                   std::to_string(byteLength));
    if (byteLength > kMaxFileBytes) fail(el, "byteLength is too large");
    const std::string tinyPath = tinygltfJoinPath(baseDir_, tinygltfUrlDecode(uri));
    auto [it, inserted] = registry_.files.emplace(tinyPath, std::make_pair(real, byteLength));
    if (!inserted && (it->second.first != real || it->second.second != byteLength))
      fail(el, "'" + uri + "' is also used by another buffer with a different byteLength");
  }
}

// ---------------------------------------------------------------------------------------------
// Step 2

void Loader::runTinygltf() {
  tinygltf::TinyGLTF loader;
  tinygltf::FsCallbacks fs{};
  fs.FileExists = &fsFileExists;
  fs.ExpandFilePath = &fsExpandFilePath;
  fs.ReadWholeFile = &fsReadWholeFile;
  fs.WriteWholeFile = &fsWriteWholeFile;
  fs.user_data = &registry_;
  loader.SetFsCallbacks(fs);
  loader.SetImageLoader(&noImageDecode, nullptr);
  std::string err, warn;
  bool ok = false;
  try {
    if (glb_)
      ok = loader.LoadBinaryFromMemory(&m_, &err, &warn, bytes_.data(), unsigned(glbLength_),
                                       baseDir_);
    else
      ok =
          loader.LoadASCIIFromString(&m_, &err, &warn, reinterpret_cast<const char*>(bytes_.data()),
                                     unsigned(bytes_.size()), baseDir_);
  } catch (const std::bad_alloc&) {
    fail("glTF", "out of memory while parsing");
  } catch (const std::exception& e) {
    fail("glTF", std::string("tinygltf failed: ") + e.what());
  }
  if (!ok) {
    while (!err.empty() && err.back() == '\n') err.pop_back();
    fail("glTF", "tinygltf: " + (err.empty() ? std::string("parse failed") : err));
  }
  // tinygltf's warnings are about image files it was not allowed to read (we decode them
  // ourselves) and things checked here anyway: they are not passed on.
  auto same = [&](const char* key, size_t n) {
    const size_t expected = arrayMember(j_, key, "JSON").size();
    if (expected != n)
      fail("glTF", std::string("tinygltf read ") + std::to_string(n) + " " + key + " of " +
                       std::to_string(expected));
  };
  same("accessors", m_.accessors.size());
  same("buffers", m_.buffers.size());
  same("bufferViews", m_.bufferViews.size());
  same("cameras", m_.cameras.size());
  same("images", m_.images.size());
  same("materials", m_.materials.size());
  same("meshes", m_.meshes.size());
  same("nodes", m_.nodes.size());
  same("samplers", m_.samplers.size());
  same("scenes", m_.scenes.size());
  same("textures", m_.textures.size());
  uint64_t input = bytes_.size();
  for (const auto& b : m_.buffers) input += b.data.size();
  budget_ = (uint64_t(256) << 20) + 32 * input;
}

// ---------------------------------------------------------------------------------------------
// Step 3: validation of the model

void Loader::validateBufferViews() {
  for (size_t i = 0; i < m_.bufferViews.size(); ++i) {
    const auto& v = m_.bufferViews[i];
    const std::string el = idx("bufferView", i);
    if (v.buffer < 0 || size_t(v.buffer) >= m_.buffers.size())
      fail(el, "buffer " + std::to_string(v.buffer) + " does not exist");
    const uint64_t size = m_.buffers[size_t(v.buffer)].data.size();
    if (v.byteLength < 1) fail(el, "byteLength must be at least 1");
    if (uint64_t(v.byteOffset) > size || uint64_t(v.byteLength) > size - uint64_t(v.byteOffset))
      fail(el, "byteOffset " + std::to_string(v.byteOffset) + " + byteLength " +
                   std::to_string(v.byteLength) + " runs past buffer " + std::to_string(v.buffer) +
                   " (" + std::to_string(size) + " bytes)");
    if (v.byteStride != 0 && (v.byteStride < 4 || v.byteStride > 252 || v.byteStride % 4 != 0))
      fail(el, "byteStride " + std::to_string(v.byteStride) + " is not a multiple of 4 in 4..252");
  }
}

const char* componentName(int type) {
  switch (type) {
    case kByte:
      return "BYTE";
    case kUByte:
      return "UNSIGNED_BYTE";
    case kShort:
      return "SHORT";
    case kUShort:
      return "UNSIGNED_SHORT";
    case kUInt:
      return "UNSIGNED_INT";
    case kFloat:
      return "FLOAT";
    default:
      return "invalid";
  }
}

const char* typeName(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return "SCALAR";
    case TINYGLTF_TYPE_VEC2:
      return "VEC2";
    case TINYGLTF_TYPE_VEC3:
      return "VEC3";
    case TINYGLTF_TYPE_VEC4:
      return "VEC4";
    case TINYGLTF_TYPE_MAT2:
      return "MAT2";
    case TINYGLTF_TYPE_MAT3:
      return "MAT3";
    case TINYGLTF_TYPE_MAT4:
      return "MAT4";
    default:
      return "invalid";
  }
}

void Loader::validateAccessors() {
  acc_.resize(m_.accessors.size());
  for (size_t i = 0; i < m_.accessors.size(); ++i) {
    const auto& a = m_.accessors[i];
    const std::string el = idx("accessor", i);
    AccessorInfo& info = acc_[i];
    info.componentType = a.componentType;
    info.compSize = size_t(componentSize(a.componentType));
    if (info.compSize == 0)
      fail(el, "componentType " + std::to_string(a.componentType) + " is not valid in glTF 2.0");
    int columns = 1, rows = 0;
    switch (a.type) {
      case TINYGLTF_TYPE_SCALAR:
        rows = 1;
        break;
      case TINYGLTF_TYPE_VEC2:
        rows = 2;
        break;
      case TINYGLTF_TYPE_VEC3:
        rows = 3;
        break;
      case TINYGLTF_TYPE_VEC4:
        rows = 4;
        break;
      case TINYGLTF_TYPE_MAT2:
        rows = columns = 2;
        break;
      case TINYGLTF_TYPE_MAT3:
        rows = columns = 3;
        break;
      case TINYGLTF_TYPE_MAT4:
        rows = columns = 4;
        break;
      default:
        fail(el, "type " + std::to_string(a.type) + " is not valid");
    }
    info.type = a.type;
    info.components = rows * columns;
    info.normalized = a.normalized;
    if (a.normalized && (a.componentType == kFloat || a.componentType == kUInt))
      fail(el, std::string("normalized is true for ") + componentName(a.componentType) +
                   " components (only byte and short types may be normalized)");
    // Matrix columns start on 4-byte boundaries.
    size_t columnBytes = size_t(rows) * info.compSize;
    if (columns > 1) columnBytes = (columnBytes + 3) / 4 * 4;
    info.elemSize = columnBytes * size_t(columns);
    info.count = a.count;
    if (a.count > (size_t(1) << 40)) fail(el, "count " + std::to_string(a.count) + " is absurd");
    if (a.bufferView >= 0) {
      if (size_t(a.bufferView) >= m_.bufferViews.size())
        fail(el, "bufferView " + std::to_string(a.bufferView) + " does not exist (the file has " +
                     std::to_string(m_.bufferViews.size()) + ")");
      const auto& v = m_.bufferViews[size_t(a.bufferView)];
      info.stride = v.byteStride ? v.byteStride : info.elemSize;
      if (v.byteStride && v.byteStride < info.elemSize)
        fail(el, "bufferView " + std::to_string(a.bufferView) + "'s byteStride " +
                     std::to_string(v.byteStride) + " is smaller than the element size " +
                     std::to_string(info.elemSize));
      if (a.count > 0) {
        const unsigned __int128 end = (unsigned __int128)a.byteOffset +
                                      (unsigned __int128)info.stride * (a.count - 1) +
                                      info.elemSize;
        if (end > v.byteLength)
          fail(el, "count " + std::to_string(a.count) + " runs past bufferView " +
                       std::to_string(a.bufferView) + " (byteOffset " +
                       std::to_string(a.byteOffset) + ", stride " + std::to_string(info.stride) +
                       ", element " + std::to_string(info.elemSize) + " bytes; the view has " +
                       std::to_string(v.byteLength) + ")");
      } else if (a.byteOffset > v.byteLength) {
        fail(el, "byteOffset runs past bufferView " + std::to_string(a.bufferView));
      }
      if ((v.byteOffset + a.byteOffset) % info.compSize != 0 || info.stride % info.compSize != 0)
        note("accessors whose data is not aligned to their component size (read anyway)");
      info.base = m_.buffers[size_t(v.buffer)].data.data() + v.byteOffset + a.byteOffset;
    }
    if (a.sparse.isSparse) validateSparse(i, a, info);
  }
}

void Loader::validateSparse(size_t i, const tinygltf::Accessor& a, AccessorInfo& info) {
  const std::string el = idx("accessor", i) + " sparse";
  const auto& s = a.sparse;
  if (s.count < 1 || size_t(s.count) > a.count)
    fail(el, "count " + std::to_string(s.count) + " is not in 1.." + std::to_string(a.count));
  const int it = s.indices.componentType;
  if (it != kUByte && it != kUShort && it != kUInt)
    fail(el, "indices componentType " + std::to_string(it) + " is not an unsigned integer type");
  auto range = [&](int view, int offset, uint64_t bytes, const char* what) -> const uint8_t* {
    if (view < 0 || size_t(view) >= m_.bufferViews.size())
      fail(el, std::string(what) + " bufferView " + std::to_string(view) + " does not exist");
    if (offset < 0) fail(el, std::string(what) + " byteOffset is negative");
    const auto& v = m_.bufferViews[size_t(view)];
    if (uint64_t(offset) + bytes > v.byteLength)
      fail(el, std::string(what) + ": " + std::to_string(s.count) +
                   " entries run past bufferView " + std::to_string(view) + " (" +
                   std::to_string(v.byteLength) + " bytes)");
    return m_.buffers[size_t(v.buffer)].data.data() + v.byteOffset + size_t(offset);
  };
  info.sparseCount = size_t(s.count);
  info.sparseIndexType = it;
  info.sparseIndices = range(s.indices.bufferView, s.indices.byteOffset,
                             uint64_t(s.count) * uint64_t(componentSize(it)), "indices");
  info.sparseValues =
      range(s.values.bufferView, s.values.byteOffset, uint64_t(s.count) * info.elemSize, "values");
  uint64_t previous = 0;
  bool increasing = true;
  for (size_t k = 0; k < info.sparseCount; ++k) {
    const uint8_t* p = info.sparseIndices + k * size_t(componentSize(it));
    const uint64_t v = it == kUByte ? *p : it == kUShort ? le16(p) : le32(p);
    if (v >= a.count)
      fail(el, "index " + std::to_string(v) + " (entry " + std::to_string(k) +
                   ") is not below the accessor's count " + std::to_string(a.count));
    if (k > 0 && v <= previous) increasing = false;
    previous = v;
  }
  if (!increasing) note("sparse accessors whose indices do not strictly increase");
}

bool validFilter(int v, bool min) {
  return v == -1 || v == 9728 || v == 9729 || (min && v >= 9984 && v <= 9987);
}

void Loader::convertSamplersTexturesImages() {
  samplers_.resize(m_.samplers.size());
  for (size_t i = 0; i < m_.samplers.size(); ++i) {
    const auto& s = m_.samplers[i];
    const std::string el = idx("sampler", i);
    if (!validFilter(s.magFilter, false))
      fail(el, "magFilter " + std::to_string(s.magFilter) + " is not NEAREST or LINEAR");
    if (!validFilter(s.minFilter, true))
      fail(el, "minFilter " + std::to_string(s.minFilter) + " is not a valid filter");
    for (int w : {s.wrapS, s.wrapT})
      if (w != 33071 && w != 33648 && w != 10497)
        fail(el,
             "wrap mode " + std::to_string(w) + " is not CLAMP_TO_EDGE, MIRRORED_REPEAT or REPEAT");
    samplers_[i] = Sampler{s.magFilter, s.minFilter, s.wrapS, s.wrapT};
  }
  for (size_t i = 0; i < m_.textures.size(); ++i) {
    const auto& t = m_.textures[i];
    const std::string el = idx("texture", i);
    if (t.sampler < -1 || t.sampler >= int(m_.samplers.size()))
      fail(el, "sampler " + std::to_string(t.sampler) + " does not exist");
    if (t.source < -1 || t.source >= int(m_.images.size()))
      fail(el, "source image " + std::to_string(t.source) + " does not exist (the file has " +
                   std::to_string(m_.images.size()) + " images)");
  }
  out_.images.resize(imageSources_.size());
  for (size_t i = 0; i < imageSources_.size(); ++i) {
    const ImageSource& s = imageSources_[i];
    const std::string el = idx("image", i);
    out_.images[i].name = s.name;
    out_.images[i].uri = shortUri(s.uri);
    if (s.bufferView >= 0) {
      if (size_t(s.bufferView) >= m_.bufferViews.size())
        fail(el, "bufferView " + std::to_string(s.bufferView) + " does not exist");
    } else if (!isDataUri(s.uri)) {
      const std::string problem = uriProblem(s.uri);
      if (!problem.empty()) fail(el, problem);
    }
  }
}

TextureRef Loader::textureRef(int index, int texCoord, double scale,
                              const tinygltf::ExtensionMap& ext, const std::string& el) {
  TextureRef r;
  if (index < 0) return r;
  if (size_t(index) >= m_.textures.size())
    fail(el, "texture " + std::to_string(index) + " does not exist (the file has " +
                 std::to_string(m_.textures.size()) + ")");
  const auto& t = m_.textures[size_t(index)];
  if (t.source < 0) {
    warn(el, "texture " + std::to_string(index) +
                 " has no image in a supported format (its source is an extension): ignored");
    return r;
  }
  r.image = t.source;
  if (t.sampler >= 0) r.sampler = samplers_[size_t(t.sampler)];
  if (texCoord < 0) fail(el, "texCoord " + std::to_string(texCoord) + " is negative");
  r.texCoord = texCoord;
  r.scale = float(scale);
  const auto tt = ext.find("KHR_texture_transform");
  if (tt != ext.end() && tt->second.IsObject()) {
    const tinygltf::Value& v = tt->second;
    TextureTransform x;
    auto vec2 = [&](const char* key, glm::vec2& outv) {
      if (!v.Has(key)) return;
      const tinygltf::Value& a = v.Get(key);
      if (!a.IsArray() || a.ArrayLen() != 2 || !a.Get(0).IsNumber() || !a.Get(1).IsNumber())
        fail(el + " KHR_texture_transform", std::string(key) + " is not 2 numbers");
      outv = glm::vec2(float(a.Get(0).GetNumberAsDouble()), float(a.Get(1).GetNumberAsDouble()));
    };
    vec2("offset", x.offset);
    vec2("scale", x.scale);
    if (v.Has("rotation")) {
      if (!v.Get("rotation").IsNumber())
        fail(el + " KHR_texture_transform", "rotation is not a number");
      x.rotation = float(v.Get("rotation").GetNumberAsDouble());
    }
    if (v.Has("texCoord")) {
      if (!v.Get("texCoord").IsInt() || v.Get("texCoord").GetNumberAsInt() < 0)
        fail(el + " KHR_texture_transform", "texCoord is not a non-negative integer");
      x.texCoord = v.Get("texCoord").GetNumberAsInt();
    }
    r.transform = x;
  }
  const int used = r.transform && r.transform->texCoord >= 0 ? r.transform->texCoord : r.texCoord;
  if (used > 1)
    warn(el,
         "uses TEXCOORD_" + std::to_string(used) + " (only TEXCOORD_0 and TEXCOORD_1 are loaded)");
  return r;
}

void Loader::convertMaterials() {
  out_.materials.resize(m_.materials.size());
  for (size_t i = 0; i < m_.materials.size(); ++i) {
    const auto& g = m_.materials[i];
    const std::string el = idx("material", i);
    Material& mat = out_.materials[i];
    mat.name = g.name;
    const auto& pbr = g.pbrMetallicRoughness;
    bool clamped = false;
    auto unit = [&](double v) {
      const float f = float(v);
      if (f < 0.0f || f > 1.0f) clamped = true;
      return std::clamp(f, 0.0f, 1.0f);
    };
    if (pbr.baseColorFactor.size() != 4) fail(el, "baseColorFactor does not have 4 numbers");
    for (int c = 0; c < 4; ++c) mat.baseColorFactor[c] = unit(pbr.baseColorFactor[size_t(c)]);
    mat.metallicFactor = unit(pbr.metallicFactor);
    mat.roughnessFactor = unit(pbr.roughnessFactor);
    if (g.emissiveFactor.size() == 3)
      for (int c = 0; c < 3; ++c) mat.emissiveFactor[c] = unit(g.emissiveFactor[size_t(c)]);
    else if (!g.emissiveFactor.empty())
      fail(el, "emissiveFactor does not have 3 numbers");
    if (clamped) warn(el, "factors outside 0..1 were clamped");
    mat.baseColorTexture =
        textureRef(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord, 1.0,
                   pbr.baseColorTexture.extensions, el + " baseColorTexture");
    mat.metallicRoughnessTexture =
        textureRef(pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord, 1.0,
                   pbr.metallicRoughnessTexture.extensions, el + " metallicRoughnessTexture");
    mat.normalTexture =
        textureRef(g.normalTexture.index, g.normalTexture.texCoord, g.normalTexture.scale,
                   g.normalTexture.extensions, el + " normalTexture");
    mat.occlusionTexture = textureRef(g.occlusionTexture.index, g.occlusionTexture.texCoord,
                                      g.occlusionTexture.strength, g.occlusionTexture.extensions,
                                      el + " occlusionTexture");
    mat.emissiveTexture = textureRef(g.emissiveTexture.index, g.emissiveTexture.texCoord, 1.0,
                                     g.emissiveTexture.extensions, el + " emissiveTexture");
    if (g.alphaMode == "OPAQUE")
      mat.alphaMode = AlphaMode::opaque;
    else if (g.alphaMode == "MASK")
      mat.alphaMode = AlphaMode::mask;
    else if (g.alphaMode == "BLEND")
      mat.alphaMode = AlphaMode::blend;
    else
      fail(el, "alphaMode \"" + g.alphaMode + "\" is not OPAQUE, MASK or BLEND");
    if (!(g.alphaCutoff >= 0.0)) fail(el, "alphaCutoff is negative");
    mat.alphaCutoff = float(g.alphaCutoff);
    mat.doubleSided = g.doubleSided;
    const auto es = g.extensions.find("KHR_materials_emissive_strength");
    if (es != g.extensions.end() && es->second.IsObject() && es->second.Has("emissiveStrength")) {
      const tinygltf::Value& v = es->second.Get("emissiveStrength");
      if (!v.IsNumber() || !(v.GetNumberAsDouble() >= 0.0))
        fail(el + " KHR_materials_emissive_strength", "emissiveStrength is not a number >= 0");
      mat.emissiveStrength = float(v.GetNumberAsDouble());
    }
  }
}

void Loader::convertCameras() {
  out_.cameras.resize(m_.cameras.size());
  for (size_t i = 0; i < m_.cameras.size(); ++i) {
    const auto& g = m_.cameras[i];
    const std::string el = idx("camera", i);
    Camera& c = out_.cameras[i];
    c.name = g.name;
    if (g.type == "perspective") {
      const auto& p = g.perspective;
      c.type = Camera::Type::perspective;
      if (!(p.yfov > 0.0) || !(p.yfov < 3.15))
        fail(el, "yfov " + std::to_string(p.yfov) + " is not in (0, pi)");
      if (!(p.znear > 0.0)) fail(el, "znear must be > 0");
      if (p.zfar != 0.0 && !(p.zfar > p.znear)) fail(el, "zfar must be greater than znear");
      if (p.aspectRatio < 0.0) fail(el, "aspectRatio is negative");
      c.yfov = float(p.yfov);
      c.znear = float(p.znear);
      c.zfar = float(p.zfar);
      c.aspectRatio = float(p.aspectRatio);
    } else if (g.type == "orthographic") {
      const auto& o = g.orthographic;
      c.type = Camera::Type::orthographic;
      if (o.xmag == 0.0 || o.ymag == 0.0) fail(el, "xmag and ymag must not be zero");
      if (o.znear < 0.0) fail(el, "znear is negative");
      if (!(o.zfar > o.znear)) fail(el, "zfar must be greater than znear");
      c.xmag = float(o.xmag);
      c.ymag = float(o.ymag);
      c.znear = float(o.znear);
      c.zfar = float(o.zfar);
    } else {
      fail(el, "type \"" + g.type + "\" is neither perspective nor orthographic");
    }
  }
}

void Loader::validateNodes() {
  const size_t n = m_.nodes.size();
  parent_.assign(n, -1);
  out_.nodes.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const auto& g = m_.nodes[i];
    const std::string el = idx("node", i);
    if (g.mesh < -1 || g.mesh >= int(m_.meshes.size()))
      fail(el, "mesh " + std::to_string(g.mesh) + " does not exist (the file has " +
                   std::to_string(m_.meshes.size()) + ")");
    if (g.camera < -1 || g.camera >= int(m_.cameras.size()))
      fail(el, "camera " + std::to_string(g.camera) + " does not exist (the file has " +
                   std::to_string(m_.cameras.size()) + ")");
    if (g.skin < -1 || g.skin >= int(m_.skins.size()))
      fail(el, "skin " + std::to_string(g.skin) + " does not exist");
    if (g.skin >= 0) note("skinned nodes (drawn in their bind pose; skins are not supported)");
    for (int c : g.children) {
      if (c < 0 || size_t(c) >= n)
        fail(el, "child " + std::to_string(c) + " does not exist (the file has " +
                     std::to_string(n) + " nodes)");
      if (size_t(c) == i) fail(el, "node hierarchy has a cycle (the node is its own child)");
      if (parent_[size_t(c)] == int(i)) fail(el, "lists child " + std::to_string(c) + " twice");
      if (parent_[size_t(c)] != -1)
        fail(idx("node", size_t(c)), "has two parents (nodes " +
                                         std::to_string(parent_[size_t(c)]) + " and " +
                                         std::to_string(i) + ")");
      parent_[size_t(c)] = int(i);
    }
    if (!g.matrix.empty() && g.matrix.size() != 16) fail(el, "matrix does not have 16 numbers");
    if (!g.translation.empty() && g.translation.size() != 3)
      fail(el, "translation does not have 3 numbers");
    if (!g.rotation.empty() && g.rotation.size() != 4) fail(el, "rotation does not have 4 numbers");
    if (!g.scale.empty() && g.scale.size() != 3) fail(el, "scale does not have 3 numbers");
    Node& out = out_.nodes[i];
    out.name = g.name;
    out.mesh = g.mesh;
    out.camera = g.camera;
    out.children = g.children;
    if (g.matrix.size() == 16) {
      if (!g.translation.empty() || !g.rotation.empty() || !g.scale.empty())
        warn(el, "has both a matrix and TRS properties: the matrix is used");
      float f[16];
      for (int k = 0; k < 16; ++k) f[k] = float(g.matrix[size_t(k)]);
      out.local = glm::make_mat4(f);
    } else {
      glm::mat4 t(1), r(1), s(1);
      if (g.translation.size() == 3)
        t = glm::translate(glm::mat4(1), glm::vec3(float(g.translation[0]), float(g.translation[1]),
                                                   float(g.translation[2])));
      if (g.rotation.size() == 4) {
        const double x = g.rotation[0], y = g.rotation[1], z = g.rotation[2], w = g.rotation[3];
        const double len = std::sqrt(x * x + y * y + z * z + w * w);
        if (!(len > 1e-6) || !std::isfinite(len))
          fail(el, "rotation is not a unit quaternion (length " + std::to_string(len) + ")");
        if (std::abs(len - 1.0) > 1e-3)
          warn(el, "rotation quaternion is not unit length: normalized");
        const glm::quat q(float(w / len), float(x / len), float(y / len), float(z / len));
        r = glm::mat4_cast(q);
      }
      if (g.scale.size() == 3)
        s = glm::scale(glm::mat4(1),
                       glm::vec3(float(g.scale[0]), float(g.scale[1]), float(g.scale[2])));
      out.local = t * r * s;
    }
  }
  // Cycles: every node has at most one parent, so a cycle is a parent chain that loops.
  std::vector<uint8_t> state(n, 0);  // 0 unvisited, 1 on the current chain, 2 done
  for (size_t start = 0; start < n; ++start) {
    if (state[start]) continue;
    std::vector<size_t> chain;
    size_t cur = start;
    while (true) {
      if (state[cur] == 2) break;
      if (state[cur] == 1) {
        // cur is on the cycle; list it from its smallest node, parent -> child.
        std::vector<size_t> cycle{cur};
        for (size_t p = size_t(parent_[cur]); p != cur; p = size_t(parent_[p])) cycle.push_back(p);
        std::reverse(cycle.begin(), cycle.end());
        const auto mn = std::min_element(cycle.begin(), cycle.end());
        std::rotate(cycle.begin(), mn, cycle.end());
        std::string path;
        for (size_t c : cycle) path += std::to_string(c) + " -> ";
        path += std::to_string(cycle.front());
        fail(idx("node", cycle.front()), "node hierarchy has a cycle (" + path + ")");
      }
      state[cur] = 1;
      chain.push_back(cur);
      if (parent_[cur] < 0) break;
      cur = size_t(parent_[cur]);
    }
    for (size_t c : chain) state[c] = 2;
  }
}

void Loader::validateScenes() {
  for (size_t s = 0; s < m_.scenes.size(); ++s) {
    const std::string el = idx("scene", s);
    std::set<int> seen;
    for (int r : m_.scenes[s].nodes) {
      if (r < 0 || size_t(r) >= m_.nodes.size())
        fail(el, "node " + std::to_string(r) + " does not exist (the file has " +
                     std::to_string(m_.nodes.size()) + " nodes)");
      if (parent_[size_t(r)] >= 0)
        fail(el, "node " + std::to_string(r) + " is not a root node (it is a child of node " +
                     std::to_string(parent_[size_t(r)]) + ")");
      if (!seen.insert(r).second) fail(el, "lists node " + std::to_string(r) + " twice");
    }
  }
  if (m_.defaultScene >= int(m_.scenes.size()))
    fail("scene", "scene " + std::to_string(m_.defaultScene) + " does not exist (the file has " +
                      std::to_string(m_.scenes.size()) + " scenes)");
}

// ---------------------------------------------------------------------------------------------
// Data

float readComponent(const uint8_t* p, int type, bool normalized) {
  switch (type) {
    case kByte: {
      const int8_t v = int8_t(p[0]);
      return normalized ? std::max(float(v) / 127.0f, -1.0f) : float(v);
    }
    case kUByte:
      return normalized ? float(p[0]) / 255.0f : float(p[0]);
    case kShort: {
      const int16_t v = int16_t(le16(p));
      return normalized ? std::max(float(v) / 32767.0f, -1.0f) : float(v);
    }
    case kUShort:
      return normalized ? float(le16(p)) / 65535.0f : float(le16(p));
    case kUInt:
      return float(le32(p));
    case kFloat: {
      const uint32_t bits = le32(p);
      float f;
      std::memcpy(&f, &bits, 4);
      return f;
    }
    default:
      return 0.0f;
  }
}

template <class V>
std::vector<V> Loader::readVectors(int index, const std::string& el) {
  const AccessorInfo& a = accessor(index, el);
  constexpr int n = V::length();
  if (a.components != n) fail(el, "accessor " + std::to_string(index) + " has the wrong type");
  charge(uint64_t(a.count) * sizeof(V), el);
  std::vector<V> out(a.count, V(0));
  if (a.base)
    for (size_t i = 0; i < a.count; ++i) {
      const uint8_t* e = a.base + i * a.stride;
      for (int c = 0; c < n; ++c)
        out[i][c] = readComponent(e + size_t(c) * a.compSize, a.componentType, a.normalized);
    }
  const size_t isz = size_t(componentSize(a.sparseIndexType));
  for (size_t k = 0; k < a.sparseCount; ++k) {
    const uint8_t* p = a.sparseIndices + k * isz;
    const size_t target = a.sparseIndexType == kUByte    ? *p
                          : a.sparseIndexType == kUShort ? le16(p)
                                                         : le32(p);
    const uint8_t* e = a.sparseValues + k * a.elemSize;
    for (int c = 0; c < n; ++c)
      out[target][c] = readComponent(e + size_t(c) * a.compSize, a.componentType, a.normalized);
  }
  return out;
}

std::vector<uint32_t> Loader::readIndices(int index, const std::string& el) {
  const AccessorInfo& a = accessor(index, el);
  charge(uint64_t(a.count) * 4, el);
  std::vector<uint32_t> out(a.count, 0);
  auto get = [&](const uint8_t* p) -> uint32_t {
    return a.componentType == kUByte ? *p : a.componentType == kUShort ? le16(p) : le32(p);
  };
  if (a.base)
    for (size_t i = 0; i < a.count; ++i) out[i] = get(a.base + i * a.stride);
  const size_t isz = size_t(componentSize(a.sparseIndexType));
  for (size_t k = 0; k < a.sparseCount; ++k) {
    const uint8_t* p = a.sparseIndices + k * isz;
    const size_t target = a.sparseIndexType == kUByte    ? *p
                          : a.sparseIndexType == kUShort ? le16(p)
                                                         : le32(p);
    out[target] = get(a.sparseValues + k * a.elemSize);
  }
  return out;
}

/// Component types the glTF spec (and KHR_mesh_quantization, when the file uses it) allows.
void Loader::checkAttribute(const std::string& name, int index, const std::string& el) {
  const AccessorInfo& a = accessor(index, el + " " + name);
  const std::string ae = el + " " + name + " (accessor " + std::to_string(index) + ")";
  const int ct = a.componentType;
  const bool q = quantization_;
  auto need = [&](bool ok, const char* expected) {
    if (!ok)
      fail(ae, std::string(typeName(a.type)) + " " + componentName(ct) +
                   (a.normalized ? " normalized" : "") + " is not allowed; expected " + expected);
  };
  if (name == "POSITION") {
    need(a.type == TINYGLTF_TYPE_VEC3, "VEC3");
    need(ct == kFloat || (q && ct != kUInt),
         q ? "FLOAT or (quantized) integer VEC3" : "FLOAT VEC3");
  } else if (name == "NORMAL") {
    need(a.type == TINYGLTF_TYPE_VEC3, "VEC3");
    need(ct == kFloat || (q && a.normalized && (ct == kByte || ct == kShort)),
         q ? "FLOAT or normalized BYTE/SHORT" : "FLOAT");
  } else if (name == "TANGENT") {
    need(a.type == TINYGLTF_TYPE_VEC4, "VEC4");
    need(ct == kFloat || (q && a.normalized && (ct == kByte || ct == kShort)),
         q ? "FLOAT or normalized BYTE/SHORT" : "FLOAT");
  } else if (name.rfind("TEXCOORD_", 0) == 0) {
    need(a.type == TINYGLTF_TYPE_VEC2, "VEC2");
    need(ct == kFloat || (a.normalized && (ct == kUByte || ct == kUShort)) || (q && ct != kUInt),
         "FLOAT or normalized UNSIGNED_BYTE/UNSIGNED_SHORT");
  } else if (name.rfind("COLOR_", 0) == 0) {
    need(a.type == TINYGLTF_TYPE_VEC3 || a.type == TINYGLTF_TYPE_VEC4, "VEC3 or VEC4");
    need(ct == kFloat || (a.normalized && (ct == kUByte || ct == kUShort)),
         "FLOAT or normalized UNSIGNED_BYTE/UNSIGNED_SHORT");
  }
}

bool Loader::convertPrimitive(const tinygltf::Primitive& p, const std::string& el, Primitive& out) {
  const int mode = p.mode < 0 ? 4 : p.mode;
  if (mode > 6) fail(el, "mode " + std::to_string(p.mode) + " is not a valid primitive mode");
  for (const auto& [name, index] : p.attributes) accessor(index, el + " " + name);
  for (size_t t = 0; t < p.targets.size(); ++t)
    for (const auto& [name, index] : p.targets[t])
      accessor(index, el + " target " + std::to_string(t) + " " + name);
  if (p.indices >= 0) {
    const AccessorInfo& a = accessor(p.indices, el + " indices");
    const std::string ie = el + " indices (accessor " + std::to_string(p.indices) + ")";
    if (a.type != TINYGLTF_TYPE_SCALAR)
      fail(ie, std::string("type ") + typeName(a.type) + " is not SCALAR");
    if (a.componentType != kUByte && a.componentType != kUShort && a.componentType != kUInt)
      fail(ie, std::string("componentType ") + componentName(a.componentType) +
                   " is not UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
    if (a.normalized) fail(ie, "indices must not be normalized");
  }
  if (p.material < -1 || p.material >= int(m_.materials.size()))
    fail(el, "material " + std::to_string(p.material) + " does not exist (the file has " +
                 std::to_string(m_.materials.size()) + ")");
  if (mode <= 3) {
    warn(el, std::string(mode == 0 ? "points" : "lines") + " primitive (mode " +
                 std::to_string(mode) + ") skipped: only triangles are drawn");
    return false;
  }
  const auto pos = p.attributes.find("POSITION");
  if (pos == p.attributes.end()) {
    warn(el, "has no POSITION attribute: skipped");
    return false;
  }
  const size_t vertices = accessor(pos->second, el).count;
  if (vertices > std::numeric_limits<uint32_t>::max()) fail(el, "has more than 2^32-1 vertices");
  for (const auto& [name, index] : p.attributes) {
    if (accessor(index, el).count != vertices)
      fail(el + " " + name, "accessor " + std::to_string(index) + " has " +
                                std::to_string(accessor(index, el).count) +
                                " elements but POSITION has " + std::to_string(vertices));
    checkAttribute(name, index, el);
  }
  if (!p.targets.empty()) note("morph targets (ignored: meshes are drawn without them)");

  out.originalMode = mode;
  out.material = p.material;
  out.positions = readVectors<glm::vec3>(pos->second, el + " POSITION");
  size_t bad = 0;
  for (const glm::vec3& v : out.positions)
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) ++bad;
  if (bad)
    warn(el, std::to_string(bad) +
                 " POSITION values are NaN or infinite (kept; the triangles using "
                 "them should be dropped)");
  for (const auto& [name, index] : p.attributes) {
    const std::string ae = el + " " + name;
    if (name == "POSITION") continue;
    if (name == "NORMAL")
      out.normals = readVectors<glm::vec3>(index, ae);
    else if (name == "TANGENT")
      out.tangents = readVectors<glm::vec4>(index, ae);
    else if (name == "TEXCOORD_0")
      out.texcoords[0] = readVectors<glm::vec2>(index, ae);
    else if (name == "TEXCOORD_1")
      out.texcoords[1] = readVectors<glm::vec2>(index, ae);
    else if (name == "COLOR_0") {
      if (accessor(index, ae).components == 3) {
        const auto rgb = readVectors<glm::vec3>(index, ae);
        charge(uint64_t(rgb.size()) * sizeof(glm::vec4), ae);
        out.colors.resize(rgb.size());
        for (size_t i = 0; i < rgb.size(); ++i) out.colors[i] = glm::vec4(rgb[i], 1.0f);
      } else {
        out.colors = readVectors<glm::vec4>(index, ae);
      }
    } else {
      note("attribute " + name + " (not loaded)");
    }
  }

  std::vector<uint32_t> src;
  if (p.indices >= 0) {
    src = readIndices(p.indices, el + " indices");
    const std::string ie = el + " indices (accessor " + std::to_string(p.indices) + ")";
    // The all-ones value of the index type is the primitive-restart value, which glTF forbids
    // (the validator's ACCESSOR_INDEX_PRIMITIVE_RESTART); where it is a valid vertex index it is
    // drawn as one, as a GPU with primitive restart off would.
    const int ct = m_.accessors[size_t(p.indices)].componentType;
    const uint32_t restart = ct == kUByte ? 0xFFu : ct == kUShort ? 0xFFFFu : 0xFFFFFFFFu;
    size_t restarts = 0, firstRestart = 0;
    for (size_t i = 0; i < src.size(); ++i) {
      if (src[i] == restart && restarts++ == 0) firstRestart = i;
      if (src[i] >= vertices)
        fail(ie, "index " + std::to_string(src[i]) + " at position " + std::to_string(i) +
                     " is past the vertex count " + std::to_string(vertices) +
                     (src[i] == restart ? " (it is also the primitive-restart value, which glTF "
                                          "does not allow in indices)"
                                        : ""));
    }
    if (restarts)
      warn(ie, std::to_string(restarts) + " index value(s) equal the primitive-restart value " +
                   std::to_string(restart) + " (first at position " + std::to_string(firstRestart) +
                   "), which glTF does not allow in indices; drawn as vertex " +
                   std::to_string(restart));
  } else {
    charge(uint64_t(vertices) * 4, el);
    src.resize(vertices);
    for (size_t i = 0; i < vertices; ++i) src[i] = uint32_t(i);
  }
  const size_t n = src.size();
  if (mode == 4) {
    if (n % 3 != 0)
      warn(el, std::to_string(n % 3) + " trailing indices of an incomplete triangle ignored");
    src.resize(n - n % 3);
    out.indices = std::move(src);
  } else {
    const size_t tris = n >= 3 ? n - 2 : 0;
    charge(uint64_t(tris) * 12, el);
    out.indices.reserve(tris * 3);
    for (size_t i = 0; i < tris; ++i) {
      if (mode == 5) {  // strip: GL order, odd triangles (i+1, i, i+2)
        if (i % 2 == 0)
          out.indices.insert(out.indices.end(), {src[i], src[i + 1], src[i + 2]});
        else
          out.indices.insert(out.indices.end(), {src[i + 1], src[i], src[i + 2]});
      } else {  // fan: (0, i+1, i+2)
        out.indices.insert(out.indices.end(), {src[0], src[i + 1], src[i + 2]});
      }
    }
  }
  return true;
}

void Loader::convertMeshes() {
  out_.meshes.resize(m_.meshes.size());
  for (size_t mi = 0; mi < m_.meshes.size(); ++mi) {
    const auto& g = m_.meshes[mi];
    Mesh& mesh = out_.meshes[mi];
    mesh.name = g.name;
    if (g.primitives.empty()) fail(idx("mesh", mi), "has no primitives");
    for (size_t pi = 0; pi < g.primitives.size(); ++pi) {
      Primitive prim;
      if (convertPrimitive(g.primitives[pi], idx("mesh", mi) + " primitive " + std::to_string(pi),
                           prim))
        mesh.primitives.push_back(std::move(prim));
    }
  }
}

void Loader::computeTransforms() {
  // Depth-first from every parentless node (all nodes are reachable: there are no cycles).
  std::vector<size_t> stack;
  for (size_t i = 0; i < out_.nodes.size(); ++i) {
    if (parent_[i] >= 0) continue;
    out_.nodes[i].world = out_.nodes[i].local;
    stack.push_back(i);
    while (!stack.empty()) {
      const size_t n = stack.back();
      stack.pop_back();
      for (int c : out_.nodes[n].children) {
        out_.nodes[size_t(c)].world = out_.nodes[n].world * out_.nodes[size_t(c)].local;
        stack.push_back(size_t(c));
      }
    }
  }
}

void Loader::buildDraws() {
  std::vector<int> roots;
  if (m_.defaultScene >= 0)
    roots = m_.scenes[size_t(m_.defaultScene)].nodes;
  else if (!m_.scenes.empty())
    roots = m_.scenes[0].nodes;
  else
    for (size_t i = 0; i < out_.nodes.size(); ++i)
      if (parent_[i] < 0) roots.push_back(int(i));
  std::vector<int> stack(roots.rbegin(), roots.rend());
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    const Node& node = out_.nodes[size_t(n)];
    if (node.mesh >= 0) {
      const Mesh& mesh = out_.meshes[size_t(node.mesh)];
      const bool mirrored = glm::determinant(glm::mat3(node.world)) < 0.0f;
      for (size_t p = 0; p < mesh.primitives.size(); ++p) {
        charge(sizeof(DrawItem), idx("node", size_t(n)));
        out_.draws.push_back(DrawItem{n, node.mesh, int(p), node.world, mirrored});
      }
    }
    if (node.camera >= 0)
      out_.cameraInstances.push_back(CameraInstance{n, node.camera, node.world});
    for (auto c = node.children.rbegin(); c != node.children.rend(); ++c) stack.push_back(*c);
  }

  // Bounds: the finite vertices the indices use, per (mesh, primitive), transformed per draw.
  // Instancing can multiply that work without bound (many nodes x one big mesh), so beyond
  // kExactBoundsWork vertex transforms the primitives' local boxes are transformed instead.
  constexpr uint64_t kExactBoundsWork = uint64_t(1) << 26;
  struct Used {
    std::vector<uint32_t> vertices;
    glm::vec3 lo{std::numeric_limits<float>::infinity()},
        hi{-std::numeric_limits<float>::infinity()};
  };
  std::map<std::pair<int, int>, Used> used;
  uint64_t work = 0;
  for (const DrawItem& d : out_.draws) {
    auto [it, fresh] = used.try_emplace({d.mesh, d.primitive});
    if (fresh) {
      const Primitive& prim = out_.meshes[size_t(d.mesh)].primitives[size_t(d.primitive)];
      const std::string el =
          idx("mesh", size_t(d.mesh)) + " primitive " + std::to_string(d.primitive);
      charge(prim.positions.size(), el);
      std::vector<uint8_t> mask(prim.positions.size(), 0);
      for (uint32_t i : prim.indices) mask[i] = 1;
      for (size_t v = 0; v < mask.size(); ++v) {
        const glm::vec3& q = prim.positions[v];
        if (!mask[v] || !std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) continue;
        charge(4, el);
        it->second.vertices.push_back(uint32_t(v));
        it->second.lo = glm::min(it->second.lo, q);
        it->second.hi = glm::max(it->second.hi, q);
      }
    }
    work += it->second.vertices.size();
  }
  const bool exact = work <= kExactBoundsWork;
  if (!exact)
    warn("", "bounds are the transformed boxes of the primitives (conservative): the scene draws " +
                 std::to_string(work) + " vertices");
  bool any = false;
  glm::vec3 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
  auto add = [&](const glm::mat4& world, const glm::vec3& q) {
    const glm::vec4 w = world * glm::vec4(q, 1.0f);
    if (!std::isfinite(w.x) || !std::isfinite(w.y) || !std::isfinite(w.z)) return;
    lo = glm::min(lo, glm::vec3(w));
    hi = glm::max(hi, glm::vec3(w));
    any = true;
  };
  for (const DrawItem& d : out_.draws) {
    const Used& u = used.at({d.mesh, d.primitive});
    if (u.vertices.empty()) continue;
    if (exact) {
      const Primitive& prim = out_.meshes[size_t(d.mesh)].primitives[size_t(d.primitive)];
      for (uint32_t v : u.vertices) add(d.world, prim.positions[v]);
    } else {
      for (int c = 0; c < 8; ++c)
        add(d.world,
            glm::vec3(c & 1 ? u.hi.x : u.lo.x, c & 2 ? u.hi.y : u.lo.y, c & 4 ? u.hi.z : u.lo.z));
    }
  }
  if (any) {
    out_.boundsMin = lo;
    out_.boundsMax = hi;
  }
}

void Loader::decodeImages() {
  if (!opt_.loadImages) return;
  uint64_t totalPixels = 0;
  for (size_t i = 0; i < imageSources_.size(); ++i) {
    const ImageSource& s = imageSources_[i];
    const std::string el = idx("image", i);
    std::vector<uint8_t> owned;
    const uint8_t* data = nullptr;
    size_t size = 0;
    std::string hint = s.mimeType, what;
    if (s.bufferView >= 0) {
      const auto& v = m_.bufferViews[size_t(s.bufferView)];
      data = m_.buffers[size_t(v.buffer)].data.data() + v.byteOffset;
      size = v.byteLength;
      what = "bufferView " + std::to_string(s.bufferView);
    } else if (isDataUri(s.uri)) {
      std::string mime, err;
      if (!decodeDataUri(s.uri, owned, mime, err)) fail(el, err);
      if (hint.empty()) hint = mime;
      data = owned.data();
      size = owned.size();
      what = "data: URI";
    } else {
      const std::string real = tinygltfJoinPath(baseDir_, percentDecode(s.uri));
      std::string err;
      if (!readRegularFile(real, owned, err))
        fail(el, "cannot read '" + s.uri + "' (" + real + "): " + err);
      if (hint.empty()) hint = s.uri;
      data = owned.data();
      size = owned.size();
      what = "'" + s.uri + "'";
    }
    Image& img = out_.images[i];
    try {
      Image decoded = decodeImage(data, size, hint, opt_.maxImagePixels, [&](size_t pixels) {
        totalPixels += pixels;
        if (totalPixels > opt_.maxTotalImagePixels)
          throw ImageDecodeError("the images together exceed " +
                                 std::to_string(opt_.maxTotalImagePixels) +
                                 " pixels (LoadOptions::maxTotalImagePixels)");
      });
      img.width = decoded.width;
      img.height = decoded.height;
      img.channels = decoded.channels;
      img.type = decoded.type;
      img.data = std::move(decoded.data);
    } catch (const ImageDecodeError& e) {
      fail(el, what + ": " + e.what());
    }
  }
}

Scene Loader::run() {
  readInput();
  parseJson();
  checkExtensions();
  checkSchema();
  checkBuffersAndRegister();
  runTinygltf();
  validateBufferViews();
  validateAccessors();
  convertSamplersTexturesImages();
  convertMaterials();
  convertCameras();
  validateNodes();
  validateScenes();
  convertMeshes();
  computeTransforms();
  buildDraws();
  decodeImages();
  if (!m_.animations.empty()) note("animations (ignored)");
  for (const auto& [what, count] : notes_) warn("", std::to_string(count) + " x " + what);
  return std::move(out_);
}

}  // namespace

Scene loadGltf(const std::string& path, const LoadOptions& options) {
  Loader loader(path, options);
  try {
    return loader.run();
  } catch (const LoadError&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw LoadError(path, "", "out of memory");
  } catch (const std::exception& e) {
    throw LoadError(path, "", std::string("unexpected error: ") + e.what());
  }
}

}  // namespace tessera::scene
