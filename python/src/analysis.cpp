// The analyses from Python, called directly: shaper, sensitivity, advise, design, identify and
// identify_drive on arrays (a move's: moves.cpp). No argument list, no file, no JSON in between: the keywords are
// converted here, the library computes, and the result's fields (the CLI JSON's names) go back as
// a dict that python/posicast/_results.py wraps in a result object.
#include <cmath>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <pybind11/complex.h>
#include <pybind11/stl.h>
#include "posicast/analysis/parallel.hpp"
#include "posicast/analysis/smoothing.hpp"

#include "bindings.hpp"
#include "commands/advise.hpp"
#include "commands/design.hpp"
#include "commands/sensitivity.hpp"
#include "commands/shaper.hpp"
#include "fields.hpp"
#include "modal.hpp"
#include "options.hpp"

namespace posicast::python {

using namespace pybind11::literals;

std::span<const double> span_of(const Vector& v) { return {v.data(), static_cast<std::size_t>(v.size())}; }

// Sample times as the library requires them: strictly increasing (the message names the index).
void require_increasing(const Vector& t, const char* name) {
  if (const std::string e = check::increasing(span_of(t)); !e.empty())
    throw py::value_error(fmt::format("{} {}", name, e));
}

py::dict mode_fields(const Mode& m) {
  return py::dict("wn"_a = m.wn(), "freq_hz"_a = m.freq_hz(), "zeta"_a = m.zeta(), "wd"_a = m.wd());
}

py::list impulse_fields(const Shaper& s) {
  py::list out;
  for (const Impulse& i : s.impulses()) out.append(py::dict("t"_a = i.t, "a"_a = i.a));
  return out;
}

py::object optional_of(const std::optional<double>& v) { return v ? py::object(py::float_(*v)) : py::none(); }

// The family's name ("type: fancy not in {none,zv,...}", as the CLI words it).
ShaperType family_of(py::handle name) {
  if (!py::isinstance<py::str>(name)) throw py::type_error("shaper: expected a family name or a posicast.Shaper");
  return choice(name, "type", designable_shaper_types(), shaper_type_name, ChoiceWording::cli);
}

std::vector<double> numbers_of(py::handle v, const char* name, std::string (*problem)(double)) {
  std::vector<double> out;
  if (v.is_none()) return out;
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    for (py::handle x : v) out.push_back(number(x, name, problem));
  } else {
    out.push_back(number(v, name, problem));
  }
  return out;
}

ShaperSpec spec_from(py::handle shaper, const py::dict& kw, const Mode& plant) {
  ShaperChoice o;
  if (py::isinstance<Shaper>(shaper)) o.impulses = shaper.cast<const Shaper&>().impulses();
  else if (!shaper.is_none()) o.type = family_of(shaper);
  const auto get = [&kw](const char* key) { return kw.contains(key) ? py::object(kw[key]) : py::object(py::none()); };
  if (py::object v = get("order"); !v.is_none()) {
    require_int(v, "order");
    const long n = v.cast<long>();
    if (n < 1 || n > 32) throw py::value_error(fmt::format("order: must be in [1, 32], got {}", n));  // as --order
    o.order = static_cast<unsigned>(n);
  }
  if (py::object v = get("vtol"); !v.is_none()) o.vtol = number(v, "vtol", check::vibration_fraction);
  if (py::object v = get("negative"); !v.is_none()) o.negative = number(v, "negative", check::sna_negative);
  if (py::object v = get("band"); !v.is_none()) {
    const auto pair = py::reinterpret_borrow<py::sequence>(v);
    if (pair.size() != 2) throw py::value_error("band: expected a pair (lo, hi)");
    o.band = std::pair{number(pair[0], "band", check::positive), number(pair[1], "band", check::positive)};
  }
  o.design_freq = numbers_of(get("design_freq"), "design_freq", check::frequency_hz);
  o.design_wn = numbers_of(get("design_wn"), "design_wn", check::natural_frequency);
  o.design_zeta = numbers_of(get("design_zeta"), "design_zeta", check::damping_ratio);
  return naming_keywords([&] { return shaper_spec(o, plant); });
}

