#include "posicast/sim/ode.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "posicast/analysis/check.hpp"

namespace posicast {

DormandPrince::DormandPrince(std::size_t n, OdeOptions options)
    : n_(n), opt_(options), h_(options.initial_step), tmp_(n), y5_(n) {
  require(check::positive(opt_.rtol), "ODE rtol");
  require(check::positive(opt_.atol), "ODE atol");
  require(check::positive(opt_.initial_step), "ODE initial step");
  require(check::positive(opt_.max_step), "ODE max step");
  for (auto& k : k_) k.assign(n, 0.0);
}

void DormandPrince::integrate(const Rhs& f, double t0, double t1, double* y) {
  // Dormand & Prince (1980) coefficients.
  constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
  constexpr double a21 = 1.0 / 5;
  constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
  constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
  constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
  constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                   a65 = -5103.0 / 18656;
  constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84;
  // Error weights: fifth-order minus embedded fourth-order solution.
  constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200, e6 = 22.0 / 525,
                   e7 = -1.0 / 40;
  if (!(t1 >= t0)) throw Error(fmt::format("ODE: end time {} is before start time {}", t1, t0));
  double t = t0;
  std::size_t steps = 0;
  auto stage = [&](double tt, std::initializer_list<std::pair<int, double>> terms, double h, int out) {
    for (std::size_t i = 0; i < n_; ++i) {
      double s = y[i];
      for (const auto& [k, a] : terms) s += h * a * k_[k][i];
      tmp_[i] = s;
    }
    f(tt, tmp_.data(), k_[out].data());
  };
  while (t < t1) {
    if (++steps > opt_.max_steps)
      throw Error(
          fmt::format("ODE: more than {} steps from t = {:.6g} to {:.6g} s (stopped at t = {:.6g} s, step {:.3g} s)",
                      opt_.max_steps, t0, t1, t, h_));
    // At least 16 ulps of t, so that t + h advances at any scale (at t = 1e15 one ulp is 0.125 s).
    const double resolved = 16.0 * (std::nextafter(std::abs(t), INFINITY) - std::abs(t));
    double h = std::min(std::max(std::min(h_, opt_.max_step), resolved), t1 - t);
    const bool last = h >= t1 - t;
    f(t, y, k_[0].data());
    stage(t + c2 * h, {{0, a21}}, h, 1);
    stage(t + c3 * h, {{0, a31}, {1, a32}}, h, 2);
    stage(t + c4 * h, {{0, a41}, {1, a42}, {2, a43}}, h, 3);
    stage(t + c5 * h, {{0, a51}, {1, a52}, {2, a53}, {3, a54}}, h, 4);
    stage(t + h, {{0, a61}, {1, a62}, {2, a63}, {3, a64}, {4, a65}}, h, 5);
    for (std::size_t i = 0; i < n_; ++i)
      y5_[i] = y[i] + h * (b1 * k_[0][i] + b3 * k_[2][i] + b4 * k_[3][i] + b5 * k_[4][i] + b6 * k_[5][i]);
    f(t + h, y5_.data(), k_[6].data());
    double err = 0.0;
    for (std::size_t i = 0; i < n_; ++i) {
      const double e =
          h * (e1 * k_[0][i] + e3 * k_[2][i] + e4 * k_[3][i] + e5 * k_[4][i] + e6 * k_[5][i] + e7 * k_[6][i]);
      if (!std::isfinite(y5_[i]) || !std::isfinite(e)) throw Error("ODE: the solution is not finite");
      const double scale = opt_.atol + opt_.rtol * std::max(std::abs(y[i]), std::abs(y5_[i]));
      err = std::max(err, std::abs(e) / scale);  // (std::max would drop a NaN: checked above)
    }
    const double factor = err == 0.0 ? 5.0 : std::clamp(0.9 * std::pow(err, -0.2), 0.2, 5.0);
    if (err <= 1.0) {
      t = last ? t1 : t + h;
      std::copy(y5_.begin(), y5_.end(), y);
      ++stats_.accepted;
      if (!last) h_ = h * factor;  // a step clipped to t1 says nothing about the next one
    } else {
      ++stats_.rejected;
      h_ = h * std::max(factor, 0.2);
      if (h_ < 1e-14 * std::max(1.0, std::abs(t)))
        throw Error(
            fmt::format("ODE: step size underflow at t = {:.6g} s: the error control asks for a step of {:.3g} "
                        "s, below what times near t resolve",
                        t, h_));
    }
  }
}

}  // namespace posicast
