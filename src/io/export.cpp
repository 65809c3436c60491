// posicast export: the formats' names, the checks they share, the json export and the dispatch.
#include "posicast/io/export.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>

#include <fmt/format.h>

#include "export_detail.hpp"
#include "posicast/io/export_tracking.hpp"
#include "posicast/rt/shaper_families.hpp"

namespace posicast {

namespace {
constexpr std::array kFormats{ExportFormat::c_header, ExportFormat::klipper, ExportFormat::rrf,
                              ExportFormat::marlin,   ExportFormat::st,      ExportFormat::json};
constexpr std::array kExportAxes{ExportAxis::x, ExportAxis::y, ExportAxis::xy};

bool needs_dt(ExportFormat f) noexcept { return f == ExportFormat::c_header || f == ExportFormat::st; }
bool takes_dt(ExportFormat f) noexcept { return needs_dt(f) || f == ExportFormat::json; }
bool takes_name(ExportFormat f) noexcept { return needs_dt(f); }
bool takes_axis(ExportFormat f) noexcept { return f == ExportFormat::klipper || f == ExportFormat::marlin; }

// IEC 61131-3's keywords and elementary types, and the names the function block declares itself:
// a function block so named does not compile (ST is case-insensitive).
constexpr auto kStReserved = std::to_array<std::string_view>(
    {"ABSTRACT", "ACTION", "AND", "ANY", "ARRAY", "AT", "BOOL", "BY", "BYTE", "CASE", "CHAR", "CLASS", "CONFIGURATION",
     "CONSTANT", "CONTINUE", "DATE", "DATE_AND_TIME", "DINT", "DO", "DT", "DWORD", "ELSE", "ELSIF", "EN", "END_ACTION",
     "END_CASE", "END_CLASS", "END_CONFIGURATION", "END_FOR", "END_FUNCTION", "END_FUNCTION_BLOCK", "END_IF",
     "END_INTERFACE", "END_METHOD", "END_NAMESPACE", "END_PROGRAM", "END_REPEAT", "END_RESOURCE", "END_STEP",
     "END_STRUCT", "END_TRANSITION", "END_TYPE", "END_VAR", "END_WHILE", "ENO", "EXIT", "EXTENDS", "FALSE", "FINAL",
     "FOR", "FROM", "FUNCTION", "FUNCTION_BLOCK", "IF", "IMPLEMENTS", "INT", "INTERFACE", "INTERNAL", "INTERVAL",
     "LDATE", "LDT", "LINT", "LREAL", "LTIME", "LTOD", "LWORD", "METHOD", "MOD", "NAMESPACE", "NOT", "NULL", "OF", "ON",
     "OR", "OVERRIDE", "PRIORITY", "PRIVATE", "PROGRAM", "PROTECTED", "PUBLIC", "READ_ONLY", "READ_WRITE", "REAL",
     "REF", "REF_TO", "REPEAT", "RESOURCE", "RETAIN", "RETURN", "SINT", "STEP", "STRING", "STRUCT", "SUPER", "TASK",
     "THEN", "THIS", "TIME", "TO", "TOD", "TRUE", "TYPE", "UDINT", "UINT", "ULINT", "UNTIL", "USINT", "VAR",
     "VAR_ACCESS", "VAR_CONFIG", "VAR_EXTERNAL", "VAR_GLOBAL", "VAR_INPUT", "VAR_IN_OUT", "VAR_OUTPUT", "VAR_TEMP",
     "WCHAR", "WHILE", "WITH", "WORD", "WSTRING", "XOR", "R_EDGE", "F_EDGE",
     // the function block's own names
     "U", "Y", "SIZE", "LEAD", "N_TAPS", "DELAY", "OFFSET", "GAIN", "HIST", "HEAD", "EVEN", "ODD", "ABS", "MIN",
     "MAX"});

bool st_reserved(std::string_view s) noexcept {
  std::string up(s);
  for (char& c : up) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  const auto in = [&up](const auto& list) { return std::find(list.begin(), list.end(), up) != list.end(); };
  return in(kStReserved);
}

std::string impulses_json(const Shaper& s) {
  std::string out = "[";
  for (const Impulse& p : s.impulses())
    out += fmt::format("{}{{\"t\": {}, \"a\": {}}}", out.size() > 1 ? ", " : "", p.t, p.a);
  return out + "]";
}

template <class T>
std::string array_json(const std::vector<T>& v) {
  return fmt::format("[{}]", fmt::join(v, ", "));
}

std::string json_export(const ExportRequest& r) {
  const ShaperFamily* family = find_shaper_family(r.spec.type);
  std::string out = fmt::format("{{\n  \"posicast\": \"{}\",\n  \"type\": \"{}\",\n", POSICAST_EXPORT_VERSION,
                                shaper_type_name(r.spec.type));
  if (const unsigned n = detail::zvd_order(r.spec); n > 0) out += fmt::format("  \"order\": {},\n", n);
  if (family != nullptr && family->vtol) out += fmt::format("  \"vtol\": {},\n", r.spec.design.vtol);
  if (family != nullptr && family->band)
    out += fmt::format("  \"band\": [{}, {}],\n", r.spec.design.band_low, r.spec.design.band_high);
  out += "  \"modes\": [";
  double residual = 0.0;
  for (const Mode& m : r.modes) {
    out += fmt::format("{}{{\"wn\": {}, \"freq_hz\": {}, \"zeta\": {}}}", &m == &r.modes.front() ? "" : ", ", m.wn(),
                       m.freq_hz(), m.zeta());
    residual = std::max(residual, residual_vibration(r.shaper, m));
  }
  out += fmt::format("],\n  \"impulses\": {},\n  \"duration\": {},\n  \"residual\": {}", impulses_json(r.shaper),
                     r.shaper.duration(), residual);
  if (r.dt) {
    const ShaperStream::Taps taps = detail::taps_of(r);
    double grid = 0.0;
    for (const Mode& m : r.modes) grid = std::max(grid, residual_vibration(taps.realized, m));
    out += fmt::format(
        ",\n  \"dt\": {},\n  \"placement\": \"{}\",\n  \"taps\": {{\"lead\": {}, \"delay\": {}, \"gain\": {}}},\n"
        "  \"realized\": {},\n  \"grid_residual\": {}",
        *r.dt, r.placement == GridPlacement::split ? "split" : "nearest", taps.lead, array_json(taps.delay),
        array_json(taps.gain), impulses_json(taps.realized), grid);
  }
  return out + "\n}\n";
}

// "rrf, c-header, st or json": the formats that take the request's shaper.
std::string formats_taking(const ExportRequest& r) {
  std::vector<std::string_view> ok;
  for (ExportFormat f : kFormats)
    if (!export_refusal(f, r)) ok.push_back(export_format_name(f));
  std::string out;
  for (std::size_t i = 0; i < ok.size(); ++i)
    out += fmt::format("{}{}", i == 0 ? "" : i + 1 == ok.size() ? " or " : ", ", ok[i]);
  return out;
}
}  // namespace

std::span<const ExportFormat> export_formats() noexcept { return kFormats; }

std::string_view export_format_name(ExportFormat format) noexcept {
  switch (format) {
    case ExportFormat::c_header: return "c-header";
    case ExportFormat::klipper: return "klipper";
    case ExportFormat::rrf: return "rrf";
    case ExportFormat::marlin: return "marlin";
    case ExportFormat::st: return "st";
    case ExportFormat::json: return "json";
  }
  return "unknown";
}

std::span<const ExportAxis> export_axes() noexcept { return kExportAxes; }

std::string_view export_axis_name(ExportAxis axis) noexcept {
  switch (axis) {
    case ExportAxis::x: return "x";
    case ExportAxis::y: return "y";
    case ExportAxis::xy: return "xy";
  }
  return "unknown";
}

void check_export_arguments(const ExportRequest& r) {
  const std::string_view f = export_format_name(r.format);
  if (needs_dt(r.format) && !r.dt) throw ArgumentError("dt", fmt::format(" is required by --format {}", f));
  if (r.dt && !takes_dt(r.format))
    throw ArgumentError("dt", fmt::format(" is not used by --format {} (only by c-header, st, json)", f));
  if (r.dt && !(*r.dt > 0.0)) throw ArgumentError("dt", fmt::format(" {} must be a sample step > 0 s", *r.dt));
  if (!detail::good_name(r.name))
    throw ArgumentError("name", fmt::format(" must be a letter, then letters, digits and single underscores "
                                            "(not last), at most {} characters",
                                            detail::kMaxName));
  if (r.format == ExportFormat::st && st_reserved(r.name))
    throw ArgumentError("name", fmt::format(" {} is a Structured Text keyword or type, or a name the function block "
                                            "declares (u, y, LEAD, GAIN, ...): expected another identifier",
                                            r.name));
  if (r.placement == GridPlacement::ramp)
    throw ArgumentError("placement",
                        " ramp is not exported: the taps written are fixed, without the rate limiter "
                        "ramp realizes (RampShaperStream); expected split or nearest");
  if (r.name != ExportRequest{}.name && !takes_name(r.format))
    throw ArgumentError("name", fmt::format(" is not used by --format {} (only by c-header, st)", f));
  if (r.axis != ExportAxis::x && !takes_axis(r.format))
    throw ArgumentError("axis", fmt::format(" is not used by --format {} (only by klipper, marlin)", f));
  if (r.modes.empty()) throw ArgumentError("freq", " is required: the design mode");
  if (!r.freq_range) return;
  if (r.format != ExportFormat::c_header)
    throw ArgumentError("freq_range", fmt::format(": the scheduled shaper exports as c-header only, not {}", f));
  if (!(r.freq_range->first > 0.0 && r.freq_range->first < r.freq_range->second && std::isfinite(r.freq_range->second)))
    throw ArgumentError("freq_range", fmt::format(" {}:{}: expected frequencies in Hz with 0 < LO < HI",
                                                  r.freq_range->first, r.freq_range->second));
}

std::optional<std::string> export_refusal(ExportFormat format, const ExportRequest& r) {
  if (format == ExportFormat::c_header || format == ExportFormat::st || format == ExportFormat::json)
    return std::nullopt;  // the taps of any shaper
  return detail::firmware_refusal(format, r);
}

std::string export_text(const ExportRequest& r) {
  check_export_arguments(r);
  if (const auto why = export_refusal(r.format, r))
    throw ArgumentError(
        "format", fmt::format(" {}: {}; --format {} takes it", export_format_name(r.format), *why, formats_taking(r)));
  if (r.freq_range)
    return tracking_c_header({r.shaper,
                              fmt::format("{}, zeta {}", shaper_type_name(r.spec.type), r.modes.front().zeta()), *r.dt,
                              r.freq_range->first, r.freq_range->second, r.amplitudes, r.name});
  switch (r.format) {
    case ExportFormat::c_header: return detail::c_header(r);
    case ExportFormat::st: return detail::structured_text(r);
    case ExportFormat::klipper: return detail::klipper_section(r);
    case ExportFormat::rrf: return detail::rrf_command(r);
    case ExportFormat::marlin: return detail::marlin_command(r);
    case ExportFormat::json: break;
  }
  return json_export(r);
}

namespace detail {
std::string include_guard(std::string_view name) {
  std::string guard;
  for (char c : name) guard += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return guard;
}

bool good_name(std::string_view s) noexcept {
  if (s.empty() || s.size() > kMaxName || std::isalpha(static_cast<unsigned char>(s[0])) == 0) return false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (std::isalnum(c) == 0 && c != '_') return false;
    if (c == '_' && (i + 1 == s.size() || s[i + 1] == '_')) return false;
  }
  return true;
}

std::string exact(double x) {
  std::string s = fmt::format("{}", x);
  if (s.find_first_of(".ni") != std::string::npos) return s;  // has a point, or inf / nan
  const std::size_t e = s.find('e');
  return e == std::string::npos ? s + ".0" : s.insert(e, ".0");
}

unsigned zvd_order(const ShaperSpec& spec) {
  if (spec.type == ShaperType::zvdd) return 2;
  if (spec.type != ShaperType::zvd) return 0;
  return spec.design.order != 0 ? spec.design.order : find_shaper_family(ShaperType::zvd)->order;
}

std::string describe(const ExportRequest& r) {
  std::string out = fmt::format("{}", shaper_type_name(r.spec.type));
  const ShaperFamily* family = find_shaper_family(r.spec.type);
  if (const unsigned n = zvd_order(r.spec); r.spec.type == ShaperType::zvd && n != family->order)
    out += fmt::format(" order {}", n);
  if (family != nullptr && family->vtol) out += fmt::format(" (vtol {})", r.spec.design.vtol);
  if (family != nullptr && family->band)
    out += fmt::format(" (band {}:{})", r.spec.design.band_low, r.spec.design.band_high);
  out += " shaper for";
  for (const Mode& m : r.modes)
    out += fmt::format("{} {:.6g} Hz (wn {:.6g} rad/s), zeta {:.6g}", &m == &r.modes.front() ? "" : ",", m.freq_hz(),
                       m.wn(), m.zeta());
  return out;
}

std::string provenance(ExportFormat format) {
  return fmt::format("posicast {} export --format {}", POSICAST_EXPORT_VERSION, export_format_name(format));
}

ShaperStream::Taps taps_of(const ExportRequest& r) {
  Expected<ShaperStream::Taps> taps = ShaperStream::realize(r.shaper, *r.dt, r.placement);
  if (!taps) throw ArgumentError("dt", fmt::format(" {}: {}", *r.dt, message(taps.status())));
  return *std::move(taps);
}

}  // namespace detail

}  // namespace posicast