namespace {

py::dict mode_estimate_fields(const ModeEstimate& m, FitMethod method) {
  py::dict d("freq"_a = m.freq, "freq_sigma"_a = m.freq_sigma, "zeta"_a = m.zeta, "zeta_sigma"_a = m.zeta_sigma,
             "amplitude"_a = m.amplitude, "amplitude_sigma"_a = m.amplitude_sigma, "wn"_a = m.wn, "wd"_a = m.wd);
  if (method == FitMethod::forced) d["gain"] = m.gain, d["gain_sigma"] = m.gain_sigma;
  return d;
}

InputKind input_kind_of(py::handle kind) {
  const std::string text = py::str(kind);
  for (InputKind k : input_kinds())
    if (input_kind_name(k) == text) return k;
  throw py::value_error(fmt::format("input: 'acceleration', 'velocity' or 'position', not '{}'", text));
}

// identify: the modes of the free decay y(t); with command, the decay after its last change; with
// u, the response to that input (forced).
py::dict identify_py(py::handle t, py::handle y, py::handle command, py::handle u, py::handle input, py::handle from,
                     py::handle to, py::handle settle, py::handle modes) {
  const Vector tv = real_vector(t, "t");
  const Vector yv = real_vector(y, "y");
  const bool with_command = !command.is_none(), forced = !u.is_none();
  const Vector cv = with_command ? real_vector(command, "command") : Vector(0);
  const Vector uv = forced ? real_vector(u, "u") : Vector(0);
  const char* what = forced ? "t, y, u" : with_command ? "t, y, command" : "t, y";
  if (tv.size() != yv.size() || (with_command && cv.size() != tv.size()) || (forced && uv.size() != tv.size()))
    throw py::value_error(fmt::format("{}: the arrays differ in length", what));
  if (with_command && forced) throw py::value_error("command and u: give one (a forced fit takes the whole window)");
  require_increasing(tv, "t");
  require_int(modes, "modes");
  const ModeRequest request{optional_number(from, "from_"), optional_number(to, "to"),
                            number(settle, "settle", check::non_negative), modes.cast<std::size_t>()};
  const ModeLog log{span_of(tv), span_of(yv), span_of(cv), span_of(uv), input_kind_of(input)};
  const ModeFit fit = about(what, [&] { return identify_modes(log, request); });
  py::list each;
  for (const ModeEstimate& m : fit.modes) each.append(mode_estimate_fields(m, fit.method));
  py::list ar, warnings;
  for (double a : fit.noise.ar) ar.append(a);
  for (const std::string& w : fit.warnings) warnings.append(w);
  py::dict noise("model"_a = fit.noise.name(), "ar"_a = ar, "sigma"_a = fit.noise.sigma,
                 "whiteness_p"_a = fit.noise.whiteness_p, "lags"_a = fit.noise.lags);
  py::dict out("signal"_a = "y", "modes"_a = each, "offset"_a = fit.offset, "drift"_a = fit.drift,
               "residual_rms"_a = fit.residual_rms, "from"_a = fit.from, "to"_a = fit.to, "samples"_a = fit.samples,
               "method"_a = std::string(fit_method_name(fit.method)), "noise"_a = noise, "warnings"_a = warnings);
  if (forced) out["input"] = "u", out["input_kind"] = std::string(input_kind_name(log.input_kind));
  if (fit.modes.size() == 1)
    for (auto item : mode_estimate_fields(fit.modes[0], fit.method)) out[item.first] = item.second;
  return out;
}

py::dict identify_drive_py(py::handle t, py::handle command, py::handle velocity) {
  const Vector tv = real_vector(t, "t");
  const Vector cv = real_vector(command, "command");
  const Vector vv = real_vector(velocity, "velocity");
  const char* what = "t, command, velocity";
  if (tv.size() != cv.size() || tv.size() != vv.size())
    throw py::value_error(fmt::format("{}: the arrays differ in length", what));
  require_increasing(tv, "t");
  const DriveEstimate d = about(what, [&] { return fit_drive(span_of(tv), span_of(cv), span_of(vv)); });
  return py::dict("deadzone"_a = d.deadzone, "deadzone_sigma"_a = d.deadzone_sigma,
                  "deadzone_positive"_a = d.deadzone_positive, "deadzone_positive_sigma"_a = d.deadzone_positive_sigma,
                  "deadzone_negative"_a = d.deadzone_negative, "deadzone_negative_sigma"_a = d.deadzone_negative_sigma,
                  "asymmetric"_a = d.asymmetric, "asymmetry_z"_a = d.asymmetry_z, "rate_limit"_a = d.rate_limit,
                  "rate_limit_sigma"_a = d.rate_limit_sigma, "noise"_a = d.noise, "samples"_a = d.samples,
                  "steady_samples"_a = d.steady_samples, "ramp_samples"_a = d.ramp_samples, "ramps"_a = d.ramps,
                  "command"_a = "command", "velocity"_a = "velocity");
}

// shaper(type, freq|wn (one per mode), zeta, ...): the family designed for each mode, convolved.
Shaper shaper_py(py::handle type, py::handle freq, py::handle wn, py::handle zeta, const py::dict& options) {
  const std::vector<double> freq_hz = numbers_of(freq, "freq", check::frequency_hz);
  const std::vector<double> wn_rad = numbers_of(wn, "wn", check::natural_frequency);
  const std::vector<double> zetas = numbers_of(zeta, "zeta", check::damping_ratio);
  if (!freq_hz.empty() && !wn_rad.empty()) throw py::value_error("freq excludes wn: give one of them, not both");
  if (freq_hz.empty() && wn_rad.empty()) throw py::value_error("one of freq HZ or wn RAD_PER_S is required");
  const std::vector<Mode> each = naming_keywords([&] { return modes_of(freq_hz, wn_rad, zetas); });
  ShaperSpec spec = spec_from(type.is_none() ? py::str("zv") : type, options, each.front());
  spec.modes = each;
  const Shaper s = about("", [&] { return cli::shaper_for(spec, each.front(), "--zeta"); });
  return about("", [&] { return Shaper(s.impulses(), spec.type); });  // a product keeps the family's name
}

// The plant's mode and the shaper of sensitivity and advise: shaper= a name or a Shaper; the mode
// freq, wn or a pendulum's length (with gravity) in `plant` (advise's).
std::pair<Mode, ShaperSpec> plant_and_spec(py::handle freq, py::handle wn, py::handle zeta, py::handle shaper,
                                           const py::dict& options, const py::dict& plant = {}) {
  const Mode mode = plant_mode_from({}, plant, freq, wn, zeta);
  return {mode, spec_from(shaper, options, mode)};
}

// A pair (lo, hi) of finite numbers with 0 < lo < hi.
std::pair<double, double> rising_pair(py::handle v, const char* name) {
  if (!py::isinstance<py::sequence>(v) || py::isinstance<py::str>(v) || py::len(v) != 2)
    throw py::type_error(fmt::format("{}: expected a pair (lo, hi)", name));
  const auto pair = py::reinterpret_borrow<py::sequence>(v);
  const double lo = number(pair[0], name, check::positive), hi = number(pair[1], name, check::positive);
  if (!(lo < hi))
    throw py::value_error(fmt::format("{}: expected (lo, hi) with 0 < lo < hi, got ({}, {})", name, lo, hi));
  return {lo, hi};
}

// A pair (lo, hi) of dead-zone widths, 0 <= lo <= hi.
std::pair<double, double> width_pair(py::handle v, const char* name) {
  if (!py::isinstance<py::sequence>(v) || py::isinstance<py::str>(v) || py::len(v) != 2)
    throw py::type_error(fmt::format("{}: expected a pair (lo, hi)", name));
  const auto pair = py::reinterpret_borrow<py::sequence>(v);
  const double lo = number(pair[0], name, check::width), hi = number(pair[1], name, check::width);
  if (!(lo <= hi))
    throw py::value_error(fmt::format("{}: expected (lo, hi) with lo <= hi, got ({}, {})", name, lo, hi));
  return {lo, hi};
}

py::dict sensitivity_py(py::handle freq, py::handle wn, py::handle zeta, py::handle shaper, py::handle vtol,
                        py::handle from, py::handle to, py::handle points, py::dict options) {
  const double threshold = number(vtol, "vtol");  // the band's; the design's too where the family takes it
  const ShaperType family = py::isinstance<py::str>(shaper) ? family_of(shaper) : ShaperType::custom;
  if (cli::shaper_takes_vtol(family)) options["vtol"] = py::float_(threshold);
  const auto [mode, spec] = plant_and_spec(freq, wn, zeta, shaper, options);
  const double lo = number(from, "from_"), hi = number(to, "to");
  require_int(points, "points");
  const auto n = points.cast<long long>();  // the library refuses fewer than 2 (and a negative count, wrapped)
  const Shaper s = about("", [&] { return cli::shaper_for(spec, mode); });
  const SensitivityCurve c = about("", [&] { return sensitivity_curve(s, mode, lo, hi, static_cast<std::size_t>(n)); });
  const std::optional<Insensitivity> band = about("", [&] { return insensitivity(s, mode, threshold); });
  py::dict ins("vtol"_a = threshold, "low"_a = py::none(), "high"_a = py::none(), "width"_a = 0.0);
  if (band) ins = py::dict("vtol"_a = threshold, "low"_a = band->low, "high"_a = band->high, "width"_a = band->width());
  return py::dict("type"_a = std::string(shaper_type_name(spec.type)), "order"_a = to_python(cli::order_json(spec)),
                  "mode"_a = mode_fields(mode), "impulses"_a = impulse_fields(s), "duration"_a = s.duration(),
                  "ratio"_a = c.ratio, "vibration"_a = c.vibration, "insensitivity"_a = ins);
}

py::dict advise_py(py::handle freq, py::handle wn, py::handle zeta, py::handle shaper, py::handle step,
                   py::handle deadzone_range, const py::dict& options, const py::dict& ranges, const py::dict& plant) {
  const auto [mode, spec] = plant_and_spec(freq, wn, zeta, shaper, options, plant);
  if (!ranges.empty()) {  // over a box or through the drive's blocks: the CLI's own computation
    py::dict blocks;      // the drive's fixed blocks; the rest are ranges
    for (const char* k : {"rate_limit", "saturation", "backlash"})
      if (ranges.contains(k)) blocks[k] = ranges[k];
    cli::AdviseRequest r{mode,
                         spec,
                         number(step, "step"),
                         0.0,
                         0.0,
                         ranges_from(ranges),
                         drive_request_from(blocks, ranges.contains("K") ? ranges["K"] : py::none())};
    const std::pair<double, double> d = width_pair(deadzone_range, "deadzone_range");
    r.lo = d.first, r.hi = d.second;
    return to_python(about("", [&] { return cli::advise_report(r); }).json).cast<py::dict>();
  }
  const double H = number(step, "step");
  if (!py::isinstance<py::sequence>(deadzone_range) || py::len(deadzone_range) != 2)
    throw py::type_error("deadzone_range: expected a pair (lo, hi)");
  const auto range = py::reinterpret_borrow<py::sequence>(deadzone_range);
  const double lo = number(range[0], "deadzone_range", check::width);
  const double hi = number(range[1], "deadzone_range", check::width);
  const Shaper s = about("", [&] { return cli::shaper_for(spec, mode); });
  const DeadzoneAdvice a = about("", [&] { return advise_inverse_deadzone(s, mode, H, lo, hi); });
  return to_python(cli::advice_json({mode, spec, H, lo, hi}, a)).cast<py::dict>();
}

std::vector<ShaperType> families_of(py::handle shapers) {
  std::vector<ShaperType> out;
  if (shapers.is_none()) return out;
  const auto family = [](py::handle name) {  // as --shapers: every designable family but none
    const ShaperType t = choice(name, "shapers", designable_shaper_types(), shaper_type_name, ChoiceWording::cli);
    if (t == ShaperType::none) throw py::value_error("shapers: none is not a family to design");
    return t;
  };
  if (py::isinstance<py::str>(shapers)) return {family(shapers)};
  if (!py::isinstance<py::sequence>(shapers)) throw py::type_error("shapers: expected family names");
  for (py::handle name : shapers) out.push_back(family(name));
  return out;
}

// A range given or not: frequencies and lengths rising from above 0, damping ratios and widths
// (`widths`) from 0 with lo <= hi, as the CLI's --zeta-range 0:0.05.
std::optional<std::pair<double, double>> optional_pair(const py::dict& o, const char* name, bool widths = false) {
  if (!o.contains(name) || o[name].is_none()) return std::nullopt;
  return widths ? width_pair(o[name], name) : rising_pair(o[name], name);
}
// zeta_range: damping ratios 0 <= lo <= hi <= 0.9, as --zeta-range.
std::optional<std::pair<double, double>> optional_zeta_range(const py::dict& o) {
  const auto zetas = optional_pair(o, "zeta_range", true);
  if (zetas && zetas->second > 0.9) throw py::value_error("zeta_range: expected damping ratios in [0, 0.9]");
  return zetas;
}
std::optional<double> optional_kw(const py::dict& o, const char* name, std::string (*problem)(double) = check::finite) {
  return o.contains(name) ? optional_number(o[name], name, problem) : std::nullopt;
}

// max_evaluations, if given: an int >= 1.
std::optional<std::size_t> max_evaluations_from(const py::dict& o) {
  if (!o.contains("max_evaluations") || o["max_evaluations"].is_none()) return std::nullopt;
  require_int(o["max_evaluations"], "max_evaluations");
  const long long n = o["max_evaluations"].cast<long long>();
  if (n < 1) throw py::value_error("max_evaluations: expected an int >= 1");
  return static_cast<std::size_t>(n);
}

// design: posicast design's fields for the box the keywords give (their names are the options').
py::object design_py(const py::dict& o) {
  cli::DesignRequest r;
  cli::BoxRequest& b = r.box;
  b.ranges.freqs = optional_pair(o, "freq_range"), b.ranges.lengths = optional_pair(o, "length_range");
  if (b.ranges.freqs.has_value() == b.ranges.lengths.has_value())
    throw py::value_error(b.ranges.freqs ? "freq_range excludes length_range: give one of them, not both"
                                         : "one of freq_range (lo, hi) or length_range (l1, l2) is required");
  b.ranges.gravity = optional_kw(o, "gravity", check::positive).value_or(standard_gravity);
  b.zeta = optional_kw(o, "zeta", check::damping_ratio), b.ranges.zetas = optional_zeta_range(o);
  b.deadzone = optional_kw(o, "deadzone", check::width), b.ranges.deadzones = optional_pair(o, "deadzone_range", true);
  b.deadzone_negative = optional_kw(o, "deadzone_negative", check::width);
  b.ranges.deadzones_negative = optional_pair(o, "deadzone_negative_range", true);
  b.rate_limit = optional_kw(o, "rate_limit", check::positive), b.K = optional_kw(o, "K", check::positive);
  b.saturation = optional_kw(o, "saturation", check::positive), b.backlash = optional_kw(o, "backlash", check::width);
  b.step = optional_kw(o, "step");
  const std::optional<double> distance = optional_kw(o, "distance"), speed = optional_kw(o, "speed", check::positive),
                              accel = optional_kw(o, "accel", check::positive);
  if (distance.has_value() != speed.has_value()) throw py::value_error("distance and speed go together");
  if (distance) b.move = PointToPoint{*distance, *speed, accel};
  r.options.vtol = optional_kw(o, "vtol", check::vibration_fraction).value_or(0.05);
  r.options.compensate = o.contains("compensate") && py::bool_(o["compensate"]);
  r.options.max_duration = optional_kw(o, "max_duration", check::positive);
  if (o.contains("front")) r.options.front_points = static_cast<int>(number(o["front"], "front", check::non_negative));
  if (o.contains("shapers") && !o["shapers"].is_none()) r.options.families = families_of(o["shapers"]);
  const std::optional<double> scv = optional_kw(o, "scv", check::non_negative);
  if ((o.contains("printer") && py::bool_(o["printer"])) || scv || (accel && !distance))
    r.options.printer = PrinterMotion{accel.value_or(klipper_accel), scv.value_or(klipper_scv)};
  if (r.options.printer && !b.zeta && !b.ranges.zetas) b.ranges.zetas = cli::klipper_zeta_range;
  if (o.contains("objective") && !o["objective"].is_none()) {
    const std::string obj = py::str(o["objective"]);
    if (obj != "duration" && obj != "smoothing") throw py::value_error("objective: expected duration or smoothing");
    r.options.objective = obj == "smoothing" ? BoxObjective::smoothing : BoxObjective::duration;
  }
  r.options.threads = b.ranges.threads = threads_from(o);
  b.ranges.max_evaluations = max_evaluations_from(o);
  r.options.max_evaluations = b.ranges.evaluation_limit();
  const UncertainBox box = about("", [&] { return cli::box_of(b); });
  const BoxDesign d = about("", [&] { return cli::box_design_of(r, box); });
  return to_python(about("", [&] { return cli::design_json(r, box, d); }));
}
}  // namespace

