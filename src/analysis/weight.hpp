#pragma once
// The weight of eq. (7), shared by the residuals of r_value.cpp and s_curve.cpp (a private header
// of the analysis layer).
#include <cmath>
#include <complex>

#include "posicast/rt/mode.hpp"

namespace posicast::detail {

// exp(lambda t - sigma tf): the weight of eq. (7) with the exp(-sigma tf) folded in, so that
// the real exponent sigma (t - tf) <= 0 never overflows however long the command (finite for t <= tf).
inline std::complex<double> weight(const Mode& m, double t, double tf) noexcept {
  return std::polar(std::exp(m.sigma() * (t - tf)), m.wd() * t);
}

}  // namespace posicast::detail
