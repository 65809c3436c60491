// Example 2: the real-time core alone, as firmware uses it: built with -fno-exceptions -fno-rtti,
// linked to posicast::rt only. Every object comes from a non-throwing factory that returns it or
// a Status; the sample loop is noexcept and allocation-free.
//
// A 1 kHz loop shapes a velocity step of 1 m/s for a 0.25 Hz sway (zeta 0.01), sends it through
// an inverse dead-zone that over-estimates the motor's dead-zone d = 0.25 by 20%, and the motor
// (its dead-zone) drives the crane payload G of eq. (15). The residual sway it leaves, relative to
// an unshaped unit step's, is eq. (26)'s 0.0485.
#include <cstddef>
#include <cstdio>

#include <posicast/rt.hpp>

namespace {
// Reports a factory's refusal the way firmware would: one line, and a code to act on.
template <class T>
bool check(const posicast::Expected<T>& made, const char* what) {
  if (made) return true;
  std::printf("%s: %s\n", what, posicast::message(made.status()));
  return false;
}
}  // namespace

int main() {
  using namespace posicast;
  constexpr double dt = 1e-3;
  const Expected<Mode> sway = Mode::make_hz(0.25, 0.01);
  if (!check(sway, "mode")) return 1;
  const Expected<Shaper> zv = design_zv(*sway);
  if (!check(zv, "shaper")) return 1;
  Expected<ShaperStream> shaper = ShaperStream::make(*zv, dt);
  const Expected<Chain> drive = make_drive_chain({.inverse = 0.30, .deadzone = 0.25});
  if (!check(shaper, "shaper stream") || !check(drive, "drive")) return 1;
  Expected<ChainStream> blocks = ChainStream::make(*drive, dt);
  const SecondOrderPlant payload = SecondOrderPlant::crane_payload(*sway);
  Expected<PlantStream> plant = PlantStream::make(payload, dt);
  if (!check(blocks, "drive stream") || !check(plant, "plant stream")) return 1;

  // A bad parameter is a Status, never an exception:
  const Expected<DeadZone> bad = DeadZone::make(-1.0);
  std::printf("DeadZone::make(-1): %s\n", message(bad.status()));

  // Until the shaper's last tap has arrived (t = 2.002 s); the sway left then is the residual
  // the move leaves (it decays as e^{-zeta wn t} from there on).
  double y = 0.0;  // what the motor does
  for (std::size_t k = 0; k <= shaper->delay_samples(); ++k) {
    y = blocks->step(shaper->step(1.0));
    plant->step(y);
  }
  const double sway_left = payload.residual(plant->state(), y).amplitude / payload.p_unit();
  std::printf("motor velocity %.4f m/s, residual sway %.4f of an unshaped step's\n", y, sway_left);
}