unsigned threads_from(const py::dict& o) {
  if (!o.contains("threads") || o["threads"].is_none()) return 0;
  require_int(o["threads"], "threads");
  const long long n = o["threads"].cast<long long>();
  if (n < 1 || n > static_cast<long long>(max_threads))
    throw py::value_error(fmt::format("threads: expected an int from 1 to {}, got {}", max_threads, n));
  return static_cast<unsigned>(n);
}

// The box's ranges of predict, move and advise from their keywords (freq_range, length_range,
// gravity, zeta_range, deadzone_range, deadzone_negative_range, max_evaluations, threads).
cli::RangeBox ranges_from(const py::dict& o) {
  cli::RangeBox b;
  b.freqs = optional_pair(o, "freq_range"), b.lengths = optional_pair(o, "length_range");
  if (b.freqs && b.lengths) throw py::value_error("freq_range excludes length_range: give one of them, not both");
  if (o.contains("gravity") && !o["gravity"].is_none()) b.gravity = number(o["gravity"], "gravity", check::positive);
  b.zetas = optional_zeta_range(o), b.deadzones = optional_pair(o, "deadzone_range", true);
  b.deadzones_negative = optional_pair(o, "deadzone_negative_range", true);
  b.max_evaluations = max_evaluations_from(o);
  b.threads = threads_from(o);
  return b;
}

