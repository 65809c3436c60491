#include "commands/crane.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

namespace posicast::cli {

namespace {
constexpr double two_pi = 2.0 * std::numbers::pi;

nlohmann::json fit_json(const SinusoidFit& f) {
  return {{"amplitude", f.amplitude}, {"amplitude_sigma", f.amplitude_sigma}, {"wd", f.wd},
          {"wd_sigma", f.wd_sigma},   {"zeta", f.zeta},  {"zeta_sigma", f.zeta_sigma},
          {"freq_hz", f.wn / (two_pi)}, {"residual_rms", f.residual_rms}, {"samples", f.samples}};
}

nlohmann::json crane_json(const VirtualCrane& crane) {
  const CraneParams& c = crane.params();
  return {{"cable_length_m", c.cable_length}, {"gravity", c.gravity}, {"zeta", c.zeta},
          {"max_speed_m_s", c.max_speed}, {"K", c.K}, {"rate_limit_m_s2", crane.rate_limit()},
          {"drive_lag_s", to_json(c.drive_lag)}, {"camera_hz", c.camera_hz}, {"noise_m", c.noise},
          {"freq_hz", crane.mode().freq_hz()}, {"period_s", crane.mode().period()},
          {"window_periods", c.window_periods}, {"ode_rtol", c.ode.rtol}, {"ode_atol", c.ode.atol}};
}
}  // namespace

std::span<const CraneExperimentKind> crane_experiments() noexcept {
  static constexpr CraneExperimentKind kinds[] = {CraneExperimentKind::deadzone, CraneExperimentKind::mitigation,
                                                  CraneExperimentKind::trace};
  return kinds;
}

std::string_view crane_experiment_name(CraneExperimentKind kind) noexcept {
  switch (kind) {
    case CraneExperimentKind::deadzone: return "deadzone";
    case CraneExperimentKind::mitigation: return "mitigation";
    case CraneExperimentKind::trace: return "trace";
  }
  return "?";
}

Report crane_report(const CraneRequest& r) {
  const VirtualCrane crane(r.crane);
  Report rep;
  if (r.experiment == CraneExperimentKind::trace) {
    if (!r.out) throw Error("--out FILE is required for the trace experiment");
    const Table t = crane_trace(crane, r.seed, r.d_over_H);
    write_csv(t, *r.out);
    rep.json = {{"experiment", "trace"}, {"out", *r.out}, {"rows", t.rows.size()}};
    rep.text = fmt::format("trace: {} rows to {}\n", t.rows.size(), *r.out);
    return rep;
  }
  const bool deadzone = r.experiment == CraneExperimentKind::deadzone;
  const std::string_view name = crane_experiment_name(r.experiment);
  const CraneExperiment ex = deadzone ? deadzone_experiment(crane, r.seed, r.points) : mitigation_experiment(crane, r.seed);
  if (r.out) write_csv(trials_table(ex), *r.out);
  nlohmann::json trials = nlohmann::json::array();
  for (const auto& t : ex.trials)
    trials.push_back({{"d_over_H", t.d_over_H}, {"E", to_json(t.E)}, {"measured", t.measured},
                      {"uncertainty", t.uncertainty}, {"theory", t.theory}, {"theory_linear", t.theory_linear},
                      {"amplitude_m", t.fit.amplitude}, {"amplitude_sigma_m", t.fit.amplitude_sigma}});
  rep.json = {{"experiment", name}, {"seed", ex.seed}, {"crane", crane_json(crane)},
              {"unit", fit_json(ex.unit)}, {"trials", trials}};
  std::string& s = rep.text;
  s = fmt::format("{} experiment, seed {}: unit step swing {:.4f} m +- {:.2g} (identified {:.4f} Hz, zeta {:.4f})\n",
                  name, ex.seed, ex.unit.amplitude, ex.unit.amplitude_sigma,
                  ex.unit.wn / two_pi, ex.unit.zeta);
  s += fmt::format("{:>8} {:>6} {:>9} {:>9} {:>9} {:>9}\n", "d/H", "E", "measured", "+-95%", "theory", "linear");
  for (const auto& t : ex.trials)
    s += fmt::format("{:8.3f} {:>6} {:9.4f} {:9.4f} {:9.4f} {:9.4f}\n", t.d_over_H,
                     t.E ? fmt::format("{:.2f}", *t.E) : std::string("-"), t.measured, t.uncertainty, t.theory,
                     t.theory_linear);
  return rep;
}

}  // namespace posicast::cli
