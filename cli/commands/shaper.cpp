#include "commands/shaper.hpp"

#include <fmt/format.h>

namespace posicast::cli {

Report shaper_report(const ShaperRequest& r) {
  const Shaper s = make_shaper(r.type, r.mode);
  const double residual = residual_vibration(s, r.mode);
  Report out;
  out.json = {{"type", shaper_type_name(s.type())}, {"mode", to_json(r.mode)}, {"impulses", to_json(s)},
              {"duration", s.duration()}, {"residual", residual}};
  out.text = fmt::format("{} shaper for wn = {:.6g} rad/s ({:.6g} Hz), zeta = {:.6g}\n", shaper_type_name(s.type()),
                         r.mode.wn(), r.mode.freq_hz(), r.mode.zeta());
  for (const auto& p : s.impulses()) out.text += fmt::format("  t = {:<12.6g} s  a = {:.6g}\n", p.t, p.a);
  out.text += fmt::format("duration {:.6g} s, residual vibration at the design mode {:.3g}\n", s.duration(), residual);
  return out;
}

}  // namespace posicast::cli