void bind_analysis(py::module_& m) {
  m.def("_design", &design_py, "options"_a, "design_for_box: the fields of posicast design --json, computed directly");
  m.def("_shaper", &shaper_py, "type"_a, "freq"_a, "wn"_a, "zeta"_a, "options"_a, "the shaper of posicast shaper");
  m.def("_sensitivity", &sensitivity_py, "freq"_a, "wn"_a, "zeta"_a, "shaper"_a, "vtol"_a, "from_"_a, "to"_a,
        "points"_a, "options"_a, "sensitivity_curve and insensitivity: the fields of posicast sensitivity --json");
  m.def("_advise", &advise_py, "freq"_a, "wn"_a, "zeta"_a, "shaper"_a, "step"_a, "deadzone_range"_a, "options"_a,
        "ranges"_a, "plant"_a = py::dict(),
        "advise_inverse_deadzone (or advise_over_box): the fields of posicast advise --json");
  m.def("_identify", &identify_py, "t"_a, "y"_a, "command"_a, "u"_a, "input"_a, "from_"_a, "to"_a, "settle"_a,
        "modes"_a, "fit_modes on the arrays: the fields of posicast identify --json");
  m.def("_identify_drive", &identify_drive_py, "t"_a, "command"_a, "velocity"_a,
        "fit_drive on the arrays: the fields of posicast identify-drive --json");
}

}  // namespace posicast::python
