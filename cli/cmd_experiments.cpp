// posicast sweep / crane: the data of the paper's figures, from theory and the virtual crane.
#include <memory>

#include <fmt/format.h>

#include "commands.hpp"
#include "options.hpp"

namespace posicast::cli {

namespace {
nlohmann::json fit_json(const SinusoidFit& f) {
  return {{"amplitude", f.amplitude}, {"amplitude_sigma", f.amplitude_sigma}, {"wd", f.wd},
          {"wd_sigma", f.wd_sigma},   {"zeta", f.zeta},  {"zeta_sigma", f.zeta_sigma},
          {"freq_hz", f.wn / (2.0 * M_PI)}, {"residual_rms", f.residual_rms}, {"samples", f.samples}};
}

nlohmann::json crane_json(const CraneParams& c) {
  return {{"cable_length_m", c.cable_length}, {"gravity", c.gravity}, {"zeta", c.zeta},
          {"max_speed_m_s", c.max_speed}, {"K", c.K}, {"rate_limit_m_s2", c.rate_limit()},
          {"drive_lag_s", c.drive_lag}, {"camera_hz", c.camera_hz}, {"noise_m", c.noise},
          {"freq_hz", c.mode().freq_hz()}, {"period_s", c.mode().period()},
          {"window_periods", c.window_periods}, {"ode_rtol", c.ode.rtol}, {"ode_atol", c.ode.atol}};
}
}  // namespace

void add_sweep_command(CLI::App& app) {
  struct Opts {
    std::string figure;
    std::string out;
    int points = 0;
  };
  auto o = std::make_shared<Opts>();
  auto* sub = app.add_subcommand("sweep", "write the data of a theory figure (closed form and numeric R-value)");
  sub->add_option("figure", o->figure, "fig4, fig9 (both panels), fig9a, fig9b, fig14 or fig15")
      ->required()
      ->check(CLI::IsMember(sweep_names()));
  sub->add_option("--out", o->out, "output CSV")->required();
  sub->add_option("--points", o->points, "grid points along d/H (or D/H); default per figure")
      ->check(CLI::Range(2, 100000));
  sub->callback([o] {
    const Table t = sweep(o->figure, o->points);
    write_csv(t, o->out);
    double worst = 0.0;  // the two columns must agree: report how well
    const std::size_t cf = t.columns.size() - 2;
    for (const auto& r : t.rows)
      worst = std::max(worst, std::abs(std::get<double>(r[cf]) - std::get<double>(r[cf + 1])));
    fmt::print("{}: {} rows to {}; largest |closed form - numeric| = {:.3g}\n", o->figure, t.rows.size(), o->out, worst);
  });
}

void add_crane_command(CLI::App& app) {
  struct Opts {
    std::string experiment;
    std::uint64_t seed = 1;
    bool json = false;
    std::string out;
    CraneParams crane;
    double d_over_H = 0.25;
    int points = 11;
  };
  auto o = std::make_shared<Opts>();
  auto* sub = app.add_subcommand("crane", "run the paper's experiments on the virtual 10-ton bridge crane");
  sub->add_option("--experiment", o->experiment, "deadzone (Fig. 11), mitigation (Fig. 16) or trace (Fig. 10)")
      ->required()
      ->check(CLI::IsMember({"deadzone", "mitigation", "trace"}));
  sub->add_option("--seed", o->seed, "seed of the camera noise")->capture_default_str();
  sub->add_option("--out", o->out, "CSV of the trials (or of the trace)");
  sub->add_flag("--json", o->json, "print one JSON object");
  CraneParams& c = o->crane;
  sub->add_option("--cable-length", c.cable_length, "m")->check(number(check::positive))->capture_default_str();
  sub->add_option("--max-speed", c.max_speed, "H, m/s")->check(number(check::positive))->capture_default_str();
  sub->add_option("--K", c.K, "drive acceleration limit as K = T/t_r")->check(number(check::positive))->capture_default_str();
  sub->add_option("--zeta", c.zeta, "sway damping ratio")->check(number(check::damping_ratio))->capture_default_str();
  sub->add_option("--lag", c.drive_lag, "first-order drive lag, s")->check(number(check::non_negative))->capture_default_str();
  sub->add_option("--camera-hz", c.camera_hz, "camera frame rate")->check(number(check::positive))->capture_default_str();
  sub->add_option("--noise", c.noise, "camera noise, m (1 sigma)")->check(number(check::non_negative))->capture_default_str();
  sub->add_option("--d-over-H", o->d_over_H, "dead-zone of the trace experiment, fraction of H")
      ->check(number(check::non_negative))->capture_default_str();
  sub->add_option("--points", o->points, "number of d values of the deadzone experiment")
      ->check(CLI::Range(2, 1000))->capture_default_str();
  sub->callback([o] {
    o->crane.validate();
    if (o->experiment == "trace") {
      if (o->out.empty()) throw Error("--out FILE is required for the trace experiment");
      const Table t = crane_trace(o->crane, o->seed, o->d_over_H);
      write_csv(t, o->out);
      fmt::print("trace: {} rows to {}\n", t.rows.size(), o->out);
      return;
    }
    const CraneExperiment ex = o->experiment == "deadzone"
        ? deadzone_experiment(o->crane, o->seed, o->points)
        : mitigation_experiment(o->crane, o->seed, {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0},
                                {0.1, 0.2, 0.3, 0.5, -0.1, -0.2, -0.3, -0.5});
    if (!o->out.empty()) write_csv(trials_table(ex), o->out);
    if (o->json) {
      nlohmann::json trials = nlohmann::json::array();
      for (const auto& t : ex.trials)
        trials.push_back({{"d_over_H", t.d_over_H}, {"E", t.E ? nlohmann::json(*t.E) : nlohmann::json(nullptr)},
                          {"measured", t.measured}, {"uncertainty", t.uncertainty}, {"theory", t.theory},
                          {"theory_linear", t.theory_linear}, {"amplitude_m", t.fit.amplitude},
                          {"amplitude_sigma_m", t.fit.amplitude_sigma}});
      print_json({{"experiment", o->experiment}, {"seed", ex.seed}, {"crane", crane_json(ex.crane)},
                  {"unit", fit_json(ex.unit)}, {"trials", trials}});
      return;
    }
    fmt::print("{} experiment, seed {}: unit step swing {:.4f} m +- {:.2g} (identified {:.4f} Hz, zeta {:.4f})\n",
               o->experiment, ex.seed, ex.unit.amplitude, ex.unit.amplitude_sigma, ex.unit.wn / (2 * M_PI), ex.unit.zeta);
    fmt::print("{:>8} {:>6} {:>9} {:>9} {:>9} {:>9}\n", "d/H", "E", "measured", "+-95%", "theory", "linear");
    for (const auto& t : ex.trials)
      fmt::print("{:8.3f} {:>6} {:9.4f} {:9.4f} {:9.4f} {:9.4f}\n", t.d_over_H,
                 t.E ? fmt::format("{:.2f}", *t.E) : std::string("-"), t.measured, t.uncertainty, t.theory, t.theory_linear);
  });
}

}  // namespace posicast::cli
