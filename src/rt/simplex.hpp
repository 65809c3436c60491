#pragma once
// A compact dense simplex for the SI design (src/rt/shaper_si.cpp); private to posicast::rt.
//
// Why posicast has its own small LP: posicast::rt depends on nothing but the standard library
// (firmware links rt alone, built with -fno-exceptions -fno-rtti; docs/architecture.md), so the
// SI designer cannot call an LP library. The LPs it solves are small and dense (a few hundred
// columns, a few thousand rows) and always start feasible, so Tucker's compact tableau with
// Dantzig's rule (Bland's rule after a run of degenerate pivots, which cannot cycle) is enough.
//
// Problem: maximize c'x subject to A x <= b, x >= 0, with b >= 0 (so x = 0 is a feasible
// vertex and no phase one is needed). A is m x n, row-major. Allocates the tableau; noexcept.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace posicast::detail {

// The pivot's elimination, most of an SI design's time: cloned for AVX2 and AVX-512 on x86 (posicast_rt
// is built with -ffp-contract=off, so each lane rounds a - f b as the scalar loop does: the same bits).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define POSICAST_LP_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define POSICAST_LP_CLONES
#endif
// row /= p (the pivot row: a division per entry, vectorized where the clones can).
POSICAST_LP_CLONES inline void divide_row(double* row, std::size_t w, double p) noexcept {
  for (std::size_t j = 0; j < w; ++j) row[j] /= p;
}
// row -= row[s] * pr (pr: the pivot row divided by the pivot p), then row[s] = -row[s] / p.
inline void eliminate_row(double* row, const double* pr, std::size_t w, std::size_t s, double p) noexcept {
  const double f = row[s];
  if (f == 0.0) return;
  for (std::size_t j = 0; j < w; ++j) row[j] -= f * pr[j];
  row[s] = -f / p;
}
// Every row of the m-row tableau of width w but the pivot's, r.
POSICAST_LP_CLONES inline void eliminate(double* tab, std::size_t m, std::size_t w, std::size_t r, std::size_t s,
                                         double p) noexcept {
  const double* pr = tab + r * w;
  for (std::size_t i = 0; i < m; ++i)
    if (i != r) eliminate_row(tab + i * w, pr, w, s, p);
}

// row -= a[v] * (tableau row i) for each row i whose basic variable v = row_var[i] is structural
// (< n): a new constraint a'x <= beta in the current basis (GrowingLp::add_row; each row's
// arithmetic as the scalar loop's, so the same bits on every clone).
POSICAST_LP_CLONES inline void express_row(double* row, const double* a, const double* tab, std::size_t m,
                                           std::size_t w, const std::size_t* row_var, std::size_t n) noexcept {
  for (std::size_t i = 0; i < m; ++i) {
    if (row_var[i] >= n) continue;
    const double f = a[row_var[i]];
    if (f == 0.0) continue;
    const double* ri = tab + i * w;
    for (std::size_t j = 0; j < w; ++j) row[j] -= f * ri[j];
  }
}

// 1 + sum of row[j]^2 over j < n, in 8 fixed lanes (the dual pricing's row norm: one sequential sum
// was as slow as the pivot's elimination); the same bits on every target.
POSICAST_LP_CLONES inline double norm_squared(const double* row, std::size_t n) noexcept {
  double lane[8] = {};
  std::size_t j = 0;
  for (; j + 8 <= n; j += 8)
    for (std::size_t l = 0; l < 8; ++l) lane[l] += row[j + l] * row[j + l];
  for (std::size_t l = 0; j < n; ++j, ++l) lane[l] += row[j] * row[j];
  return 1.0 + (((lane[0] + lane[1]) + (lane[2] + lane[3])) + ((lane[4] + lane[5]) + (lane[6] + lane[7])));
}

