#pragma once
// Commands as exact piecewise-linear signals. The signal is 0 before its first knot (a move
// starts from rest, eq. 5), straight between knots, and holds its last value after the last
// knot (eq. 6). A jump is two knots at the same time; the signal is right-continuous there.
// Contract: times in s, values in command units, all finite. Construction validates and throws
// Error; evaluation is noexcept, O(log knots). Immutable values: safe to share between threads.
#include <span>
#include <vector>

namespace posicast {

struct Knot {
  double t = 0.0;
  double y = 0.0;
};

// How samples (t_k, u_k) become a continuous-time signal.
enum class Interp {
  hold,    // u_k holds from t_k until t_{k+1} (zero-order hold): a staircase
  linear,  // straight lines between samples
};

class PiecewiseLinear {
 public:
  PiecewiseLinear() = default;  // the zero signal
  // Throws Error on non-finite values, decreasing times or more than two knots at one time.
  explicit PiecewiseLinear(std::vector<Knot> knots);

  static PiecewiseLinear step(double height, double t0 = 0.0);
  // Throws Error unless t is strictly increasing, finite, and t.size() == u.size().
  static PiecewiseLinear from_samples(std::span<const double> t, std::span<const double> u, Interp interp);

  const std::vector<Knot>& knots() const noexcept { return knots_; }
  bool empty() const noexcept { return knots_.empty(); }
  double operator()(double t) const noexcept;  // value (right limit at a jump)
  double left(double t) const noexcept;        // left limit
  double final_value() const noexcept { return knots_.empty() ? 0.0 : knots_.back().y; }
  // t_f of eq. (6): the time from which the signal stays at its final value (0 if it is 0).
  double settle_time() const noexcept;

 private:
  std::vector<Knot> knots_;
};

// Builds a canonical PiecewiseLinear from knots produced by an exact operation: drops exact
// duplicates and interior knots of constant runs. Knots must already be time-ordered.
PiecewiseLinear tidy(std::vector<Knot> knots);

}  // namespace posicast
