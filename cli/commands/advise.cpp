#include "commands/advise.hpp"

#include <cmath>

#include <fmt/format.h>

#include "commands/shaper.hpp"
#include "posicast/analysis/advise.hpp"

namespace posicast::cli {

Report advise_report(const AdviseRequest& r) {
  const Shaper s = shaper_for(r.spec, r.mode);
  const DeadzoneAdvice a = naming_options([&] { return advise_inverse_deadzone(s, r.mode, r.H, r.lo, r.hi); });
  const double H = std::abs(r.H);
  Report out;
  out.json = {{"type", shaper_type_name(r.spec.type)},
              {"mode", to_json(r.mode)},
              {"H", r.H},
              {"deadzone_range", {r.lo, r.hi}},
              {"d_m", a.d_m},
              {"worst_mitigated", a.mitigated.value},
              {"worst_mitigated_d", a.mitigated.d},
              {"worst_unmitigated", a.unmitigated.value},
              {"worst_unmitigated_d", a.unmitigated.d},
              {"mitigate", a.mitigate}};
  out.text = fmt::format(
      "{} shaper for wn = {:.6g} rad/s ({:.6g} Hz), zeta = {:.6g}; step H = {:.6g}; dead-zone "
      "d in [{:.6g}, {:.6g}]\n",
      shaper_type_name(r.spec.type), r.mode.wn(), r.mode.freq_hz(), r.mode.zeta(), r.H, r.lo, r.hi);
  out.text += fmt::format("  without an inverse: worst |R| = {:.9g} (|R|/H = {:.6g}) at d = {:.9g}\n",
                          a.unmitigated.value, a.unmitigated.value / H, a.unmitigated.d);
  if (a.mitigate) {
    out.text += fmt::format("  with d_m = {:.9g}: worst |R| = {:.9g} (|R|/H = {:.6g}) at d = {:.9g}\n", a.d_m,
                            a.mitigated.value, a.mitigated.value / H, a.mitigated.d);
    out.text += fmt::format("advice: use the inverse dead-zone with d_m = {:.9g}\n", a.d_m);
  } else {
    out.text += "advice: no inverse dead-zone: no d_m lowers the worst case over the range\n";
  }
  return out;
}

}  // namespace posicast::cli
