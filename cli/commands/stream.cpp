#include "commands/stream.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>

namespace posicast::cli {

namespace {

// The CSV rows as samples on a uniform grid t0 + n dt. With a given dt the input is resampled
// (held or joined linearly); without, its rows must already be uniformly spaced.
class GridInput {
 public:
  GridInput(const std::string& path, Interp interp, std::optional<double> dt)
      : reader_(path), interp_(interp), resample_(dt.has_value()) {
    reader_.next(a_);
    t0_ = a_.t;
    have_b_ = reader_.next(b_);
    if (resample_) {
      dt_ = *dt;
    } else {
      if (!have_b_)
        throw Error(fmt::format("{}: one data row gives no sample step; pass --dt", path));
      dt_ = b_.t - a_.t;
    }
  }

  double dt() const noexcept { return dt_; }
  double last_u() const noexcept { return a_.u; }

  bool next(double& t, double& u) {
    const double g = t0_ + static_cast<double>(n_) * dt_;
    if (!resample_) return next_row(g, t, u);
    while (have_b_ && b_.t <= g) advance();
    if (!have_b_ && g > a_.t + 1e-9 * dt_) return false;
    t = g;
    u = (interp_ == Interp::linear && have_b_) ? a_.u + (b_.u - a_.u) * (g - a_.t) / (b_.t - a_.t) : a_.u;
    ++n_;
    return true;
  }

 private:
  bool next_row(double g, double& t, double& u) {
    if (n_ > 0) {
      if (!have_b_) return false;
      advance();
    }
    // Uniform up to the rounding of printed times: within 0.1% of a step of the grid so far,
    // whose step is re-estimated from the span covered, so rounding never accumulates.
    if (std::abs(a_.t - g) > 1e-3 * dt_)
      throw Error(fmt::format("{}:{}:1: t={} breaks the uniform step dt={} of the rows before; pass "
                              "--dt to resample", reader_.path(), reader_.line() - (have_b_ ? 1 : 0), a_.t, dt_));
    if (n_ > 0) dt_ = (a_.t - t0_) / static_cast<double>(n_);
    t = a_.t;
    u = a_.u;
    ++n_;
    return true;
  }
  void advance() {
    a_ = b_;
    have_b_ = reader_.next(b_);
  }

  CsvReader reader_;
  Interp interp_;
  bool resample_;
  double dt_ = 0.0;
  double t0_ = 0.0;
  Sample a_{};
  Sample b_{};
  bool have_b_ = false;
  std::size_t n_ = 0;
};

double final_value(const std::string& path) {
  CsvReader r(path);
  Sample s{};
  double u = 0.0;
  while (r.next(s)) u = s.u;
  return u;
}

std::size_t samples_for(double seconds, double dt) {
  const double n = std::ceil(seconds / dt - 1e-9);
  if (!(n <= 1e9))
    throw Error(fmt::format("--tail: {} s after the last row at --dt {} s would be more than 1e9 "
                            "samples; pass a shorter --tail or a larger --dt", seconds, dt));
  return static_cast<std::size_t>(n);
}

}  // namespace

Report shape_report(const ShapeRequest& r) {
  GridInput in(r.io.in, r.io.interp, r.io.dt);
  ShaperStream filter(make_shaper(r.shaper, r.mode), in.dt(), r.io.placement);
  AtomicCsvWriter out(r.io.out, "t,u");
  double t = 0.0;
  double u = 0.0;
  while (in.next(t, u)) {
    const double row[2] = {t, filter.step(u)};
    out.row(row, 2);
  }
  for (std::size_t k = 1; k <= filter.delay_samples(); ++k) {  // let the last impulse arrive
    const double row[2] = {t + static_cast<double>(k) * in.dt(), filter.step(in.last_u())};
    out.row(row, 2);
  }
  out.commit();
  const double residual = residual_vibration(filter.realized(), r.mode);
  Report rep;
  rep.json = {{"out", r.io.out}, {"rows", out.rows_written()}, {"dt", in.dt()},
              {"placement", placement_name(r.io.placement)}, {"impulses", to_json(filter.realized())},
              {"grid_residual", residual}};
  rep.text = fmt::format("wrote {} rows to {} (dt = {:.6g} s)\n", out.rows_written(), r.io.out, in.dt());
  rep.text += fmt::format("{} shaper on the grid ({} placement): residual vibration {:.3g} of an unshaped step's\n",
                          shaper_type_name(r.shaper), placement_name(r.io.placement), residual);
  return rep;
}

Report simulate_report(const SimulateRequest& r) {
  const Drive drive = resolve_drive(r.drive, r.drive.K ? final_value(r.io.in) : 0.0, r.mode);
  const Shaper shaper = make_shaper(r.shaper, r.mode);
  const Chain chain = drive_chain(drive);
  const SecondOrderPlant plant = make_plant(r.drive.plant, r.mode);

  GridInput in(r.io.in, r.io.interp, r.io.dt);
  const double dt = in.dt();
  ShaperStream filter(shaper, dt, r.io.placement);
  ChainStream blocks(chain, dt);
  PlantStream g(plant, dt);

  std::string header = "t,command,shaped";
  for (const auto& b : chain.blocks()) header.append(",").append(block_name(b));
  header += ",plant";
  AtomicCsvWriter out(r.io.out, header);
  std::vector<double> row(chain.blocks().size() + 4);
  double peak = 0.0;
  PlantState last{};  // the plant's state at the last row's time, and the input it holds then
  double last_input = 0.0;
  auto emit = [&](double t, double u) {
    row[0] = t;
    row[1] = u;
    row[2] = filter.step(u);
    last_input = blocks.step(row[2], row.data() + 3);
    last = g.state();
    row[row.size() - 1] = g.step(last_input);
    out.row(row.data(), row.size());
    peak = std::max(peak, std::abs(u));
  };
  double t = 0.0;
  double u = 0.0;
  while (in.next(t, u)) emit(t, u);
  double tail = r.tail.value_or(0.0);
  if (!r.tail) {
    tail = shaper.duration() + 3.0 * r.mode.period();
    if (drive.rate_limit) tail += 2.0 * (peak + drive.inverse.value_or(0.0)) / *drive.rate_limit;
  }
  const double t_last = t;
  for (std::size_t k = 1; k <= samples_for(tail, dt); ++k) emit(t_last + static_cast<double>(k) * dt, in.last_u());
  out.commit();

  const double residual = plant.residual(last, last_input).amplitude / plant.p_unit();
  Report rep;
  rep.json = {{"out", r.io.out}, {"rows", out.rows_written()}, {"dt", dt}, {"t_end", row[0]},
              {"residual_over_p_unit", residual}};
  rep.text = fmt::format("wrote {} rows to {} (dt = {:.6g} s, columns {})\n", out.rows_written(), r.io.out, dt, header);
  rep.text += fmt::format("residual oscillation at the last row (t = {:.6g} s), / P_unit: {:.6g} (decayed from t_f "
                          "for a damped plant; posicast predict gives it at t_f)\n", row[0], residual);
  return rep;
}

}  // namespace posicast::cli
