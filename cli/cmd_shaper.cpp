// posicast shaper: design a shaper and print its impulses.
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "commands.hpp"
#include "options.hpp"

namespace posicast::cli {

void add_shaper_command(CLI::App& app) {
  struct Opts {
    ModeOptions mode;
    ShaperOptions shaper;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  auto* sub = app.add_subcommand("shaper", "design a shaper (eqs. 1-4) and print its impulses");
  o->mode.add(*sub);
  o->shaper.add(*sub, "--type", "zv");
  sub->add_flag("--json", o->json, "print one JSON object");
  sub->callback([o] {
    const Mode mode = o->mode.mode();
    const Shaper s = make_shaper(o->shaper.type, mode);
    const double residual = residual_vibration(s, mode);
    if (o->json) {
      print_json({{"type", s.type()}, {"mode", to_json(mode)}, {"impulses", to_json(s)},
                  {"duration", s.duration()}, {"residual", residual}});
      return;
    }
    fmt::print("{} shaper for wn = {:.6g} rad/s ({:.6g} Hz), zeta = {:.6g}\n", s.type(), mode.wn(),
               mode.freq_hz(), mode.zeta());
    for (const auto& p : s.impulses()) fmt::print("  t = {:<12.6g} s  a = {:.6g}\n", p.t, p.a);
    fmt::print("duration {:.6g} s, residual vibration at the design mode {:.3g}\n", s.duration(),
               residual);
  });
}

}  // namespace posicast::cli