// The pricing loops, in 8 lanes so that they vectorize: each lane keeps its first best index, and
// the lanes combine to the first best overall, as the sequential loop has it (min and max are exact:
// the same bits).
constexpr std::size_t price_lanes = 8;
// The lanes' bests combined: the first index of the largest value above floor (n if none).
inline std::size_t first_of_lanes(const double* best, const std::size_t* at, std::size_t n, double floor) noexcept {
  std::size_t s = n;
  double top = floor;
  for (std::size_t l = 0; l < price_lanes; ++l)
    if (at[l] < n && (best[l] > top || (best[l] == top && at[l] < s))) {
      top = best[l];
      s = at[l];
    }
  return s;
}
// The first j of the largest v[j] above floor; n if none.
POSICAST_LP_CLONES inline std::size_t first_largest(const double* v, std::size_t n, double floor) noexcept {
  double best[price_lanes];
  std::size_t at[price_lanes];
  for (std::size_t l = 0; l < price_lanes; ++l) {
    best[l] = floor;
    at[l] = n;
  }
  std::size_t j = 0;
  for (; j + price_lanes <= n; j += price_lanes)
    for (std::size_t l = 0; l < price_lanes; ++l) {
      const bool better = v[j + l] > best[l];
      best[l] = better ? v[j + l] : best[l];
      at[l] = better ? j + l : at[l];
    }
  for (std::size_t l = 0; j < n; ++j, ++l)
    if (v[j] > best[l]) {
      best[l] = v[j];
      at[l] = j;
    }
  return first_of_lanes(best, at, n, floor);
}
// The dual ratio test's bound: min over row[j] < -pivot_eps of (min(d_j, 0) - tol) / row[j].
POSICAST_LP_CLONES inline double harris_bound(const double* row, const double* d, std::size_t n, double pivot_eps,
                                              double tol) noexcept {
  double lane[price_lanes];
  for (double& x : lane) x = std::numeric_limits<double>::infinity();
  std::size_t j = 0;
  for (; j + price_lanes <= n; j += price_lanes)
    for (std::size_t l = 0; l < price_lanes; ++l) {
      const double t = row[j + l];
      const double q = (std::min(d[j + l], 0.0) - tol) / t;  // (t = 0: -inf, not taken)
      lane[l] = t < -pivot_eps && q < lane[l] ? q : lane[l];
    }
  for (std::size_t l = 0; j < n; ++j, ++l) {
    const double t = row[j];
    if (t < -pivot_eps) lane[l] = std::min(lane[l], (std::min(d[j], 0.0) - tol) / t);
  }
  double bound = lane[0];
  for (std::size_t l = 1; l < price_lanes; ++l) bound = std::min(bound, lane[l]);
  return bound;
}
// The first j of the largest -row[j] over row[j] < -pivot_eps with min(d_j, 0) / row[j] <= bound; n if none.
POSICAST_LP_CLONES inline std::size_t harris_entering(const double* row, const double* d, std::size_t n,
                                                      double pivot_eps, double bound) noexcept {
  double best[price_lanes];
  std::size_t at[price_lanes];
  for (std::size_t l = 0; l < price_lanes; ++l) {
    best[l] = 0.0;
    at[l] = n;
  }
  std::size_t j = 0;
  const auto take = [&](std::size_t l, std::size_t k) {
    const double t = row[k];
    const bool better = t < -pivot_eps && std::min(d[k], 0.0) / t <= bound && -t > best[l];
    best[l] = better ? -t : best[l];
    at[l] = better ? k : at[l];
  };
  for (; j + price_lanes <= n; j += price_lanes)
    for (std::size_t l = 0; l < price_lanes; ++l) take(l, j + l);
  for (std::size_t l = 0; j < n; ++j, ++l) take(l, j);
  return first_of_lanes(best, at, n, 0.0);
}

struct LpSolution {
  bool ok = false;        // an optimum was reached (false: unbounded or the pivot limit hit)
  double value = 0.0;     // c'x at the optimum
  std::vector<double> x;  // the optimal x (size n)
};

