// The resonance subcommands: resonance (modes and the shaper from an accelerometer's sweep log)
// and excite (the test signal, or a virtual axis's log of it), cli/commands/resonance.hpp; only
// with posicast::identify.
#include <fmt/format.h>

#include "commands/resonance.hpp"
#include "options.hpp"
#include "subcommand.hpp"

namespace posicast::cli {

namespace {
std::span<const Profile> profiles() noexcept {
  static constexpr std::array<Profile, 3> all{Profile::acceleration, Profile::velocity, Profile::position};
  return all;
}

// --sweep LO:HI, --rate, --accel-per-hz: the test that was (or is to be) run; Klipper's defaults.
struct SweepOptions {
  std::optional<std::pair<double, double>> band;
  SweepTest sweep{};
  void add(CLI::App& app) {
    add_range(
        app, "--sweep", band, [](double lo, double hi) { return lo > 0.0 && hi > lo; }, "0 < LO < HI",
        "the sweep's band, Hz (default 5:135, Klipper's)");
    app.add_option("--rate", sweep.rate, "the sweep's rate, Hz/s (Klipper's hz_per_sec)")
        ->transform(number(check::positive))
        ->capture_default_str();
    app.add_option("--accel-per-hz", sweep.accel_per_hz, "the sweep's acceleration per Hz (Klipper's accel_per_hz)")
        ->transform(number(check::positive))
        ->capture_default_str();
  }
  SweepTest test() const {
    SweepTest s = sweep;
    if (band) std::tie(s.lo, s.hi) = *band;
    return s;
  }
};

struct ResonanceOpts {
  ResonanceRequest r;
  SweepOptions sweep;
};

struct ExciteOpts {
  ExciteRequest r;
  SweepOptions sweep;
  std::optional<double> pulse;
  PulseTest pulse_test{};
  std::vector<std::string> response;
};

AxisMode axis_mode(const std::string& text) {
  std::vector<double> v;
  std::size_t start = 0;
  bool ok = true;
  for (;;) {
    const std::size_t end = text.find(':', start);
    const std::optional<double> x = parse_double(std::string_view(text).substr(start, end - start));
    ok = ok && x.has_value();
    v.push_back(x.value_or(0.0));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  if (v.size() == 2) v.push_back(1.0);
  if (!ok || v.size() != 3 || !(v[0] > 0.0) || !(v[1] >= 0.0 && v[1] < 1.0))
    throw Error(fmt::format("--response {}: expected F:ZETA[:GAIN], F > 0 Hz, ZETA in [0, 1)", echo(text)));
  return {v[0], v[1], v[2]};
}

void add_resonance_command(CLI::App& app, Execution mode_) {
  subcommand<ResonanceOpts>(
      app, mode_, "resonance",
      "modes (with uncertainties) and the shaper to use from a resonance test's accelerometer log (Klipper's raw CSV)",
      [](CLI::App& sub, ResonanceOpts& o) {
        auto* in =
            sub.add_option("--in", o.r.in, "CSV log: #time,accel_x,accel_y,accel_z, or any with --column")->required();
        add_dialect(sub, o.r.columns.dialect, in);
        sub.add_option_function<std::string>(
               "--time-column", [&o](const std::string& s) { o.r.columns.time = s; },
               "the time column, by header name (default: the first)")
            ->needs(in);
        auto* column = sub.add_option("--column", o.r.column, "fit this column (by header name) instead of accel_*");
        add_choice(sub, "--axis", o.r.axis, axes(), axis_name, "the axis fitted; all: the sum of the three PSDs")
            ->excludes(column);
        sub.add_option("--command-column", o.r.command_column,
                       "the logged commanded acceleration: the excitation's spectrum from it instead of --rate and "
                       "--accel-per-hz (--sweep still gives the band fitted)");
        o.sweep.add(sub);
        sub.add_option("--modes", o.r.options.modes, "modes to fit: 1, 2 or 3 (default: the peaks found, at most 3)")
            ->check(CLI::Range(1, 3));
        sub.add_option("--scv", o.r.options.scv, "square corner velocity for smoothing and max_accel, mm/s")
            ->transform(number(check::non_negative))
            ->capture_default_str();
        sub.add_option("--segment", o.r.segment_seconds, "Welch segment, s (rounded up to a power of two of samples)")
            ->transform(number(check::positive))
            ->capture_default_str();
        sub.add_option("--psd-out", o.r.psd_out, "write the spectrum: freq,psd_x,psd_y,psd_z,psd_sum,fitted");
      },
      [](ResonanceOpts o) {
        o.r.options.sweep = o.sweep.test();
        return resonance_report(o.r);
      });
}

void add_excite_command(CLI::App& app, Execution mode_) {
  subcommand<ExciteOpts>(
      app, mode_, "excite", "a resonance test's signal (Klipper's sweep, or a tap) as a CSV, or a virtual axis's log",
      [](CLI::App& sub, ExciteOpts& o) {
        o.sweep.add(sub);
        auto* pulse = sub.add_option("--pulse", o.pulse, "a tap test instead: a +A/-A pulse of this width, s")
                          ->transform(number(check::positive));
        sub.add_option("--accel", o.pulse_test.accel, "the pulse's acceleration")
            ->transform(number(check::positive))
            ->capture_default_str()
            ->needs(pulse);
        sub.add_option("--duration", o.pulse_test.duration, "the pulse test's length, s")
            ->transform(number(check::positive))
            ->capture_default_str()
            ->needs(pulse);
        for (const char* flag : {"--sweep", "--rate", "--accel-per-hz"}) sub.get_option(flag)->excludes(pulse);
        sub.add_option("--dt", o.r.dt, "sample step, s (default: 3.2 kHz, an ADXL345's)")
            ->transform(number(check::positive));
        add_choice(sub, "--profile", o.r.profile, profiles(), profile_name,
                   "the column written, as the drive takes it: acceleration, velocity or position");
        sub.add_option("--out", o.r.out, "output CSV ('-': standard output)")->required();
        auto* response = sub.add_option("--response", o.response,
                                        "F:ZETA[:GAIN]: write a virtual axis's accelerometer log (Klipper's raw CSV) "
                                        "instead; once per mode");
        sub.add_flag("--log-command", o.r.log_command, "with --response: add a column 'command', the acceleration")
            ->needs(response);
        sub.add_option("--noise", o.r.noise, "the virtual accelerometer's noise (standard deviation)")
            ->transform(number(check::non_negative))
            ->needs(response);
        sub.add_option("--seed", o.r.seed, "the noise's seed")->needs(response);
      },
      [](ExciteOpts o) {
        o.r.sweep = o.sweep.test();
        if (o.pulse) {
          o.pulse_test.width = *o.pulse;
          o.r.pulse = o.pulse_test;
        }
        for (const std::string& m : o.response) o.r.response.push_back(axis_mode(m));
        return excite_report(o.r);
      });
}
}  // namespace

void add_resonance_commands(CLI::App& app, Execution mode_) {
  add_resonance_command(app, mode_);
  add_excite_command(app, mode_);
}

}  // namespace posicast::cli
