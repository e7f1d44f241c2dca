// Threads: the one place where tessera runs work in parallel.
//
// Every parallel phase of a draw is a parallelFor over independent items (vertex ranges, triangle
// chunks, screen tiles) whose results land in slots owned by the item, so the outcome never depends
// on the number of threads or on scheduling. Two schedulers implement this interface: oneTBB (the
// default) and a plain std::thread pool (TESSERA_SCHEDULER=std), which exists for ThreadSanitizer
// builds, since Debian's TBB is not instrumented and reports false races.
//
// Each item runs with the floating-point environment pinned (round to nearest, no flush-to-zero,
// no denormals-are-zero), whatever the calling thread set; the caller's own setting is restored
// when parallelFor returns.
#pragma once

#include <cstddef>
#include <functional>

#include "tessera/shading/fpenv.h"  // PinnedFloatingPoint

namespace tessera {

/// Sets the number of threads draws use (0 = all hardware threads). Not thread-safe with draws in
/// flight.
void setThreadCount(int threads);
/// The number of threads draws use.
int threadCount();
/// The scheduler in use: "tbb" or "std".
const char* schedulerName();

/// Calls body(i) once for every i in [0, count), in parallel on threadCount() threads. Returns when
/// all calls have finished. The first exception thrown by a body is rethrown here. Re-entrant: a
/// body may call parallelFor (and so draw) itself, and several threads may call it at once. The
/// calling thread's floating-point control state (MXCSR) is the same on return as on entry.
void parallelFor(size_t count, const std::function<void(size_t)>& body);

/// Selects the SIMD lane types (true, the default) or the scalar reference lanes (false) for the
/// draws that follow. Both give identical bytes; the switch exists to prove it. The environment
/// variable TESSERA_SIMD=0 sets the default to false.
void setSimdEnabled(bool enabled);
bool simdEnabled();

}  // namespace tessera