inline LpSolution lp_maximize(const std::vector<double>& A, std::size_t m, std::size_t n, const std::vector<double>& b,
                              const std::vector<double>& c, std::size_t max_pivots = 20000) noexcept {
  constexpr double eps = 1e-11;       // a reduced cost that counts as positive
  constexpr double pivot_eps = 1e-9;  // the smallest pivot element accepted
  const std::size_t w = n + 1;        // tableau row: n nonbasic columns, then the right-hand side
  std::vector<double> tab((m + 1) * w);
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t j = 0; j < n; ++j) tab[i * w + j] = A[i * n + j];
    tab[i * w + n] = b[i];
  }
  double* obj = &tab[m * w];  // reduced costs d_j (enter while some d_j > 0); obj[n] = -value
  for (std::size_t j = 0; j < n; ++j) obj[j] = c[j];
  // Labels: variables 0..n-1 are x, n..n+m-1 the slacks of the rows.
  std::vector<std::size_t> col_var(n), row_var(m);
  for (std::size_t j = 0; j < n; ++j) col_var[j] = j;
  for (std::size_t i = 0; i < m; ++i) row_var[i] = n + i;

  LpSolution out;
  std::size_t degenerate_run = 0;
  std::vector<double> pivot_row(w);
  for (std::size_t pivots = 0;; ++pivots) {
    if (pivots == max_pivots) return out;
    const bool bland = degenerate_run > 50;
    std::size_t s = n;
    double best = eps;
    for (std::size_t j = 0; j < n; ++j) {
      if (obj[j] <= eps) continue;
      if (bland) {
        if (s == n || col_var[j] < col_var[s]) s = j;
      } else if (obj[j] > best) {
        best = obj[j];
        s = j;
      }
    }
    if (s == n) break;  // optimal
    std::size_t r = m;
    double ratio = 0.0;
    for (std::size_t i = 0; i < m; ++i) {  // the smallest ratio; among ties the largest pivot
      const double a = tab[i * w + s];
      if (a <= pivot_eps) continue;
      const double q = tab[i * w + n] / a;
      if (r == m || q < ratio - 1e-13) {
        r = i;
        ratio = q;
      } else if (q <= ratio + 1e-13) {
        const bool better = bland ? row_var[i] < row_var[r] : a > tab[r * w + s];
        if (better) {
          r = i;
          ratio = std::min(ratio, q);
        }
      }
    }
    if (r == m) return out;  // unbounded
    degenerate_run = ratio <= 1e-14 ? degenerate_run + 1 : 0;
    // Pivot on (r, s).
    const double p = tab[r * w + s];
    for (std::size_t j = 0; j < w; ++j) pivot_row[j] = tab[r * w + j] / p;
    pivot_row[s] = 1.0 / p;
    for (std::size_t i = 0; i <= m; ++i) {
      if (i == r) continue;
      double* row = &tab[i * w];
      const double f = row[s];
      if (f == 0.0) continue;
      for (std::size_t j = 0; j < w; ++j) row[j] -= f * pivot_row[j];
      row[s] = -f / p;
    }
    for (std::size_t j = 0; j < w; ++j) tab[r * w + j] = pivot_row[j];
    const std::size_t tmp = col_var[s];
    col_var[s] = row_var[r];
    row_var[r] = tmp;
  }
  out.x.assign(n, 0.0);
  for (std::size_t i = 0; i < m; ++i)
    if (row_var[i] < n) out.x[row_var[i]] = tab[i * w + n];
  out.value = -obj[n];
  out.ok = std::isfinite(out.value);
  return out;
}

