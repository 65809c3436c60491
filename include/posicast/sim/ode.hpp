#pragma once
// Adaptive, error-controlled ODE integration: the Dormand-Prince 5(4) pair with the local
// error kept below atol + rtol*|y| per component (the fifth-order solution is propagated).
// Used for models that are not linear, such as the virtual crane's nonlinear pendulum.
// Contract: n states; tolerances > 0 (else Error at construction). integrate() allocates
// nothing after construction; one integrator per thread.
#include <cstddef>
#include <functional>
#include <vector>

namespace posicast {

struct OdeOptions {
  double rtol = 1e-10;
  double atol = 1e-12;
  double initial_step = 1e-3;
  double max_step = 0.05;
  std::size_t max_steps = 10'000'000;
};

struct OdeStats {
  std::size_t accepted = 0;
  std::size_t rejected = 0;
};

class DormandPrince {
 public:
  using Rhs = std::function<void(double t, const double* y, double* dydt)>;
  DormandPrince(std::size_t n, OdeOptions options = {});

  // Advances y from t0 to t1 (t1 >= t0). The right-hand side must be smooth on [t0, t1]:
  // split integration at known discontinuities. Throws Error if the step size collapses.
  void integrate(const Rhs& f, double t0, double t1, double* y);
  const OdeStats& stats() const noexcept { return stats_; }

 private:
  std::size_t n_;
  OdeOptions opt_;
  OdeStats stats_;
  double h_;
  std::vector<double> k_[7];
  std::vector<double> tmp_, y5_;
};

}  // namespace posicast
