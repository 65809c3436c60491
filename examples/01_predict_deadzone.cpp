// Example 1: how much sway does a ZV-shaped crane move leave through a drive with a dead-zone,
// and how much of it does an inverse dead-zone with a 20% wrong width take away?
#include <cstdio>

#include <posicast/posicast.hpp>

int main() {
  using namespace posicast;
  const Mode sway = Mode::from_hz(0.25, 0.01);              // payload pendulum: 0.25 Hz, zeta 0.01
  const PiecewiseLinear move = PiecewiseLinear::step(1.0);  // velocity step to H = 1 m/s
  const PiecewiseLinear shaped = shape(move, zv_shaper(sway));

  const Chain drive = drive_chain({.deadzone = 0.25});  // d = 25% of H
  const PiecewiseLinear y = exact_output(drive, shaped);
  std::printf("dead-zone only:     |R| = %.4f (eq. 12 says %.4f)\n", r_value(y, sway).magnitude(),
              closed_form::zv_step_deadzone(1.0, 0.25, sway.zeta()));

  const Chain mitigated = drive_chain({.inverse = 0.30, .deadzone = 0.25});  // d_m over-estimates d by 20%
  std::printf("with inverse (E=0.2): |R| = %.4f (eq. 26 says %.4f)\n",
              r_value(exact_output(mitigated, shaped), sway).magnitude(),
              closed_form::zv_step_inverse_deadzone(1.0, 0.25, 0.2, sway.zeta()));

  // The same drive sample by sample, as inside a 1 kHz controller loop.
  ShaperStream shaper(zv_shaper(sway), 1e-3);
  ChainStream blocks(mitigated, 1e-3);
  double u_plant = 0.0;
  for (int k = 0; k < 5000; ++k) u_plant = blocks.step(shaper.step(1.0));
  std::printf("streamed drive output after 5 s: %.4f m/s\n", u_plant);
}
