#include "app.hpp"

#include <iostream>
#include <memory>
#include <numbers>

#include <fmt/format.h>

#include "commands/advise.hpp"
#include "commands/export.hpp"
#include "commands/predict.hpp"
#include "commands/sensitivity.hpp"
#include "commands/shaper.hpp"
#include "commands/stream.hpp"
#include "commands/sweep.hpp"
#include "options.hpp"
#include "subcommand.hpp"

namespace posicast::cli {

namespace {

void add_shaper_command(CLI::App& app, Execution mode_) {
  struct ShaperOpts {
    ModeOptions mode;
    ShaperOptions shaper;
    std::optional<double> dt;
    GridPlacement placement = GridPlacement::split;
  };
  subcommand<ShaperOpts>(
      app, mode_, "shaper", "design a shaper of any family (one per mode, convolved) and print its impulses",
      [](CLI::App& sub, ShaperOpts& o) {
        o.mode.add(sub, true);
        o.shaper.add(sub, false);
        auto* dt = sub.add_option("--dt", o.dt, "also print the sampled taps at this step (s)")
                       ->transform(number(check::positive));
        add_choice(sub, "--placement", o.placement, placements(), placement_name, "how off-grid impulses are sampled")
            ->needs(dt);
      },
      [](const ShaperOpts& o) {
        const std::vector<Mode> modes = o.mode.modes();
        return shaper_report({modes, o.shaper.spec(modes.front()), o.dt, o.placement});
      });
}

void add_export_command(CLI::App& app, Execution mode_) {
  struct ExportOpts {
    ModeOptions mode;
    ShaperOptions shaper;
    ExportCommand r;
  };
  subcommand<ExportOpts>(
      app, mode_, "export",
      "write a shaper for where it runs: a C99 header, a Structured Text block, Klipper's, RepRapFirmware's or "
      "Marlin's settings, or JSON",
      [](CLI::App& sub, ExportOpts& o) {
        o.mode.add(sub, true);
        o.shaper.add(sub, false);
        add_choice(sub, "--format", o.r.format, export_formats(), export_format_name, "what to write")->required();
        auto* dt = sub.add_option("--dt", o.r.dt, "the sample step (s): c-header and st need it; json adds the taps")
                       ->transform(number(check::positive));
        add_choice(sub, "--placement", o.r.placement, placements(), placement_name, "how off-grid impulses are sampled")
            ->needs(dt);
        sub.add_option("--name", o.r.name, "c-header, st: the identifier (NAME_step, the function block)")
            ->capture_default_str();
        add_choice(sub, "--axis", o.r.axis, export_axes(), export_axis_name, "klipper, marlin: the axis configured");
        sub.add_option("--out", o.r.out, "write the text to this file (atomically; - for standard output)");
        auto* range = add_range(sub, "--freq-range", o.r.freq_range, rising, "frequencies in Hz with 0 < LO < HI",
                                "c-header: the scheduled shaper, NAME_step(s, u, freq_hz) with the mode in LO:HI Hz");
        for (const char* name : {"--freq", "--wn"}) range->excludes(sub.get_option(name));
        add_choice(sub, "--tracking-amplitudes", o.r.amplitudes, tracking_amplitudes_values(), tracking_amplitudes_name,
                   "the scheduled shaper's amplitudes: velocity (a crane), position, design (uncorrected)")
            ->needs(range);
      },
      [](const ExportOpts& o) {
        ExportCommand r = o.r;
        r.modes =
            r.freq_range ? std::vector{Mode(1.0, o.mode.zeta.empty() ? 0.0 : o.mode.zeta.front())} : o.mode.modes();
        r.spec = o.shaper.spec(r.modes.front());
        return export_report(r);
      });
}

// predict's options, also the move of `sweep deadzone | frequency`
struct PredictOpts {
  ModeOptions mode;
  ShaperOptions shaper;
  DriveOptions drive;
  std::optional<double> step;
  std::optional<std::string> command;
  Interp interp = Interp::hold;
  CsvColumns columns;
  RangeBox ranges;         // the worst over them too
  PlantModeOptions modal;  // predict only
};

void add_predict_command(CLI::App& app, Execution mode_) {
  subcommand<PredictOpts>(
      app, mode_, "predict", "predict the residual vibration a move leaves",
      [](CLI::App& sub, PredictOpts& o) {
        o.mode.add(sub);
        o.shaper.add(sub);
        auto* step =
            sub.add_option("--step", o.step, "step command of height H at t = 0")->transform(number(check::finite));
        auto* file = sub.add_option("--command", o.command, "command CSV file (header, then rows t,u)");
        step->excludes(file);
        add_interp(sub, o.interp, "how CSV rows join: hold or linear")->needs(file);
        add_columns(sub, o.columns, file);
        o.drive.add(sub);
        add_range_options(sub, o.ranges);
        o.modal.add(sub);
      },
      [](const PredictOpts& o) {
        const PlantModes modes = o.modal.modes(o.mode);
        const Mode plant = PlantModeOptions::plant(o.mode, modes);
        RangeBox ranges = o.ranges;
        ranges.gravity = o.mode.gravity;
        PredictRequest r{plant, o.shaper.spec(plant), StepCommand{}, o.drive.drive, ranges, modes};
        if (o.step) r.command = StepCommand{*o.step};
        else if (o.command) r.command = FileCommand{*o.command, o.interp, o.columns};
        else throw Error("one of --step H or --command FILE is required");
        return predict_report(r);
      });
}

void add_shape_command(CLI::App& app, Execution mode_) {
  struct ShapeOpts {
    ModeOptions mode;
    ShaperOptions shaper;
    StreamOptions stream;
    std::optional<double> rate_limit;
  };
  subcommand<ShapeOpts>(
      app, mode_, "shape", "shape a sampled command with the real-time filter",
      [](CLI::App& sub, ShapeOpts& o) {
        o.mode.add(sub);
        o.shaper.add(sub);
        o.stream.add(sub);
        sub.add_option("--rate-limit", o.rate_limit,
                       "the drive's rate limit (command units/s), for --placement ramp: the output then ramps at it")
            ->transform(number(check::positive));
      },
      [](const ShapeOpts& o) {
        const Mode plant = o.stream.plant(o.mode);
        return shape_report({plant, o.shaper.spec(plant), o.stream.stream(o.mode), o.rate_limit});
      });
}

void add_simulate_command(CLI::App& app, Execution mode_) {
  struct SimulateOpts {
    ModeOptions mode;
    ShaperOptions shaper;
    DriveOptions drive;
    StreamOptions stream;
    std::optional<double> tail;
    PlantModeOptions modal;
  };
  subcommand<SimulateOpts>(
      app, mode_, "simulate", "run a sampled command through shaper, drive and plant",
      [](CLI::App& sub, SimulateOpts& o) {
        o.mode.add(sub);
        o.shaper.add(sub);
        o.drive.add(sub);
        o.stream.add(sub);
        sub.add_option("--tail", o.tail,
                       "seconds simulated after the last row (default: shaper duration + "
                       "rate-limit travel + 3 periods)")
            ->transform(number(check::non_negative));
        o.modal.add(sub);
      },
      [](const SimulateOpts& o) {
        o.stream.refuse_several_modes(o.modal);
        const PlantModes modes = o.modal.modes(o.mode);
        const Mode plant = modes.any() ? PlantModeOptions::plant(o.mode, modes) : o.stream.plant(o.mode);
        return simulate_report({plant, o.shaper.spec(plant), o.drive.drive, o.stream.stream(o.mode), o.tail, modes});
      });
}

struct SweepOpts {
  SweepRequest figure;
  std::optional<SweepAxis> axis;
  PredictOpts move;
  std::optional<double> from, to;
  std::vector<const CLI::Option*> move_options;  // only for sweep deadzone | frequency
};

// sweep deadzone | frequency: the move of predict's options, its dead-zone or its plant's frequency swept
Report sweep_move_report(const SweepOpts& o) {
  const PredictOpts& m = o.move;
  const Mode plant = m.mode.mode();
  RangeBox ranges = m.ranges;
  ranges.gravity = m.mode.gravity;
  MoveSweepRequest r{{plant, m.shaper.spec(plant), StepCommand{m.step.value_or(1.0)}, m.drive.drive, ranges},
                     *o.axis,
                     o.from,
                     o.to,
                     o.figure.points.value_or(101),
                     o.figure.out,
                     o.figure.max_points};
  if (m.command) r.move.command = FileCommand{*m.command, m.interp, m.columns};
  return move_sweep_report(r);
}

void add_sweep_command(CLI::App& app, Execution mode_) {
  subcommand<SweepOpts>(
      app, mode_, "sweep",
      "write the data of a theory figure (closed form and numeric R-value), or sweep your own move's "
      "dead-zone or frequency",
      [](CLI::App& sub, SweepOpts& o) {
        std::vector<std::string> names;
        for (Figure f : figures()) names.emplace_back(figure_name(f));
        for (SweepAxis a : sweep_axes()) names.emplace_back(sweep_axis_name(a));
        sub.add_option_function<std::string>(
               "figure",
               [&o](const std::string& s) {
                 o.axis.reset();
                 if (auto f = parse_figure(s)) o.figure.figure = *f;
                 for (SweepAxis a : sweep_axes())
                   if (sweep_axis_name(a) == s) o.axis = a;
               },
               "fig4, fig9 (both panels), fig9a, fig9b, fig14, fig15, families_sensitivity, families_deadzone, "
               "error_map; or deadzone, frequency: your move (the options of predict) with d, or the plant's "
               "frequency as a ratio of the design's, swept over --from..--to")
            ->check(CLI::IsMember(names))
            ->required();
        sub.add_option("--out", o.figure.out, "output CSV")->required();
        sub.add_option("--points", o.figure.points,
                       "grid points along d/H (or D/H, or the ratio); default per figure, 101 for a move")
            ->check(CLI::Range(2, 100000));
        sub.add_option("--max-points", o.figure.max_points, "refuse a sweep of more rows (fig9a: points^2 of them)")
            ->transform(count(1))
            ->capture_default_str();
        const std::size_t before = sub.get_options().size();
        o.move.mode.add(sub);
        o.move.shaper.add(sub);
        auto* step = sub.add_option("--step", o.move.step, "step command of height H at t = 0 (default 1)")
                         ->transform(number(check::finite));
        auto* file = sub.add_option("--command", o.move.command, "command CSV file (header, then rows t,u)");
        step->excludes(file);
        add_interp(sub, o.move.interp, "how CSV rows join: hold or linear")->needs(file);
        add_columns(sub, o.move.columns, file);
        o.move.drive.add(sub);
        add_range_options(sub, o.move.ranges);
        sub.add_option("--from", o.from, "deadzone: smallest d (default 0); frequency: smallest ratio (default 0.7)")
            ->transform(number(check::non_negative));
        sub.add_option("--to", o.to,
                       "deadzone: largest d (default 1.2 |H|, H the command's final value); frequency: largest "
                       "ratio (default 1.3)")
            ->transform(number(check::non_negative));
        const auto all = sub.get_options();
        o.move_options.assign(all.begin() + static_cast<std::ptrdiff_t>(before), all.end());
      },
      [](const SweepOpts& o) {
        if (!o.axis) {  // a figure has the paper's parameters
          refuse_unused(o.move_options, fmt::format("sweep {}", figure_name(o.figure.figure)),
                        "sweep deadzone, sweep frequency");
          return sweep_report(o.figure);
        }
        return sweep_move_report(o);
      });
}

void add_sensitivity_command(CLI::App& app, Execution mode_) {
  struct SensitivityOpts {
    ModeOptions mode;
    ShaperOptions shaper;
    SensitivityRequest r;
  };
  subcommand<SensitivityOpts>(
      app, mode_, "sensitivity",
      "the shaper's residual vibration V against the frequency ratio r = w/w_design, and the band where V <= vtol",
      [](CLI::App& sub, SensitivityOpts& o) {
        o.mode.add(sub);
        o.shaper.add(sub);
        sub.get_option("--vtol")->description(
            "the band's threshold V <= vtol in (0, 1) (default 0.05); also the design's, " +
            sub.get_option("--vtol")->get_description());
        sub.add_option("--from", o.r.from, "lowest ratio r of the curve")
            ->transform(number(check::positive))
            ->capture_default_str();
        sub.add_option("--to", o.r.to, "highest ratio r of the curve")
            ->transform(number(check::positive))
            ->capture_default_str();
        sub.add_option("--points", o.r.points, "ratios on [from, to]")->transform(count(2))->capture_default_str();
        sub.add_option("--max-points", o.r.max_points, "refuse a curve of more points (about 450 bytes each)")
            ->transform(count(1))
            ->capture_default_str();
        sub.add_flag("--table", o.r.table,
                     "text: also print every r,V row (text prints a summary and the band; --json has the rows)");
      },
      [](const SensitivityOpts& o) {
        SensitivityRequest r = o.r;
        r.mode = o.mode.mode();
        ShaperOptions shaper = o.shaper;  // --vtol: the band's threshold, and the design's where the family takes it
        r.vtol = shaper.vtol.value_or(0.05);
        if (!shaper_takes_vtol(shaper.type)) shaper.vtol.reset();
        r.spec = shaper.spec(r.mode);
        return sensitivity_report(r);
      });
}

void add_advise_command(CLI::App& app, Execution mode_) {
  struct AdviseOpts {
    ModeOptions mode;
    ShaperOptions shaper;
    double step = 1.0;
    RangeBox ranges;
    std::optional<double> rate_limit, K, saturation, backlash;
  };
  subcommand<AdviseOpts>(
      app, mode_, "advise",
      "the inverse dead-zone width d_m minimizing the worst-case vibration over a dead-zone range (Sec. 4.1), "
      "also over frequency and damping ranges and through a rate limit, saturation or backlash",
      [](CLI::App& sub, AdviseOpts& o) {
        o.mode.add(sub);
        o.shaper.add(sub);
        sub.add_option("--step", o.step, "step command of height H")->transform(number(check::finite))->required();
        add_range_options(sub, o.ranges).deadzones->required();
        add_fixed_block_options(sub, {o.rate_limit, o.K, o.saturation, o.backlash}, "the plant's period");
      },
      [](const AdviseOpts& o) {
        const Mode plant = o.mode.mode();
        AdviseRequest r{plant, o.shaper.spec(plant), o.step, o.ranges.deadzones->first, o.ranges.deadzones->second};
        r.ranges = o.ranges;
        r.ranges.gravity = o.mode.gravity;
        r.drive.rate_limit = o.rate_limit, r.drive.K = o.K, r.drive.saturation = o.saturation;
        r.drive.backlash = o.backlash;
        return advise_report(r);
      });
}

}  // namespace

void add_shaping_commands(CLI::App& app, Execution mode_) {
  add_shaper_command(app, mode_);
  add_export_command(app, mode_);
  add_predict_command(app, mode_);
  add_shape_command(app, mode_);
  add_simulate_command(app, mode_);
  add_sweep_command(app, mode_);
  add_sensitivity_command(app, mode_);
  add_advise_command(app, mode_);
  add_design_command(app, mode_);
}

void add_commands(CLI::App& app, Execution mode_) {
  add_shaping_commands(app, mode_);
  add_move_commands(app, mode_);
#if POSICAST_HAS_SIM
  add_crane_commands(app, mode_);
  add_identify_commands(app, mode_);  // posicast::identify is built with posicast::sim
  add_resonance_commands(app, mode_);
#endif
}

Report run_captured(std::span<const std::string> args) {
  CLI::App app{"posicast", "posicast"};
  app.require_subcommand(1);
  Execution capture{Execution::Kind::capture, std::make_shared<std::optional<Report>>(), args.empty() ? "" : args[0]};
  add_commands(app, capture);
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them last first
  app.parse(reversed);
  if (!*capture.into) throw Error("no subcommand ran");
  return std::move(**capture.into);
}

std::vector<OptionInfo> command_options(const std::string& command) {
  CLI::App app{"posicast", "posicast"};
  add_commands(app, {Execution::Kind::dry, nullptr, command});
  const CLI::App* sub = nullptr;
  try {
    sub = app.get_subcommand(command);
  } catch (const CLI::OptionNotFound&) { throw Error("unknown subcommand '" + command + "'"); }
  std::vector<OptionInfo> out;
  for (const CLI::Option* o : sub->get_options()) {
    const std::string name = o->get_name();
    if (name == "--help" || name == "--json") continue;
    const bool flag = o->get_type_size() == 0;
    out.push_back({name, flag ? std::string() : o->get_type_name(), o->get_expected_max() > 1});
  }
  return out;
}

}  // namespace posicast::cli
