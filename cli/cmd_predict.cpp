// posicast predict: residual vibration of a move through the drive, three ways.
#include <cmath>
#include <memory>

#include <fmt/format.h>

#include "commands.hpp"
#include "options.hpp"

namespace posicast::cli {

namespace {
nlohmann::json optional_json(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}
}  // namespace

void add_predict_command(CLI::App& app) {
  struct Opts {
    ModeOptions mode;
    ShaperOptions shaper;
    DriveOptions drive;
    double step = 0.0;
    std::string command;
    std::string interp = "hold";
    bool json = false;
    CLI::Option* step_opt = nullptr;
    CLI::Option* command_opt = nullptr;
  };
  auto o = std::make_shared<Opts>();
  auto* sub = app.add_subcommand("predict", "predict the residual vibration a move leaves");
  o->mode.add(*sub);
  o->shaper.add(*sub, "--shaper", "zv");
  o->step_opt = sub->add_option("--step", o->step, "step command of height H at t = 0")
                    ->check(number(check::finite));
  o->command_opt = sub->add_option("--command", o->command, "command CSV file (header, then rows t,u)");
  o->step_opt->excludes(o->command_opt);
  sub->add_option("--interp", o->interp, "how CSV rows join: hold or linear")
      ->check(CLI::IsMember({"hold", "linear"}))
      ->needs(o->command_opt)
      ->capture_default_str();
  o->drive.add(*sub);
  sub->add_flag("--json", o->json, "print one JSON object");
  sub->callback([o] {
    Move move;
    move.mode = o->mode.mode();
    move.shaper = o->shaper.type;
    if (o->step_opt->count() > 0) {
      move.command = PiecewiseLinear::step(o->step);
    } else if (o->command_opt->count() > 0) {
      std::vector<double> t;
      std::vector<double> u;
      for (const auto& s : read_samples(o->command)) {
        t.push_back(s.t);
        u.push_back(s.u);
      }
      move.command = PiecewiseLinear::from_samples(t, u, parse_interp(o->interp));
    } else {
      throw Error("one of --step H or --command FILE is required");
    }
    o->drive.apply(move, move.command.final_value());
    const Prediction p = predict(move);

    if (o->json) {
      print_json({{"mode", to_json(move.mode)},
                  {"shaper", {{"type", move.shaper}, {"impulses", to_json(make_shaper(move.shaper, move.mode))}}},
                  {"H", p.H},
                  {"deadzone", move.deadzone},
                  {"inverse", optional_json(move.inverse)},
                  {"rate_limit", optional_json(move.rate_limit)},
                  {"K", optional_json(p.K)},
                  {"plant", o->drive.plant},
                  {"r_value", p.r.magnitude()},
                  {"r_phase", p.r.phase()},
                  {"r_over_H", p.H != 0.0 ? nlohmann::json(p.r.magnitude() / std::abs(p.H)) : nlohmann::json(nullptr)},
                  {"closed_form", optional_json(p.closed_form)},
                  {"closed_form_equation", p.closed_form_equation.empty() ? nlohmann::json(nullptr) : nlohmann::json(p.closed_form_equation)},
                  {"ratio", optional_json(p.ratio)},
                  {"closed_form_ratio", optional_json(p.closed_form_ratio)},
                  {"simulated", p.simulated},
                  {"p_unit", p.p_unit},
                  {"tf", p.r.tf}});
      return;
    }
    fmt::print("move: {} shaper, H = {:.6g}, d = {:.6g}", move.shaper, p.H, move.deadzone);
    if (move.inverse) fmt::print(", inverse d_m = {:.6g}", *move.inverse);
    if (move.rate_limit) fmt::print(", rate limit {:.6g}/s (K = {:.4g})", *move.rate_limit, *p.K);
    fmt::print("\nmode: wn = {:.6g} rad/s, zeta = {:.6g}\n", move.mode.wn(), move.mode.zeta());
    fmt::print("R-value      |R| = {:.9g}  (|R|/H = {:.6g}, phase {:.4f} rad, t_f = {:.6g} s)\n",
               p.r.magnitude(), p.H != 0.0 ? p.r.magnitude() / std::abs(p.H) : 0.0, p.r.phase(), p.r.tf);
    if (p.closed_form)
      fmt::print("closed form  |R| = {:.9g}  (eq. {})\n", *p.closed_form, p.closed_form_equation);
    else
      fmt::print("closed form  none: the paper does not solve this configuration\n");
    fmt::print("simulated    residual/P_unit = {:.9g}\n", p.simulated);
    if (p.ratio) fmt::print("eq. (16)     P^_ynp/(H P^_unit) = {:.6g}\n", *p.ratio);
  });
}

}  // namespace posicast::cli
