// The closed-form families: ZV-D^n and MZV (rt/shaper_families.hpp; docs/theory.md).
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "posicast/rt/shaper_families.hpp"

namespace posicast {

namespace {
// e^{-c pi zeta/sqrt(1 - zeta^2)}: the decay of a mode over c half damped periods.
double decay(const Mode& mode, double c) noexcept {
  const double z = mode.zeta();
  return std::exp(-c * std::numbers::pi * z / std::sqrt(1.0 - z * z));
}

// Impulses with amplitudes weights/sum(weights) at the given times; Status::zeta_too_close_to_one
// when the last weight underflows (the decay K of a mode near zeta = 1).
Expected<Shaper> normalized(const double* t, const double* w, std::size_t n, ShaperType type) {
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) sum += w[i];
  std::vector<Impulse> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = {t[i], w[i] / sum};
  if (!(p.back().a >= std::numeric_limits<double>::min())) return {Status::zeta_too_close_to_one, std::nan("")};
  return Shaper::make(std::move(p), type);
}
}  // namespace

// ZV^(n+1) in closed form: (A1 + A2 e^{-s T/2})^(n+1) with A2/A1 = K, expanded by the binomial
// theorem, so A_j is proportional to C(n+1, j) K^j at j half damped periods.
Expected<Shaper> design_zvd(const Mode& mode, unsigned n) {
  if (n > max_design_order) return {Status::bad_order, static_cast<double>(n)};
  const double K = decay(mode, 1.0);
  const double half = std::numbers::pi / mode.wd();
  double t[max_design_order + 2], w[max_design_order + 2];
  double binomial = 1.0;  // C(n+1, j)
  double Kj = 1.0;
  for (unsigned j = 0; j <= n + 1; ++j) {
    t[j] = j * half;
    w[j] = binomial * Kj;
    binomial = binomial * (n + 1 - j) / (j + 1);
    Kj *= K;
  }
  const ShaperType type = n == 0 ? ShaperType::zv : n == 2 ? ShaperType::zvdd : ShaperType::zvd;
  return normalized(t, w, n + 2, type);
}

Expected<Shaper> design_mzv(const Mode& mode) {
  const double K = decay(mode, 0.75);
  const double Td = mode.damped_period();
  const double a = 1.0 - 1.0 / std::numbers::sqrt2;
  const double t[3] = {0.0, 0.375 * Td, 0.75 * Td};
  const double w[3] = {a, (std::numbers::sqrt2 - 1.0) * K, a * K * K};
  return normalized(t, w, 3, ShaperType::mzv);
}

}  // namespace posicast