// The same LP, grown row by row (a cutting-plane or exchange method): rows a'x <= beta with
// beta >= 0 are added to the optimal tableau, expressed in its current basis; a row the current
// x violates makes the tableau primal infeasible but keeps it dual feasible, and the dual simplex
// (leaving row: the most negative right-hand side; entering column: the smallest d_j / t_rj over
// t_rj < 0) restores feasibility, then the primal simplex cleans up. Allocates; noexcept.
class GrowingLp {
 public:
  // feasible_eps: a right-hand side above -feasible_eps counts as feasible. Without such a margin
  // the dual and primal phases can trade a rounding-level infeasibility back and forth without
  // end (a row that repeats one in the basis up to rounding, as an exchange adding a cut next to
  // one it has makes); it is also how far a row may end up violated.
  explicit GrowingLp(const std::vector<double>& c, double feasible_eps = 1e-12)
      : n_(c.size()),
        w_(c.size() + 1),
        feasible_eps_(feasible_eps),
        obj_(c.size() + 1, 0.0),
        col_var_(c.size()),
        xrow_(c.size()) {
    for (std::size_t j = 0; j < n_; ++j) {
      obj_[j] = c[j];
      col_var_[j] = j;
    }
  }
  std::size_t rows() const noexcept { return row_var_.size(); }
  // Room for this many rows without moving the tableau (growing it row by row copied it ~log2 m
  // times, 4 % of an SI design).
  void reserve_rows(std::size_t rows) {
    if (tab_.capacity() < rows * w_) tab_.reserve(std::max(rows * w_, 2 * tab_.capacity()));
  }

  // a (size n) over the original variables.
  void add_row(const double* a, double beta) {
    const std::size_t m = row_var_.size();
    tab_.resize((m + 1) * w_);
    double* row = &tab_[m * w_];
    for (std::size_t j = 0; j < n_; ++j) row[j] = col_var_[j] < n_ ? a[col_var_[j]] : 0.0;
    row[n_] = beta;
    express_row(row, a, tab_.data(), m, w_, row_var_.data(), n_);
    row_var_.push_back(n_ + next_slack_++);
  }

  // Optimizes; false if unbounded, infeasible or the pivot limit is hit.
  bool solve(std::size_t max_pivots = 20000) noexcept {
    const std::size_t m = row_var_.size();
    std::size_t degenerate_run = 0;
    for (std::size_t pivots = 0; pivots < max_pivots; ++pivots) {
      const bool bland = degenerate_run > 50;  // as in lp_maximize: Bland's rule cannot cycle
      // Dual phase: a negative right-hand side, the one farthest from its row's hyperplane
      // (rhs^2 / (1 + |row|^2), the slack's own 1 included): the most negative rhs alone took ~10x
      // the pivots on wide bands (rows of near-parallel columns, scaled very differently after
      // many pivots).
      std::size_t r = m;
      double farthest = 0.0;
      for (std::size_t i = 0; i < m; ++i) {
        const double rhs = tab_[i * w_ + n_];
        if (!(rhs < -feasible_eps_)) continue;
        if (bland) {
          if (r == m || row_var_[i] < row_var_[r]) r = i;
          continue;
        }
        const double d = rhs * rhs / norm_squared(&tab_[i * w_], n_);
        if (r == m || d > farthest) {
          r = i;
          farthest = d;
        }
      }
      if (r < m) {
        double step = 0.0;
        const std::size_t s = dual_entering(r, bland, step);
        if (s == n_) return false;  // infeasible
        degenerate_run = step <= 1e-15 ? degenerate_run + 1 : 0;
        pivot(r, s);
        continue;
      }
      // Primal phase: a positive reduced cost.
      const std::size_t s = primal_entering(bland);
      if (s == n_) {
        value_ = -obj_[n_];
        return std::isfinite(value_);
      }
      double ratio = 0.0;
      r = primal_leaving(s, bland, ratio);
      if (r == m) return false;  // unbounded
      degenerate_run = ratio <= 1e-14 ? degenerate_run + 1 : 0;
      pivot(r, s);
    }
    return false;
  }
  double value() const noexcept { return value_; }
  // The optimal x (size n).
  const std::vector<double>& x() {
    xrow_.assign(n_, 0.0);
    for (std::size_t i = 0; i < row_var_.size(); ++i)
      if (row_var_[i] < n_) xrow_[row_var_[i]] = std::max(tab_[i * w_ + n_], 0.0);
    return xrow_;
  }

