// Pre-filtering a real environment (env_filter.h), wall-clock seconds per job: the whole tool run
// (load the lat-long HDR, convert it to a 256-texel cube, Phong-filter 256 x 8 levels), then each
// filter alone, with 1 and 2 threads. It measures; it never fails on time.
//   build/tests/bench/bench_env_filter [path.hdr] [repeats]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "tessera/raster/threading.h"
#include "tessera/scenes/environment.h"
#include "tessera/techniques/env_filter.h"

using namespace tessera;
namespace env = tessera::techniques::env;

namespace {

template <class F>
double bestOf(int repeats, const F& f) {
  double best = 1e30;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = s < best ? s : best;
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string path =
      argc > 1 && argv[1][0] ? argv[1]
               : std::string(TESSERA_SOURCE_DIR) +
                     "/scenes/assets/envmaps/venice_sunset_1k/venice_sunset_1k.hdr";
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 3;
  for (int threads : {2, 1}) {
    setThreadCount(threads);
    // The tool's whole job: the lat-long file to a cube, then the Phong chain.
    const double whole = bestOf(repeats, [&] {
      const Texture2D latLong = Texture2D::load(path, false, false);
      const TextureCube cube = scene::cubeFromLatLong(latLong, latLong.width() / 4);
      env::filterPhong(cube, {});
    });
    const TextureCube cube = scene::cubeFromLatLong(Texture2D::load(path, false, false), 256);
    const double phong = bestOf(repeats, [&] { env::filterPhong(cube, {}); });
    const double irradiance = bestOf(repeats, [&] { env::filterIrradiance(cube, 64); });
    const double sh = bestOf(repeats, [&] { env::irradianceCubeSH9(env::projectSH9(cube), 64); });
    const double ggx = bestOf(1, [&] { env::filterGgx(cube, {}); });
    const double lut = bestOf(repeats, [&] { env::brdfLut(64); });
    std::printf(
        "threads=%d  tool run (load + cube + phong 256x8) %.3f s  phong 256x8 %.3f s  "
        "irradiance 64 %.4f s  sh9 + cube 64 %.4f s  ggx 256x8 %.3f s  brdf lut 64 %.4f s\n",
        threads, whole, phong, irradiance, sh, ggx, lut);
    std::fflush(stdout);
  }
  return 0;
}
