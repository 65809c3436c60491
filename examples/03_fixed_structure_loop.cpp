// Example 3: a controller whose shaper and drive are known when it is compiled. The ZV's two
// delayed taps become a template argument (FixedShaperStream<2>) and the drive, static blocks
// around one rate limiter, a LimiterChainStream: the same numbers as ShaperStream and
// ChainStream, without their per-sample dispatch on the form of the taps and the stages
// (docs/performance.md: what it buys). Built like example 2: -fno-exceptions -fno-rtti,
// posicast::rt only.
//
// A 1 kHz loop shapes a velocity step of 1 m/s for a 0.25 Hz sway (zeta 0.01) through Fig. 6's
// drive (inverse dead-zone d_m = 0.30, dead-zone d = 0.25, rate limit 2 m/s^2) into the crane
// payload of eq. (15), and runs the general streams beside it.
#include <bit>
#include <cstdint>
#include <cstdio>

#include <posicast/rt.hpp>

int main() {
  using namespace posicast;
  constexpr double dt = 1e-3;
  const Expected<Mode> sway = Mode::make_hz(0.25, 0.01);
  if (!sway) return 1;
  const Shaper zv = *design_zv(*sway);  // a valid mode has a ZV
  // How many delayed taps the ZV has on this grid: its delay pi/wd is not a whole number of
  // samples, so its second impulse is split between two (GridPlacement::split).
  std::printf("delayed taps on the 1 ms grid: %zu\n",
              ShaperStream::realize(zv, dt, GridPlacement::split)->delay.size());
  const Expected<Chain> drive = make_drive_chain({.inverse = 0.30, .deadzone = 0.25, .rate_limit = 2.0});
  Expected<FixedShaperStream<2>> shaper = FixedShaperStream<2>::make(zv, dt);  // or Status::tap_count_mismatch
  if (!drive || !shaper) return 1;
  Expected<LimiterChainStream> blocks = LimiterChainStream::make(*drive, dt);  // or Status::not_a_limiter_chain
  const SecondOrderPlant payload = SecondOrderPlant::crane_payload(*sway);
  Expected<PlantStream> plant = PlantStream::make(payload, dt);
  if (!blocks || !plant) return 1;
  // What the factories refuse: a ZV on three fixed taps, a drive without a rate limiter.
  std::printf("FixedShaperStream<3>: %s\n", message(FixedShaperStream<3>::make(zv, dt).status()));
  std::printf("LimiterChainStream of a dead-zone alone: %s\n",
              message(LimiterChainStream::make(*make_drive_chain({.deadzone = 0.25}), dt).status()));

  Expected<ShaperStream> general_shaper = ShaperStream::make(zv, dt);
  Expected<ChainStream> general_blocks = ChainStream::make(*drive, dt);
  if (!general_shaper || !general_blocks) return 1;
  bool same = true;
  double y = 0.0;
  for (int k = 0; k < 4000; ++k) {  // 4 s: past the shaper's delay and the limiter's ramp
    y = blocks->step(shaper->step(1.0));
    plant->step(y);
    same = same && std::bit_cast<std::uint64_t>(y) ==
                       std::bit_cast<std::uint64_t>(general_blocks->step(general_shaper->step(1.0)));
  }
  // The sway left at t = 4 s: `posicast predict --freq 0.25 --zeta 0.01 --inverse 0.3 --deadzone
  // 0.25 --rate-limit 2` gives |R|/H = 0.04906 when the limiter's last ramp ends (t_f = 2.246 s),
  // which decays by e^{-zeta wn (4 - t_f)} to 0.04772 here.
  const double sway_left = payload.residual(plant->state(), y).amplitude / payload.p_unit();
  std::printf("motor velocity %.4f m/s, residual sway at 4 s %.4f of an unshaped step's\n", y, sway_left);
  std::printf("same bits as ShaperStream -> ChainStream: %s\n", same ? "yes" : "no");
  return same ? 0 : 1;
}