 private:
  static constexpr double eps = 1e-11;         // a reduced cost that counts as positive
  static constexpr double pivot_eps = 1e-9;    // the smallest pivot element accepted
  static constexpr double harris_tol = 1e-12;  // the dual ratio test's relaxation (< eps)

  // The dual ratio test on row r (the smallest d_j / t_rj over t_rj < 0; among ties the largest
  // |t_rj|, or with Bland the smallest label); n_ if none. step: the ratio. Outside Bland's rule,
  // Harris's two passes: the largest |t_rj| among the ratios up to the smallest one with the
  // reduced costs relaxed by harris_tol (so a d_j may end at most harris_tol above 0, below eps): a
  // tiny pivot, which the exact minimum often is among near-parallel columns, blows up the
  // tableau's rounding.
  std::size_t dual_entering(std::size_t r, bool bland, double& step) const noexcept {
    std::size_t s = n_;
    const double* row = &tab_[r * w_];
    if (!bland) {
      const double bound = harris_bound(row, obj_.data(), n_, pivot_eps, harris_tol);
      s = harris_entering(row, obj_.data(), n_, pivot_eps, bound);
      if (s < n_) step = std::min(obj_[s], 0.0) / row[s];
      return s;
    }
    for (std::size_t j = 0; j < n_; ++j) {
      const double t = tab_[r * w_ + j];
      if (t >= -pivot_eps) continue;
      const double q = std::min(obj_[j], 0.0) / t;
      const bool tie = s != n_ && q <= step + 1e-15;
      if (s == n_ || q < step - 1e-15 || (tie && (bland ? col_var_[j] < col_var_[s] : t < tab_[r * w_ + s]))) {
        s = j;
        step = q;
      }
    }
    return s;
  }
  // The entering column: the largest reduced cost above eps, or with Bland the smallest label.
  std::size_t primal_entering(bool bland) const noexcept {
    if (!bland) return first_largest(obj_.data(), n_, eps);
    std::size_t s = n_;
    double best = eps;
    for (std::size_t j = 0; j < n_; ++j) {
      if (obj_[j] <= eps) continue;
      if (bland ? (s == n_ || col_var_[j] < col_var_[s]) : obj_[j] > best) {
        best = obj_[j];
        s = j;
      }
    }
    return s;
  }
  // The ratio test on column s (among ties the largest pivot, or with Bland the smallest label);
  // the row count if unbounded.
  std::size_t primal_leaving(std::size_t s, bool bland, double& ratio) const noexcept {
    const std::size_t m = row_var_.size();
    std::size_t r = m;
    for (std::size_t i = 0; i < m; ++i) {
      const double a = tab_[i * w_ + s];
      if (a <= pivot_eps) continue;
      const double q = std::max(tab_[i * w_ + n_], 0.0) / a;
      if (r == m || q < ratio - 1e-13) {
        r = i;
        ratio = q;
      } else if (q <= ratio + 1e-13 && (bland ? row_var_[i] < row_var_[r] : a > tab_[r * w_ + s])) {
        r = i;
        ratio = std::min(ratio, q);
      }
    }
    return r;
  }
  void pivot(std::size_t r, std::size_t s) noexcept {
    const std::size_t m = row_var_.size();
    const double p = tab_[r * w_ + s];
    double* pr = &tab_[r * w_];
    divide_row(pr, w_, p);
    pr[s] = 1.0 / p;
    eliminate(tab_.data(), m, w_, r, s, p);
    eliminate_row(obj_.data(), pr, w_, s, p);
    const std::size_t tmp = col_var_[s];
    col_var_[s] = row_var_[r];
    row_var_[r] = tmp;
  }
  std::size_t n_, w_, next_slack_ = 0;
  double feasible_eps_;
  std::vector<double> tab_, obj_;
  std::vector<std::size_t> col_var_, row_var_;
  std::vector<double> xrow_;
  double value_ = 0.0;
};

}  // namespace posicast::detail
