#include "commands/shaper.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace posicast::cli {

Report shaper_report(const ShaperRequest& r) {
  ShaperSpec spec = r.spec;
  spec.modes = r.modes;
  const Shaper s = make_shaper(spec, r.modes.front());
  nlohmann::json modes = nlohmann::json::array();
  double residual = 0.0;  // the largest over the design modes
  for (const Mode& m : r.modes) {
    modes.push_back(to_json(m));
    residual = std::max(residual, residual_vibration(s, m));
  }
  const std::string_view family = shaper_type_name(r.spec.type);
  Report out;
  out.json = {
      {"type", family}, {"modes", modes}, {"impulses", to_json(s)}, {"duration", s.duration()}, {"residual", residual}};
  if (r.modes.size() == 1) out.json["mode"] = modes[0];
  out.text = fmt::format("{} shaper", family);
  for (const Mode& m : r.modes)
    out.text += fmt::format("{} wn = {:.6g} rad/s ({:.6g} Hz), zeta = {:.6g}", &m == &r.modes.front() ? " for" : ",",
                            m.wn(), m.freq_hz(), m.zeta());
  out.text += fmt::format("\n");
  for (const auto& p : s.impulses()) out.text += fmt::format("  t = {:<12.6g} s  a = {:.6g}\n", p.t, p.a);
  out.text += fmt::format("{} impulses, duration {:.6g} s, residual vibration at the design mode{} {:.3g}\n",
                          s.impulses().size(), s.duration(), r.modes.size() > 1 ? "s (largest)" : "", residual);
  if (r.dt) {
    const ShaperStream::Taps taps = [&] {
      Expected<ShaperStream::Taps> t = ShaperStream::realize(s, *r.dt, r.placement);
      if (!t) throw Error(fmt::format("--dt {}: {}", *r.dt, message(t.status())));
      return *std::move(t);
    }();
    nlohmann::json rows = nlohmann::json::array();
    out.text += fmt::format("taps at dt = {:.6g} s ({} placement): delay (samples), weight\n", *r.dt,
                            placement_name(r.placement));
    const auto tap = [&](std::size_t delay, double weight) {
      rows.push_back({{"delay", delay}, {"weight", weight}});
      out.text += fmt::format("  {:>10}  {:.17g}\n", delay, weight);
    };
    if (taps.lead != 0.0) tap(0, taps.lead);
    for (std::size_t i = 0; i < taps.delay.size(); ++i) tap(taps.delay[i], taps.gain[i]);
    out.json["dt"] = *r.dt;
    out.json["placement"] = placement_name(r.placement);
    out.json["taps"] = rows;
  }
  return out;
}

}  // namespace posicast::cli
