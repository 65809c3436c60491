#include "posicast/sim/crane.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "posicast/analysis/check.hpp"
#include "posicast/analysis/exact_chain.hpp"
#include "posicast/rt/actuator.hpp"

namespace posicast {

namespace {
const CraneParams& validated(const CraneParams& p) {
  require(check::positive(p.cable_length), "cable length");
  if (p.cable_length < 0.05 || p.cable_length > 500.0)
    throw Error(fmt::format("cable length must be in [0.05, 500] m, got {}", p.cable_length));
  require(check::positive(p.gravity), "gravity");
  require(check::damping_ratio(p.zeta), "zeta");
  require(check::positive(p.max_speed), "max speed H");
  require(check::positive(p.K), "K");
  require(check::positive(p.camera_hz), "camera rate");
  if (p.camera_hz > 1000.0) throw Error(fmt::format("camera rate must be at most 1000 Hz, got {}", p.camera_hz));
  if (p.drive_lag && !(*p.drive_lag >= 1e-3 && *p.drive_lag <= 100.0))
    throw Error(fmt::format("drive lag must be in [0.001, 100] s, got {}", *p.drive_lag));
  require(check::non_negative(p.noise), "camera noise");
  if (p.noise > 1e3) throw Error(fmt::format("camera noise must be at most 1000 m, got {}", p.noise));
  require(check::non_negative(p.settle_margin), "settle margin");
  require(check::positive(p.window_periods), "window length");
  DormandPrince(3, p.ode);  // checks the ODE tolerances and steps
  return p;
}
}  // namespace

VirtualCrane::VirtualCrane(CraneParams params)
    : p_(validated(params)), mode_(std::sqrt(p_.gravity / p_.cable_length), p_.zeta),
      rate_(rate_limit_for_K(p_.K, p_.max_speed, mode_.period()).value()) {}

CraneRun VirtualCrane::run(const PiecewiseLinear& command, double d, std::optional<double> d_m,
                           std::mt19937_64& rng, std::optional<double> trace_dt) const {
  CraneRun out;
  const std::vector<PiecewiseLinear> stage = stages(drive_chain({d_m, d, rate_}), command);
  out.command = d_m ? stage.front() : command;
  out.drive = stage.back();
  out.tf = out.drive.settle_time();
  const double lag = p_.drive_lag.value_or(0.0);  // 0: the trolley follows the drive signal exactly
  const double period = mode_.damped_period();
  out.window_start = out.tf + p_.settle_margin + 10.0 * lag;
  const double t_end = out.window_start + p_.window_periods * period;

  // Integration breakpoints: every kink of the drive signal, camera frame and trace time.
  const double frame = 1.0 / p_.camera_hz;
  std::vector<double> times{0.0, t_end};
  for (const auto& k : out.drive.knots())
    if (k.t > 0.0 && k.t < t_end) times.push_back(k.t);
  const auto frames = static_cast<std::size_t>(std::floor(t_end / frame));
  for (std::size_t i = 0; i <= frames; ++i) out.camera_t.push_back(static_cast<double>(i) * frame);
  times.insert(times.end(), out.camera_t.begin(), out.camera_t.end());
  if (trace_dt) {
    require(check::positive(*trace_dt), "trace step");
    const auto n = static_cast<std::size_t>(std::floor(t_end / *trace_dt));
    for (std::size_t i = 0; i <= n; ++i) out.trace_t.push_back(static_cast<double>(i) * *trace_dt);
    times.insert(times.end(), out.trace_t.begin(), out.trace_t.end());
  }
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());

  const double L = p_.cable_length;
  const double w2 = p_.gravity / L;
  const double c = 2.0 * p_.zeta * std::sqrt(w2);
  // State: trolley velocity v, swing angle theta, theta'. Without lag v follows the drive exactly.
  double y[3] = {0.0, 0.0, 0.0};
  double u0 = 0.0;     // drive signal at the start of the current interval
  double slope = 0.0;  // and its slope there (the signal is straight between breakpoints)
  double ta = 0.0;
  const DormandPrince::Rhs rhs = [&](double t, const double* s, double* ds) {
    const double u = u0 + slope * (t - ta);
    const double a = lag > 0.0 ? (u - s[0]) / lag : slope;
    ds[0] = a;
    ds[1] = s[2];
    ds[2] = -w2 * std::sin(s[1]) - c * s[2] - a / L * std::cos(s[1]);
  };
  DormandPrince ode(3, p_.ode);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::size_t cam = 0;
  std::size_t tr = 0;
  auto record = [&](double t) {
    const double swing = L * std::sin(y[1]);
    if (cam < out.camera_t.size() && out.camera_t[cam] == t) {
      out.camera_swing.push_back(swing + p_.noise * noise(rng));
      ++cam;
    }
    if (tr < out.trace_t.size() && out.trace_t[tr] == t) {
      out.trace_trolley_velocity.push_back(y[0]);
      out.trace_swing.push_back(swing);
      out.trace_payload_velocity.push_back(y[0] + L * y[2] * std::cos(y[1]));
      ++tr;
    }
  };
  record(0.0);
  for (std::size_t i = 0; i + 1 < times.size(); ++i) {
    ta = times[i];
    const double tb = times[i + 1];
    u0 = out.drive(ta);
    slope = (out.drive.left(tb) - u0) / (tb - ta);
    if (lag == 0.0) y[0] = u0;
    ode.integrate(rhs, ta, tb, y);
    if (lag == 0.0) y[0] = out.drive(tb);
    record(tb);
  }
  return out;
}

}  // namespace posicast
