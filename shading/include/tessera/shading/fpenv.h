// The floating-point environment tessera computes in: MXCSR at the IEEE default (round to
// nearest, no flush-to-zero, no denormals-are-zero, all exceptions masked), whatever the calling
// thread set. Game engines and audio code often turn on FTZ/DAZ; without this, a texture's mip
// chain or a draw would depend on it.
#pragma once

#include <xmmintrin.h>

namespace tessera {

/// Pins the calling thread's MXCSR to the IEEE default for the scope's lifetime and restores the
/// caller's on exit, also when an exception leaves the scope. draw() and parallelFor() hold one,
/// and so does the CPU mip generation of every texture type.
class PinnedFloatingPoint {
 public:
  static constexpr unsigned kDefault = 0x1f80;  // round to nearest, all exceptions masked
  PinnedFloatingPoint() : saved_(_mm_getcsr()) { _mm_setcsr(kDefault); }
  ~PinnedFloatingPoint() { _mm_setcsr(saved_); }
  PinnedFloatingPoint(const PinnedFloatingPoint&) = delete;
  PinnedFloatingPoint& operator=(const PinnedFloatingPoint&) = delete;

 private:
  unsigned saved_;
};

}  // namespace tessera
