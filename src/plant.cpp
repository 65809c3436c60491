#include "posicast/plant.hpp"

#include <cmath>
#include <limits>

#include "posicast/error.hpp"

namespace posicast {

SecondOrderPlant::SecondOrderPlant(const Mode& mode, double b1, double b0)
    : mode_(mode), b1_(b1), b0_(b0) {
  require(check::finite(b1), "plant numerator b1");
  require(check::finite(b0), "plant numerator b0");
}

SecondOrderPlant SecondOrderPlant::crane_payload(const Mode& mode) {  // eq. (15)
  return SecondOrderPlant(mode, 2.0 * mode.sigma(), mode.wn() * mode.wn());
}

SecondOrderPlant SecondOrderPlant::oscillator(const Mode& mode) {
  return SecondOrderPlant(mode, 0.0, mode.wn() * mode.wn());
}

// x(tau) = e^{A tau} (x0 - xp(0)) + xp(tau), with xp the exact response to the affine input
// u0 + m s: xp = [(u0 + m s)/wn^2 - 2 sigma m/wn^4, m/wn^2], and for eigenvalues -sigma +- i wd
// e^{A tau} = e^{-sigma tau} [cos(wd tau) I + sin(wd tau)/wd (A + sigma I)].
PlantState SecondOrderPlant::advance(const PlantState& x, double tau, double u0,
                                     double m) const noexcept {
  const double w2 = mode_.wn() * mode_.wn();
  const double sg = mode_.sigma();
  const double wd = mode_.wd();
  const double p1 = u0 / w2 - 2.0 * sg * m / (w2 * w2);
  const double p2 = m / w2;
  const double d1 = x.x1 - p1;
  const double d2 = x.x2 - p2;
  const double e = std::exp(-sg * tau);
  const double c = e * std::cos(wd * tau);
  const double s = e * std::sin(wd * tau) / wd;
  return {c * d1 + s * (sg * d1 + d2) + p1 + m * tau / w2,
          c * d2 + s * (-w2 * d1 - sg * d2) + p2};
}

namespace {
struct Segment {
  double ta, tb, ua, m;
};

std::vector<Segment> segments(const PiecewiseLinear& u) {
  const auto& k = u.knots();
  std::vector<Segment> out;
  for (std::size_t i = 0; i + 1 < k.size(); ++i)
    if (k[i + 1].t > k[i].t)
      out.push_back({k[i].t, k[i + 1].t, k[i].y, (k[i + 1].y - k[i].y) / (k[i + 1].t - k[i].t)});
  if (!k.empty())
    out.push_back({k.back().t, std::numeric_limits<double>::infinity(), k.back().y, 0.0});
  return out;
}

// Calls visit(state) for each time in `times` (non-decreasing), marching segment by segment.
template <class Visit>
void march(const SecondOrderPlant& g, const PiecewiseLinear& u, std::span<const double> times,
           Visit visit) {
  const auto segs = segments(u);
  PlantState x{};
  std::size_t s = 0;
  double tx = segs.empty() ? 0.0 : segs.front().ta;
  for (double T : times) {
    if (segs.empty() || T <= tx) {
      visit(x);  // before the input starts (or at the current time): nothing to advance
      continue;
    }
    while (T > segs[s].tb) {
      const Segment& sg = segs[s];
      x = g.advance(x, sg.tb - tx, sg.ua + sg.m * (tx - sg.ta), sg.m);
      tx = sg.tb;
      ++s;
    }
    const Segment& sg = segs[s];
    x = g.advance(x, T - tx, sg.ua + sg.m * (tx - sg.ta), sg.m);
    tx = T;
    visit(x);
  }
}
}  // namespace

PlantState SecondOrderPlant::simulate(const PiecewiseLinear& u, double t) const {
  require(check::finite(t), "simulation time");
  PlantState out{};
  const double times[1] = {t};
  march(*this, u, times, [&](const PlantState& x) { out = x; });
  return out;
}

std::vector<double> SecondOrderPlant::response(const PiecewiseLinear& u,
                                               std::span<const double> times) const {
  for (std::size_t i = 0; i < times.size(); ++i) {
    require(check::finite(times[i]), "response time");
    if (i > 0 && times[i] < times[i - 1]) throw Error("response times must not decrease");
  }
  std::vector<double> y;
  y.reserve(times.size());
  march(*this, u, times, [&](const PlantState& x) { y.push_back(output(x)); });
  return y;
}

Residual SecondOrderPlant::residual(const PlantState& x, double u_final) const noexcept {
  const double w2 = mode_.wn() * mode_.wn();
  const double sg = mode_.sigma();
  const double d1 = x.x1 - u_final / w2;  // deviation from the steady state [u/wn^2, 0]
  const double d2 = x.x2;
  const double alpha = b0_ * d1 + b1_ * d2;
  const double beta = (b0_ * (sg * d1 + d2) + b1_ * (-w2 * d1 - sg * d2)) / mode_.wd();
  return {std::hypot(alpha, beta), std::atan2(-beta, alpha)};
}

double SecondOrderPlant::p_unit() const noexcept { return residual(PlantState{}, 1.0).amplitude; }

PlantStream::Coefficients PlantStream::coefficients(const SecondOrderPlant& plant, double dt) {
  require(check::positive(dt), "dt");
  // e^{A dt} - I = (e^{-sigma dt} cos(wd dt) - 1) I + e^{-sigma dt} sin(wd dt)/wd (A + sigma I),
  // in long double and without cancellation: e cos - 1 = expm1(-sigma dt) cos - 2 sin^2(wd dt/2).
  using ld = long double;
  const Mode& m = plant.mode();
  const ld w2 = static_cast<ld>(m.wn()) * static_cast<ld>(m.wn());
  const ld sg = m.sigma();
  const ld th = static_cast<ld>(m.wd()) * static_cast<ld>(dt);
  const ld half = std::sin(th / 2);
  const ld cm1 = std::expm1(-sg * static_cast<ld>(dt)) * std::cos(th) - 2 * half * half;
  const ld s = std::exp(-sg * static_cast<ld>(dt)) * std::sin(th) / static_cast<ld>(m.wd());
  Coefficients k{};
  k.d[0][0] = static_cast<double>(cm1 + s * sg);
  k.d[0][1] = static_cast<double>(s);
  k.d[1][0] = static_cast<double>(-s * w2);
  k.d[1][1] = static_cast<double>(cm1 - s * sg);
  k.gamma[0] = static_cast<double>(-(cm1 + s * sg) / w2);  // Gamma = A^{-1}(Phi - I) B
  k.gamma[1] = static_cast<double>(s);
  k.c[0] = plant.output({1.0, 0.0});
  k.c[1] = plant.output({0.0, 1.0});
  return k;
}

}  // namespace posicast
