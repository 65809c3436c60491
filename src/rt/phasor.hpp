#pragma once
// Phasor kernels of the SI design (src/rt/shaper_si.cpp); private to posicast::rt. Header-only so
// that tests/rt/test_shaper_si.cpp checks them against direct evaluation.
#include <array>
#include <complex>
#include <cstddef>
#include <vector>

namespace posicast::detail {

using cplx = std::complex<double>;

// a b, written out: std::complex's product checks for a NaN after each one.
inline cplx mul(const cplx& a, const cplx& b) noexcept {
  return {a.real() * b.real() - a.imag() * b.imag(), a.real() * b.imag() + a.imag() * b.real()};
}

// Grid times t_j = T k_j / L: integers k_j increasing in [0, L].
struct Lattice {
  std::vector<std::size_t> k;
  std::size_t L = 1;
};

// The recurrence's limits: a gap of up to lattice_max_gap steps is a product by a power of the
// step's phasor (one exp per row and gap length), and a direct exp every lattice_anchor columns
// bounds the rounding's growth (~2 lattice_anchor eps relative: tests/rt/test_shaper_si.cpp,
// LatticeRowsMatchDirectEvaluation, measures 1.3e-14 at phases to 150; the LP margin is 1e-14..1e-10).
constexpr std::size_t lattice_max_gap = 16;
constexpr std::size_t lattice_anchor = 32;
constexpr std::size_t lattice_batch = 4;  // rows computed side by side

// For c < count (<= lattice_batch): rows[c M + j] = offset + Re(e^{zeta r_c (t_j - T) + i (r_c q t_j -
// theta_c)}), M = t.size(), t the lattice's times for T. Each phasor is the last times
// e^{r_c (zeta + i q) T g / L} for a gap of g lattice steps instead of an exp and a cos per entry
// (a fifth of an SI design); several rows at once since one row's products are a chain of
// dependent multiplies.
inline void lattice_rows(const Lattice& cols, const std::vector<double>& t, double T, double zeta, double q,
                         const double* r, const double* theta, std::size_t count, double offset, double* rows) {
  const std::size_t M = t.size();
  std::array<cplx, lattice_batch> unit, w;
  std::array<std::array<cplx, lattice_max_gap + 1>, lattice_batch> power;
  std::array<std::array<bool, lattice_max_gap + 1>, lattice_batch> have{};
  const double L = static_cast<double>(cols.L);
  for (std::size_t c = 0; c < count; ++c) unit[c] = cplx{zeta * r[c] * T / L, q * r[c] * T / L};
  for (std::size_t j = 0; j < M; ++j) {
    const std::size_t gap = j == 0 ? 0 : cols.k[j] - cols.k[j - 1];
    const bool anchor = j % lattice_anchor == 0 || gap > lattice_max_gap;
    for (std::size_t c = 0; c < count; ++c) {
      if (anchor) {
        w[c] = std::exp(cplx{zeta * r[c] * (t[j] - T), r[c] * q * t[j] - theta[c]});
      } else {
        if (!have[c][gap]) {
          power[c][gap] = std::exp(static_cast<double>(gap) * unit[c]);
          have[c][gap] = true;
        }
        w[c] = mul(w[c], power[c][gap]);
      }
      rows[c * M + j] = offset + w[c].real();
    }
  }
}

}  // namespace posicast::detail
