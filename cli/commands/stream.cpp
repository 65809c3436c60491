#include "commands/stream.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <variant>
#include <vector>

#include <fmt/format.h>

#include "commands/shaper.hpp"
#include "posicast/analysis/scheduled_simulation.hpp"
#include "posicast/io/grid_input.hpp"

namespace posicast::cli {

namespace {
// The shaping filter of shape: ShaperStream, or with --placement ramp the drive's rate limit too.
std::variant<ShaperStream, RampShaperStream> shaping_filter(const Shaper& shaper, const ShapeRequest& r, double dt) {
  const bool ramp = r.io.placement == GridPlacement::ramp;
  if (ramp && !r.rate_limit) throw Error("--placement ramp needs --rate-limit: the drive's rate limit it realizes");
  if (ramp) return RampShaperStream(shaper, dt, *r.rate_limit);
  return ShaperStream(shaper, dt, r.io.placement);
}

// The columns to read: the command's, then the schedule's (InputRows::extra).
CsvColumns with_schedule(const StreamIo& io) {
  CsvColumns c = io.columns;
  if (io.schedule) c.values = {c.values.front(), io.schedule->column};
  return c;
}

std::string at_line(const InputRows& rows, const InputRows::Extreme& e, const ScheduleColumn& c) {
  return fmt::format("{}:{}: {} {} = {}", rows.path(), e.line, c.option, c.column, e.value);
}

// The shaper that follows the schedule column of `rows` (read whole): its values checked (> 0, else
// file:line), a constant column the fixed shaper designed for it, else the tracking stream over
// the column's range. Throws Error naming the line of the value that cannot be followed.
ScheduledShaper scheduled_shaper(const ShaperSpec& spec, const Mode& plant, const InputRows& rows,
                                 const ScheduleColumn& c, double dt) {
  const InputRows::Extreme lo = rows.extra_min(), hi = rows.extra_max();
  if (!(lo.value > 0.0)) throw Error(fmt::format("{}: expected {} > 0", at_line(rows, lo, c), c.schedule.quantity()));
  const bool by_length = c.schedule.kind == ScheduleKind::length_m;
  const InputRows::Extreme fast = by_length ? lo : hi, slow = by_length ? hi : lo;
  const double wn_max = c.schedule.wn(fast.value), wn_min = c.schedule.wn(slow.value);
  if (lo.value == hi.value)  // a fixed mode: the fixed shaper's bits
    return ScheduledShaper::fixed(shaper_for(spec, Mode(wn_max, plant.zeta())), dt).value();
  if (spec.type == ShaperType::custom || !spec.modes.empty())
    throw Error(
        fmt::format("{} needs a shaper family designed for the plant's one mode (--shaper), not {}", c.option,
                    spec.type == ShaperType::custom ? "--impulses" : "--design-freq, --design-wn or --design-zeta"));
  const Shaper unit = shaper_for(spec, Mode(1.0, plant.zeta()));
  const Expected<ScheduledShaper> s = ScheduledShaper::tracking(unit, dt, wn_min, wn_max, c.amplitudes);
  if (s) return *s;
  if (s.status() == Status::bad_dt)
    throw Error(
        fmt::format("{}: wn = {:.6g} rad/s is above pi / dt = {:.6g} rad/s at the sample step {} s: "
                    "expected a mode below the Nyquist frequency (or a smaller --dt)",
                    at_line(rows, fast, c), wn_max, std::numbers::pi / dt, dt));
  // bad_wn: wn_min is checked first, so a valid wn_min means wn_max (the fastest) is the culprit
  const bool fast_bad = s.status() == Status::bad_wn && valid::natural_frequency(wn_min);
  throw Error(fmt::format("{}: wn = {:.6g} rad/s, the {} mode, at the sample step {} s: {}",
                          at_line(rows, fast_bad ? fast : slow, c), fast_bad ? wn_max : wn_min,
                          fast_bad ? "fastest" : "slowest", dt, message(s.status())));
}

Report scheduled_shape_report(const ShapeRequest& r) {
  const ScheduleColumn& c = *r.io.schedule;
  if (r.io.placement != GridPlacement::split) throw Error(c.option + " takes the split placement only");
  InputRows rows(r.io.in, with_schedule(r.io), true);  // the column's range first: it sizes the history
  GridInput in(rows, r.io.interp, r.io.dt, r.io.max_rows);
  ScheduledShaper filter = scheduled_shaper(r.shaper, r.mode, rows, c, in.dt());
  CsvWriter out(r.io.out, "t,u");
  double t = 0.0, u = 0.0, value = 0.0;
  while (in.next(t, u, value)) {
    const double row[2] = {t, filter.step(u, c.schedule.wn(value))};
    out.row(row, 2);
  }
  const double wn_last = c.schedule.wn(value);
  const std::size_t tail = filter.settle_samples(wn_last);
  in.reserve_after(static_cast<double>(tail), "the shaper's delay");
  for (std::size_t k = 1; k <= tail; ++k) {  // the last mode held while the last impulse arrives
    const double row[2] = {t + static_cast<double>(k) * in.dt(), filter.step(in.last_u(), wn_last)};
    out.row(row, 2);
  }
  const InputRows::Extreme lo = rows.extra_min(), hi = rows.extra_max();
  Report rep;
  rep.json = {{"out", r.io.out},
              {"rows", out.rows_written()},
              {"dt", in.dt()},
              {"placement", placement_name(r.io.placement)},
              {"schedule",
               {{"option", c.option},
                {"column", c.column},
                {"min", lo.value},
                {"max", hi.value},
                {"shaper", filter.is_tracking() ? "tracking" : "fixed"},
                {"amplitudes", tracking_amplitudes_name(c.amplitudes)},
                {"clamped_samples", filter.clamped_samples()}}},
              {filter.is_tracking() ? "unit_impulses" : "impulses", to_json(filter.shaper())}};
  rep.text = fmt::format("wrote {} rows to {} (dt = {:.6g} s)\n", out.rows_written(), r.io.out, in.dt());
  rep.text += filter.is_tracking() ? fmt::format("{} shaper tracking {} {} from {:g} to {:g} ({} amplitudes)\n",
                                                 shaper_type_name(r.shaper.type), c.option, c.column, lo.value,
                                                 hi.value, tracking_amplitudes_name(c.amplitudes))
                                   : fmt::format("{} {} is constant ({:g}): the fixed {} shaper for it\n", c.option,
                                                 c.column, lo.value, shaper_type_name(r.shaper.type));
  rep.to_stderr = r.io.out == "-";
  require_finite(rep.json);
  out.commit();
  return rep;
}
}  // namespace

Report shape_report(const ShapeRequest& r) {
  if (r.rate_limit && r.io.placement != GridPlacement::ramp)
    throw Error("--rate-limit is used only by --placement ramp");
  if (r.io.schedule) return scheduled_shape_report(r);
  const Shaper shaper = shaper_for(r.shaper, r.mode);
  InputRows rows(r.io.in, r.io.columns, false);
  GridInput in(rows, r.io.interp, r.io.dt, r.io.max_rows);
  auto filter = shaping_filter(shaper, r, in.dt());
  const auto step = [&filter](double u) { return std::visit([u](auto& f) { return f.step(u); }, filter); };
  CsvWriter out(r.io.out, "t,u");
  double t = 0.0;
  double u = 0.0;
  double peak = 0.0;
  while (in.next(t, u)) {
    const double row[2] = {t, step(u)};
    peak = std::max(peak, std::abs(u));
    out.row(row, 2);
  }
  // let the last impulse arrive, and with a rate limit its ramp (at most twice the largest input
  // times the shaper's sum |a_i|)
  const auto delay = static_cast<double>(std::visit([](auto& f) { return f.delay_samples(); }, filter));
  double magnitude = 0.0;
  for (const Impulse& p : shaper.impulses()) magnitude += std::abs(p.a);
  const double travel = r.rate_limit ? std::ceil(2.0 * magnitude * peak / (*r.rate_limit * in.dt())) : 0.0;
  in.reserve_after(delay + travel,
                   r.rate_limit ? "the shaper's delay and the ramp at --rate-limit" : "the shaper's delay");
  for (std::size_t k = 1; k <= static_cast<std::size_t>(delay + travel); ++k) {
    const double row[2] = {t + static_cast<double>(k) * in.dt(), step(in.last_u())};
    out.row(row, 2);
  }
  const Shaper& realized = std::visit([](auto& f) -> const Shaper& { return f.realized(); }, filter);
  const double residual = residual_vibration(realized, r.mode);
  Report rep;
  rep.json = {{"out", r.io.out},
              {"rows", out.rows_written()},
              {"dt", in.dt()},
              {"placement", placement_name(r.io.placement)},
              {"impulses", to_json(realized)},
              {"grid_residual", residual}};
  if (r.rate_limit) rep.json["rate_limit"] = *r.rate_limit;
  rep.text = fmt::format("wrote {} rows to {} (dt = {:.6g} s)\n", out.rows_written(), r.io.out, in.dt());
  rep.text += fmt::format("{} shaper on the grid ({} placement): residual vibration {:.3g} of an unshaped step's\n",
                          shaper_type_name(r.shaper.type), placement_name(r.io.placement), residual);
  rep.to_stderr = r.io.out == "-";
  require_finite(rep.json);  // everything that can fail has run: now the file may replace the old
  out.commit();
  return rep;
}

namespace {
// The rows of `in` through the simulation whose step is `emit`, then the tail after them: its rows
// counted (--tail, or `tail_of()`, the default once the input's peak is known) first.
template <class Tail, class Emit>
double simulate_rows(GridInput& in, const SimulateRequest& r, Tail&& tail_of, Emit&& emit) {
  double t = 0.0, u = 0.0, value = 0.0;
  while (in.next(t, u, value)) emit(t, u, value);
  const double default_tail = tail_of();
  const double t_last = t, dt = in.dt();
  const double tail_rows = SampledSimulation::samples_for(r.tail.value_or(default_tail), dt);
  const std::string drive_limit = r.drive.K ? "--K" : r.drive.rate_limit ? "--rate-limit" : "";
  const std::string tail =
      r.tail ? std::string("--tail")
             : fmt::format("the default tail of {:.3g} s (the shaper, {}3 periods; --tail sets it)", default_tail,
                           drive_limit.empty() ? std::string() : "the rate-limited travel at " + drive_limit + ", ");
  in.reserve_after(tail_rows, tail.c_str());
  for (std::size_t k = 1; k <= static_cast<std::size_t>(tail_rows); ++k)
    emit(t_last + static_cast<double>(k) * dt, in.last_u(), value);
  return value;
}

// The report of a run: its rows, the residual over P_unit and in the plant's units as predict gives
// them (the payload's sway |R| / w_d, m for a command in m/s, or the oscillator's amplitude) at
// `mode` (the last one).
Report simulated(const SimulateRequest& r, const CsvWriter& out, const std::string& header, double dt, double t_end,
                 double residual, const Mode& mode, double residual_amplitude) {
  Report rep;
  rep.json = {{"out", r.io.out},
              {"rows", out.rows_written()},
              {"dt", dt},
              {"t_end", t_end},
              {"residual_over_p_unit", residual}};
  const bool crane = r.drive.plant == PlantKind::crane_payload;
  // The crane's sway is |R| / w_d (|R| = residual / P_unit, eq. 8): its output's amplitude over w_n.
  const PlantUnits amplitude = in_plant_units(r.drive.plant, mode, crane ? residual : residual_amplitude);
  rep.json[amplitude.name] = amplitude.value;
  rep.text = fmt::format("wrote {} rows to {} (dt = {:.6g} s, columns {})\n", out.rows_written(), r.io.out, dt, header);
  rep.text += fmt::format(
      "residual oscillation at the last row (t = {:.6g} s), / P_unit: {:.6g} (decayed from t_f "
      "for a damped plant; posicast predict gives it at t_f); {} {:.6g}{}{}\n",
      t_end, residual, crane ? "sway |R|/w_d" : "residual amplitude", amplitude.value,
      crane ? " (position units of the command's integral: m for m/s)" : "",
      r.modes.any() ? kHeadlineSwayOfSeveralModes : "");
  rep.to_stderr = r.io.out == "-";
  return rep;
}

// A fixed mode: the shaper, drive and plant of `mode` (a constant schedule column's, or the plant's),
// and with request.modes the plant of several modes beside it (column modal_plant).
Report simulate_fixed(const SimulateRequest& r, InputRows& rows, const Mode& mode) {
  const Shaper shaper = shaper_for(r.shaper, mode);
  const Drive drive = drive_of(r.drive, r.drive.K ? rows.final_value() : 0.0, mode);
  if (r.io.placement == GridPlacement::ramp && !SampledSimulation::ramps(drive))
    throw Error(
        "--placement ramp needs a drive that is a rate limiter alone: --rate-limit or --K, without --deadzone, "
        "--inverse, --saturation or --backlash");
  GridInput in(rows, r.io.interp, r.io.dt, r.io.max_rows);
  SampledSimulation sim(shaper, drive, plant_for(r.drive.plant, mode), mode, in.dt(), r.io.placement);
  std::optional<ModalSampledPlant> modal;
  if (r.modes.any()) modal = ModalSampledPlant::make(r.modes.modes, r.drive.plant, in.dt()).value();
  std::string header;
  for (const std::string& c : sim.columns()) header += (header.empty() ? "" : ",") + c;
  if (modal) header += ",modal_plant";
  CsvWriter out(r.io.out, header);
  const std::size_t width = sim.width();
  std::vector<double> row(width + (modal ? 1 : 0));
  simulate_rows(
      in, r, [&] { return sim.default_tail(); },
      [&](double t, double u, double) {
        sim.step(t, u, row.data());
        if (modal) row[width] = modal->step(row[width - 2]);  // the plant's input: the drive's output
        out.row(row.data(), row.size());
      });
  Report rep = simulated(r, out, header, in.dt(), row[0], sim.residual_over_p_unit(), mode, sim.residual_amplitude());
  if (modal) add_modal_residuals(rep, r.modes, modal->residuals(), r.drive.plant, in.last_u());
  require_finite(rep.json);
  out.commit();
  return rep;
}

// The mode follows the schedule column: the tracking shaper and the varying plant.
Report simulate_scheduled(const SimulateRequest& r, InputRows& rows) {
  const ScheduleColumn& c = *r.io.schedule;
  if (r.io.placement != GridPlacement::split) throw Error(c.option + " takes the split placement only");
  if (rows.extra_min().value == rows.extra_max().value && rows.extra_min().value > 0.0)
    return simulate_fixed(r, rows, Mode(c.schedule.wn(rows.extra_min().value), r.mode.zeta()));
  if (r.drive.K) throw Error("--K needs a fixed mode (its period); with " + c.option + " give --rate-limit");
  const Drive drive = drive_of(r.drive, 0.0, r.mode);
  GridInput in(rows, r.io.interp, r.io.dt, r.io.max_rows);
  ScheduledSimulation sim(scheduled_shaper(r.shaper, r.mode, rows, c, in.dt()), drive, r.drive.plant, r.mode.zeta(),
                          in.dt());
  std::string header;
  for (const std::string& name : sim.columns()) header += (header.empty() ? "" : ",") + name;
  CsvWriter out(r.io.out, header);
  std::vector<double> row(sim.width());
  const auto emit = [&](double t, double u, double value) {
    sim.step(t, u, c.schedule.wn(value), row.data());
    out.row(row.data(), row.size());
  };
  // The tail's default needs the last mode: the last row's value, which the rows (read whole) hold.
  const double last_wn = c.schedule.wn(rows.last_extra());
  simulate_rows(
      in, r, [&] { return sim.default_tail(last_wn); }, emit);
  Report rep =
      simulated(r, out, header, in.dt(), row[0], sim.residual_over_p_unit(), sim.last_mode(), sim.residual_amplitude());
  rep.json["schedule"] = {{"option", c.option},
                          {"column", c.column},
                          {"min", rows.extra_min().value},
                          {"max", rows.extra_max().value},
                          {"amplitudes", tracking_amplitudes_name(c.amplitudes)},
                          {"clamped_samples", sim.clamped_samples()}};
  rep.text +=
      fmt::format("the shaper and the plant follow {} {} from {:g} to {:g} ({} amplitudes)\n", c.option, c.column,
                  rows.extra_min().value, rows.extra_max().value, tracking_amplitudes_name(c.amplitudes));
  require_finite(rep.json);
  out.commit();
  return rep;
}
}  // namespace

Report simulate_report(const SimulateRequest& r) {
  // --K needs H, the final value, and a schedule column its range: read it all once
  InputRows rows(r.io.in, with_schedule(r.io), r.drive.K.has_value() || r.io.schedule.has_value());
  if (r.io.schedule && r.modes.any())
    throw Error("--rigging, --modes or --modes-from: a plant of several modes, not with " + r.io.schedule->option +
                " (its tracking shaper follows one mode): give one of them");
  return r.io.schedule ? simulate_scheduled(r, rows) : simulate_fixed(r, rows, r.mode);
}

}  // namespace posicast::cli
