// posicast shape / simulate: sampled CSV through the real-time blocks, streamed row by row.
#include <cmath>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "commands.hpp"
#include "options.hpp"
#include "posicast/chain_stream.hpp"

namespace posicast::cli {

namespace {

struct StreamOptions {
  std::string in;
  std::string out;
  double dt = 0.0;
  std::string interp = "hold";
  std::string placement = "split";
  bool json = false;
  CLI::Option* dt_opt = nullptr;

  void add(CLI::App& app) {
    app.add_option("--in", in, "input CSV (header, then rows t,u)")->required();
    app.add_option("--out", out, "output CSV, written only when the whole run succeeds")->required();
    dt_opt = app.add_option("--dt", dt, "sample step (s); resamples the input. Default: the input's own, uniform step")
                 ->check(number(check::positive));
    app.add_option("--interp", interp, "how input rows join when resampled with --dt: hold or linear")
        ->check(CLI::IsMember({"hold", "linear"}))
        ->needs(dt_opt)
        ->capture_default_str();
    app.add_option("--placement", placement,
                   "impulses off the sample grid: split (between neighbours) or nearest")
        ->check(CLI::IsMember({"split", "nearest"}))
        ->capture_default_str();
    app.add_flag("--json", json, "print one JSON object");
  }
  std::optional<double> given_dt() const {
    return dt_opt->count() > 0 ? std::optional<double>(dt) : std::nullopt;
  }
};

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

void add_shape_command(CLI::App& app) {
  struct Opts {
    ModeOptions mode;
    ShaperOptions shaper;
    StreamOptions io;
  };
  auto o = std::make_shared<Opts>();
  auto* sub = app.add_subcommand("shape", "shape a sampled command with the real-time filter");
  o->mode.add(*sub);
  o->shaper.add(*sub, "--type", "zv");
  o->io.add(*sub);
  sub->callback([o] {
    const Mode mode = o->mode.mode();
    GridInput in(o->io.in, parse_interp(o->io.interp), o->io.given_dt());
    ShaperStream filter(make_shaper(o->shaper.type, mode), in.dt(), parse_placement(o->io.placement));
    AtomicCsvWriter out(o->io.out, "t,u");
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
    const double residual = residual_vibration(filter.realized(), mode);
    if (o->io.json) {
      print_json({{"out", o->io.out}, {"rows", out.rows_written()}, {"dt", in.dt()},
                  {"placement", o->io.placement}, {"impulses", to_json(filter.realized())},
                  {"grid_residual", residual}});
      return;
    }
    fmt::print("wrote {} rows to {} (dt = {:.6g} s)\n", out.rows_written(), o->io.out, in.dt());
    fmt::print("{} shaper on the grid ({} placement) leaves residual vibration {:.3g} of a step's\n",
               o->shaper.type, o->io.placement, residual);
  });
}

void add_simulate_command(CLI::App& app) {
  struct Opts {
    ModeOptions mode;
    ShaperOptions shaper;
    DriveOptions drive;
    StreamOptions io;
    double tail = 0.0;
    CLI::Option* tail_opt = nullptr;
  };
  auto o = std::make_shared<Opts>();
  auto* sub = app.add_subcommand("simulate", "run a sampled command through shaper, drive and plant");
  o->mode.add(*sub);
  o->shaper.add(*sub, "--shaper", "zv");
  o->drive.add(*sub);
  o->io.add(*sub);
  o->tail_opt = sub->add_option("--tail", o->tail,
                                "seconds simulated after the last row (default: shaper duration + "
                                "rate-limit travel + 3 periods)")
                    ->check(number(check::non_negative));
  sub->callback([o] {
    Move move;
    move.mode = o->mode.mode();
    move.shaper = o->shaper.type;
    o->drive.apply(move, o->drive.K_opt->count() > 0 ? final_value(o->io.in) : 0.0);
    const Shaper shaper = make_shaper(move.shaper, move.mode);
    const Chain chain = drive_chain(move);
    const SecondOrderPlant plant = make_plant(move.plant, move.mode);

    GridInput in(o->io.in, parse_interp(o->io.interp), o->io.given_dt());
    const double dt = in.dt();
    ShaperStream filter(shaper, dt, parse_placement(o->io.placement));
    ChainStream drive(chain, dt);
    PlantStream g(plant, dt);

    std::string header = "t,command,shaped";
    for (const auto& b : chain.blocks()) header += "," + block_name(b);
    header += ",plant";
    AtomicCsvWriter out(o->io.out, header);
    std::vector<double> row(chain.blocks().size() + 4);
    double peak = 0.0;
    auto emit = [&](double t, double u) {
      row[0] = t;
      row[1] = u;
      row[2] = filter.step(u);
      const double y = drive.step(row[2], row.data() + 3);
      row[row.size() - 1] = g.step(y);
      out.row(row.data(), row.size());
      peak = std::max(peak, std::abs(u));
    };
    double t = 0.0;
    double u = 0.0;
    while (in.next(t, u)) emit(t, u);
    double tail = o->tail;
    if (o->tail_opt->count() == 0) {
      tail = shaper.duration() + 3.0 * move.mode.period();
      if (move.rate_limit) tail += 2.0 * (peak + move.inverse.value_or(0.0)) / *move.rate_limit;
    }
    const double t_last = t;
    for (std::size_t k = 1; k <= samples_for(tail, dt); ++k) emit(t_last + static_cast<double>(k) * dt, in.last_u());
    out.commit();

    const double y_in = chain.blocks().empty() ? row[2] : row[row.size() - 2];
    const Residual r = plant.residual(g.state(), y_in);
    if (o->io.json) {
      print_json({{"out", o->io.out}, {"rows", out.rows_written()}, {"dt", dt},
                  {"t_end", row[0] + dt}, {"residual_over_p_unit", r.amplitude / plant.p_unit()}});
      return;
    }
    fmt::print("wrote {} rows to {} (dt = {:.6g} s, columns {})\n", out.rows_written(), o->io.out, dt, header);
    fmt::print("residual oscillation at the end (t = {:.6g} s), / P_unit: {:.6g} (decayed from t_f "
               "for a damped plant; posicast predict gives it at t_f)\n", row[0] + dt, r.amplitude / plant.p_unit());
  });
}

}  // namespace posicast::cli
