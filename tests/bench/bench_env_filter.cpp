// Pre-filtering a real environment (env_filter.h), wall-clock seconds per job: the whole tool run
// (load the lat-long HDR, convert it to a 256-texel cube, Phong-filter 256 x 8 levels), then each
// filter alone, with 2 and 1 threads: the best wall time of a few runs and the CPU time of that
// run. It measures; it never fails on time.
//   build/tests/bench/bench_env_filter [path.hdr] [repeats]
#include <sys/resource.h>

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

double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// The best wall-clock time of `repeats` runs, and the process CPU time of that run (all threads:
// on a shared machine, wall time alone hides how much of it others took).
struct Time {
  double wall = 1e30, cpu = 0.0;
};
template <class F>
Time bestOf(int repeats, const F& f) {
  Time best;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpuSeconds();
    f();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (s < best.wall) best = {s, cpuSeconds() - c0};
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 && argv[1][0]
                               ? argv[1]
                               : std::string(TESSERA_SOURCE_DIR) +
                                     "/scenes/assets/envmaps/venice_sunset_1k/venice_sunset_1k.hdr";
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 3;
  for (int threads : {2, 1}) {
    setThreadCount(threads);
    // The tool's whole job: the lat-long file to a cube, then the Phong chain.
    const Time whole = bestOf(repeats, [&] {
      const Texture2D latLong = Texture2D::load(path, false, false);
      const TextureCube cube = scene::cubeFromLatLong(latLong, latLong.width() / 4);
      env::filterPhong(cube, {});
    });
    const TextureCube cube = scene::cubeFromLatLong(Texture2D::load(path, false, false), 256);
    const Time phong = bestOf(repeats, [&] { env::filterPhong(cube, {}); });
    const Time irradiance = bestOf(repeats, [&] { env::filterIrradiance(cube, 64); });
    const Time sh = bestOf(repeats, [&] { env::irradianceCubeSH9(env::projectSH9(cube), 64); });
    const Time lut = bestOf(repeats, [&] { env::brdfLut(64); });
    const Time ggx = bestOf(1, [&] { env::filterGgx(cube, {}); });
    auto row = [&](const char* what, Time t) {
      std::printf("threads=%d  %-40s wall %8.4f s  cpu %8.4f s\n", threads, what, t.wall, t.cpu);
    };
    row("tool run: load + cube + phong 256x8", whole);
    row("phong 256 x 8 levels", phong);
    row("irradiance 64", irradiance);
    row("sh9 projection + cube 64", sh);
    row("brdf lut 64", lut);
    row("ggx 256 x 8 levels (1 run)", ggx);
    std::fflush(stdout);
  }
  return 0;
}
