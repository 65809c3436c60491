// Example 01 of the C interface (examples/c/01_shaper_stream.c) computed with the C++ rt API:
// the same designs, taps and samples, printed by the same report.h, so that a ctest can demand
// the same bytes. It steps sample by sample where the example processes blocks: process() and
// step() promise the same bits too.
#include <cstdio>
#include <cstdlib>
#include <utility>
#include <vector>

#include "posicast/rt.hpp"
#include "report.h"

namespace {
using namespace posicast;

template <class T>
T get(Expected<T> made) {
  if (!made) {
    std::fprintf(stderr, "%s\n", message(made.status()));
    std::exit(1);
  }
  return *std::move(made);
}
}  // namespace

int main() {
  constexpr double freq_hz = 0.25, zeta = 0.01, dt = 1e-3;
  constexpr std::size_t samples = 3000;
  const Mode mode = get(Mode::make_hz(freq_hz, zeta));
  Shaper shaper;
  for (ShaperType type : {ShaperType::zvd, ShaperType::zv}) {  // the example's order; zv is streamed
    shaper = get(design_shaper(type, mode));
    std::vector<double> t, a;
    for (const Impulse& p : shaper.impulses()) {
      t.push_back(p.t);
      a.push_back(p.a);
    }
    report_impulses(shaper_type_name(type).data(), freq_hz, zeta, t.data(), a.data(), t.size());
  }
  ShaperStream stream = get(ShaperStream::make(shaper, dt, GridPlacement::split));
  std::vector<std::size_t> delays{0};  // the undelayed tap first (the ZV's first impulse is at 0)
  std::vector<double> gains{stream.taps().lead};
  delays.insert(delays.end(), stream.taps().delay.begin(), stream.taps().delay.end());
  gains.insert(gains.end(), stream.taps().gain.begin(), stream.taps().gain.end());
  report_taps(dt, delays.data(), gains.data(), delays.size());

  ChainStream chain = get(ChainStream::make(get(make_drive_chain({.inverse = 0.30, .deadzone = 0.25})), dt));
  std::vector<double> shaped(samples), motor(samples);
  for (std::size_t k = 0; k < samples; ++k) {
    shaped[k] = stream.step(1.0);
    motor[k] = chain.step(shaped[k]);
  }
  report_stream(shaped.data(), motor.data(), samples);
}
