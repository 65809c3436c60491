#pragma once
// e^{sigma t} (cos(w t), sin(w t)) for four t at once: the phasors of a knot train, which the
// box's worst-case search (analysis/box_signal.cpp) sums at every frequency it tries. (Not in SI's
// LP rows: a cosine there that differs from libm's in the last bit moved the search's path, some
// wide bands 6-11x slower and one design 9e-4 longer.)
// Private to posicast (namespace detail). Why not libm: glibc's scalar sincos and exp were a
// third of a box design's time; this is branch-free GCC/Clang vector code (four lanes, whatever
// the target: the same operations lane by lane, so the same bits on SSE2, AVX2 and WebAssembly).
// Accuracy (tests/rt/test_phasor.cpp, against long double): within 2.6e-16 absolute of
// e^{sigma t} cos, sin for e^{sigma t} <= 1 (a review's 1.2e7 lanes: 2.56e-16 at most, near
// |w t| ~ 1e6; |phasor| <= 1 + 4e-16); the exponential within
// 4 ulp relative; sigma t < -708 gives 0 (below the smallest normal double).
// Method: Cody-Waite reduction of w t by pi/2 in three parts (the first two of 33 bits, so
// q (pi/2)_1,2 is exact for |q| < 2^20), Taylor polynomials of sin and cos to r^17 / 17! and
// r^18 / 18! on |r| <= pi/4 (truncation < 1e-19), of e^r to r^13 / 13! on |r| <= ln2 / 2
// (< 5e-18 relative), scaled by 2^n built in the exponent bits. A lane with |w t| >= 1.6e6 (or
// sigma t >= 709) is computed by std::exp, std::cos and std::sin instead.
// Contract: noexcept, allocation-free; finite inputs (a NaN lane gives NaN).
#include <cmath>
#include <cstring>

#include "posicast/rt/status.hpp"  // POSICAST_SAMPLE_INLINE: inlined, so a caller cloned for AVX2 runs it in AVX2

