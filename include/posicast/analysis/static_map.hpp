#pragma once
// A memoryless piecewise-affine map y = f(x) with f(0) = 0, applied exactly to piecewise-linear
// signals: segments are split where they cross a breakpoint, so the result is exact.
// Contract: construction throws Error unless f(0) = 0 and the pieces match the breakpoints;
// evaluation is noexcept, O(log breakpoints); apply() is O(knots + crossings).
#include <vector>

#include "posicast/analysis/piecewise_linear.hpp"

namespace posicast {

class StaticMap {
 public:
  struct Piece {
    double slope = 1.0;
    double offset = 0.0;
    double operator()(double x) const noexcept { return slope * x + offset; }
  };
  // breaks sorted strictly increasing; pieces.size() == breaks.size() + 1 (piece j holds on
  // (breaks[j-1], breaks[j])); at_break[j] is f(breaks[j]). Throws Error if f(0) != 0.
  StaticMap(std::vector<double> breaks, std::vector<Piece> pieces, std::vector<double> at_break);
  static StaticMap identity();

  double operator()(double x) const noexcept;
  PiecewiseLinear apply(const PiecewiseLinear& x) const;

 private:
  const Piece& piece_around(double x) const noexcept;  // the piece whose open interval holds x
  std::vector<double> breaks_;
  std::vector<Piece> pieces_;
  std::vector<double> at_break_;
};

}  // namespace posicast
