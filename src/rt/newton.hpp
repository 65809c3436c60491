#pragma once
// Private to src/rt: Newton's method on a small square system, with its dense linear solve (LU
// with partial pivoting) and a continuation in a parameter. Fixed-size storage: no allocation,
// no exceptions; std only.
#include <array>
#include <cmath>
#include <cstddef>

namespace posicast::detail {

inline constexpr std::size_t kMaxUnknowns = 16;
using Vector = std::array<double, kMaxUnknowns>;
// Row-major, stride kMaxUnknowns; an n x n system uses the top-left block.
using Matrix = std::array<double, kMaxUnknowns * kMaxUnknowns>;

// Solves A x = b for x (returned in b) by Gaussian elimination with partial pivoting; A (n x n,
// row-major with row stride `stride`) is overwritten. false if a pivot is 0 or not finite (A
// singular in double precision).
inline bool lu_solve(double* A, std::size_t stride, double* b, std::size_t n) noexcept {
  const std::size_t S = stride;
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t p = k;
    for (std::size_t i = k + 1; i < n; ++i)
      if (std::abs(A[i * S + k]) > std::abs(A[p * S + k])) p = i;
    const double pivot = A[p * S + k];
    if (!(std::abs(pivot) > 0.0) || !std::isfinite(pivot)) return false;
    if (p != k) {
      for (std::size_t j = k; j < n; ++j) {
        const double t = A[k * S + j];
        A[k * S + j] = A[p * S + j];
        A[p * S + j] = t;
      }
      const double t = b[k];
      b[k] = b[p];
      b[p] = t;
    }
    for (std::size_t i = k + 1; i < n; ++i) {
      const double m = A[i * S + k] / pivot;
      if (m == 0.0) continue;
      for (std::size_t j = k + 1; j < n; ++j) A[i * S + j] -= m * A[k * S + j];
      b[i] -= m * b[k];
    }
  }
  for (std::size_t k = n; k-- > 0;) {
    double s = b[k];
    for (std::size_t j = k + 1; j < n; ++j) s -= A[k * S + j] * b[j];
    b[k] = s / A[k * S + k];
  }
  return true;
}
inline bool lu_solve(Matrix& A, Vector& b, std::size_t n) noexcept {
  return lu_solve(A.data(), kMaxUnknowns, b.data(), n);
}

inline double max_abs(const Vector& v, std::size_t n) noexcept {
  double m = 0.0;
  for (std::size_t i = 0; i < n; ++i) m = std::abs(v[i]) > m || std::isnan(v[i]) ? std::abs(v[i]) : m;
  return m;
}

inline double max_abs_diff(const Vector& a, const Vector& b, std::size_t n) noexcept {
  Vector d{};
  for (std::size_t i = 0; i < n; ++i) d[i] = a[i] - b[i];
  return max_abs(d, n);
}

// Newton's method on F(x) = 0: system(x, F, J) fills F (n values) and its Jacobian J. Stops with
// true once max|F| <= tol (x then holds the root), false after max_iter steps, on a singular
// Jacobian, on a residual that more than doubles, or on a step longer than max_step (max norm) or
// not finite. *iterations: the steps taken.
template <class System>
bool newton(System&& system, Vector& x, std::size_t n, double tol, int max_iter, double max_step,
            int* iterations = nullptr) noexcept {
  Vector F{};
  Matrix J{};
  double last = 0.0;
  for (int it = 0; it <= max_iter; ++it) {
    if (iterations != nullptr) *iterations = it;
    system(x, F, J);
    const double r = max_abs(F, n);
    if (!std::isfinite(r)) return false;
    if (r <= tol) return true;
    if (it == max_iter || (it > 0 && r > 2.0 * last)) break;  // diverging
    last = r;
    if (!lu_solve(J, F, n)) return false;
    const double step = max_abs(F, n);
    if (!(step <= max_step)) return false;
    for (std::size_t i = 0; i < n; ++i) x[i] -= F[i];
  }
  return false;
}

// Continuation in a parameter p: x solves system(0, .) = 0 approximately (within Newton's reach)
// and is carried to system(target, .) = 0 in steps of p, each started from the tangent of the
// path, x + h dx/dp with J dx/dp = -dF/dp (dF/dp by a difference of step 1e-7). A step that fails
// is halved, down to min_step, and a step that succeeds doubles the next, up to max_h and below
// any step that failed. It fails
// if Newton does, if valid(p, x) is false, or if the solution lies farther than max_jump (max
// norm) from its prediction: the path then stays on its branch up to a fold instead of jumping
// to another. system(p, x, F, J) and valid(p, x) as in newton(); at most `budget` Newton
// iterations in all (a solve that needs none counts as one, so the budget also bounds the steps:
// a path to p = 1e300 in steps of 1 ends), and false once a step cannot advance p.
template <class System, class Valid>
bool continuation(System&& system, Valid&& valid, Vector& x, std::size_t n, double target, double max_h,
                  double min_step, double max_jump, double tol, int max_iter, double max_step, int budget) noexcept {
  int used = 0;
  auto solve_at = [&](double p, Vector& y) {
    int iterations = 0;
    const bool ok = newton([&system, p](const Vector& v, Vector& F, Matrix& J) { system(p, v, F, J); }, y, n, tol,
                           max_iter, max_step, &iterations);
    used += iterations > 0 ? iterations : 1;  // a solve counts once at least: the budget bounds the steps too
    return ok;
  };
  if (!solve_at(0.0, x) || !valid(0.0, x)) return false;
  double p = 0.0;
  double h = max_h;
  Vector F0{}, F1{}, tangent{};
  Matrix J{}, unused{};
  while (p < target) {
    if (used > budget) return false;
    constexpr double dp = 1e-7;
    system(p, x, F0, J);
    system(p + dp, x, F1, unused);
    for (std::size_t i = 0; i < n; ++i) tangent[i] = -(F1[i] - F0[i]) / dp;
    if (!lu_solve(J, tangent, n)) return false;
    for (;;) {
      const double next = target - p <= h ? target : p + h;
      if (!(next > p)) return false;  // a step below p's resolution: the path cannot advance
      Vector predicted = x;
      for (std::size_t i = 0; i < n; ++i) predicted[i] += (next - p) * tangent[i];
      Vector guess = predicted;
      const bool ok = solve_at(next, guess);
      if (ok && max_abs_diff(guess, predicted, n) <= max_jump && valid(next, guess)) {
        x = guess;
        p = next;
        h = 2.0 * h < max_h ? 2.0 * h : max_h;
        break;
      }
      max_h = 0.5 * h;  // a step that failed is not tried again
      h = max_h;
      if (h < min_step || used > budget) return false;
    }
  }
  return true;
}

}  // namespace posicast::detail