namespace posicast::detail {

#if defined(__GNUC__)
using Lanes4 = double __attribute__((vector_size(32)));             // GCC/Clang vector extension
using Bits4 = unsigned long long __attribute__((vector_size(32)));  // unsigned: shifts wrap, never UB

// Helpers take and give vectors by reference: by value they would be passed differently with and
// without AVX (GCC's -Wpsabi), though every one is inlined.
POSICAST_SAMPLE_INLINE void load4(Lanes4& v, const double* p) noexcept { std::memcpy(&v, p, sizeof v); }
POSICAST_SAMPLE_INLINE void store4(double* p, const Lanes4& v) noexcept { std::memcpy(p, &v, sizeof v); }
POSICAST_SAMPLE_INLINE double sum4(const Lanes4& v) noexcept { return (v[0] + v[1]) + (v[2] + v[3]); }

namespace phasor_constants {
inline constexpr double kRound = 0x1.8p52;  // x + kRound - kRound: x rounded to an integer, |x| < 2^51
inline constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;
inline constexpr double kPio2_1 = 0x1.921fb54400000p+0, kPio2_2 = 0x1.0b4611a600000p-34;
inline constexpr double kPio2_3 = 0x1.3198a2e037073p-69;
inline constexpr double kInvLn2 = 0x1.71547652b82fep+0;
inline constexpr double kLn2_1 = 0x1.62e42fefa2000p-1, kLn2_2 = 0x1.9ef35793c7673p-41;
inline constexpr double kLargeAngle = 1.6e6, kLargeExponent = 709.0, kUnderflow = -708.0;
}  // namespace phasor_constants

constexpr double inv_factorial(int k) noexcept {
  double f = 1.0;
  for (int i = 2; i <= k; ++i) f *= i;
  return 1.0 / f;
}
// sum of xs^j / (First + j Step)! for First + j Step <= Last, in Horner form from the highest
// term (xs = x^Step: the Taylor polynomial of e^x, or of sin x / x and cos x in x^2).
template <int First, int Last, int Step>
POSICAST_SAMPLE_INLINE void taylor(Lanes4& p, const Lanes4& xs) noexcept {
  constexpr double c = inv_factorial(First);
  if constexpr (First + Step > Last) {
    p = Lanes4{c, c, c, c};
  } else {
    taylor<First + Step, Last, Step>(p, xs);
    p = c + xs * p;
  }
}

// cos and sin of theta, lane by lane, |theta| < kLargeAngle (phasor4 takes the others to libm).
POSICAST_SAMPLE_INLINE void cis4_reduced(const Lanes4& theta, Lanes4& co, Lanes4& s) noexcept {
  namespace c = phasor_constants;
  // theta = q pi/2 + r, |r| <= pi/4 (about).
  const Lanes4 qr = theta * c::kTwoOverPi + c::kRound;
  const Lanes4 q = qr - c::kRound;
  const Lanes4 r = ((theta - q * c::kPio2_1) - q * c::kPio2_2) - q * c::kPio2_3;
  const Lanes4 minus_r2 = -(r * r);  // sin r = r sum (-r^2)^j / (2j + 1)!, cos r = sum (-r^2)^j / (2j)!
  Lanes4 sr, cr;
  taylor<1, 17, 2>(sr, minus_r2), taylor<0, 18, 2>(cr, minus_r2);
  sr *= r;
  const Bits4 quadrant = (Bits4)qr - (Bits4)(Lanes4{} + c::kRound);
  const Bits4 swap = (Bits4)((quadrant & 1) == 1);  // odd quadrant: sin and cos exchanged
  const Bits4 sin_bits = ((Bits4)sr & ~swap) | ((Bits4)cr & swap), cos_bits = ((Bits4)cr & ~swap) | ((Bits4)sr & swap);
  co = (Lanes4)(cos_bits ^ (((quadrant + 1) & 2) << 62)), s = (Lanes4)(sin_bits ^ ((quadrant & 2) << 62));
}

// e^x, lane by lane, for x < kLargeExponent (0 below kUnderflow).
POSICAST_SAMPLE_INLINE void exp4_reduced(const Lanes4& x_raw, Lanes4& e) noexcept {
  namespace c = phasor_constants;
  const Bits4 live = (Bits4)(x_raw >= c::kUnderflow);  // e^x below the smallest normal: 0
  const Lanes4 x = (Lanes4)((Bits4)x_raw & live);      // and x = 0 there, to keep the reduction finite
  // e^x = 2^n e^{x - n ln2}, |x - n ln2| <= ln2 / 2.
  const Lanes4 nr = x * c::kInvLn2 + c::kRound;
  const Lanes4 n = nr - c::kRound;
  const Lanes4 rx = (x - n * c::kLn2_1) - n * c::kLn2_2;
  const Bits4 scale_bits = ((Bits4)nr - (Bits4)(Lanes4{} + c::kRound) + 1023) << 52;
  taylor<0, 13, 1>(e, rx);
  e *= (Lanes4)(scale_bits & live);
}

// re + i im = e^{sigma t} e^{i w t}, lane by lane.
POSICAST_SAMPLE_INLINE void phasor4(const Lanes4& t, double sigma, double w, Lanes4& re, Lanes4& im) noexcept {
  namespace c = phasor_constants;
  const Lanes4 theta = t * w, x_raw = t * sigma;
  Lanes4 co, s, e;
  cis4_reduced(theta, co, s);
  exp4_reduced(x_raw, e);
  re = e * co, im = e * s;
  const Bits4 large = (Bits4)((theta >= c::kLargeAngle) | (theta <= -c::kLargeAngle) | (x_raw >= c::kLargeExponent) |
                              (theta != theta) | (x_raw != x_raw));
  if ((large[0] | large[1] | large[2] | large[3]) == 0) [[likely]]
    return;
  for (int i = 0; i < 4; ++i)
    if (large[i] != 0) {
      const double m = std::exp(x_raw[i]);
      re[i] = m * std::cos(theta[i]), im[i] = m * std::sin(theta[i]);
    }
}
#endif

}  // namespace posicast::detail
