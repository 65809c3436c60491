#pragma once
// Synthetic logs with known parameters for the identify tests (fixed seeds): a free decay with
// offset, drift and white noise, computed from its closed form; a drive log of held commands run
// through posicast's drive model (the model the estimator assumes, rt/actuator.hpp), plus noise;
// and expect_error, for the refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "posicast/rt/actuator.hpp"
#include "posicast/rt/chain_stream.hpp"
#include "posicast/rt/status.hpp"

namespace identify_test {

constexpr double two_pi = 2.0 * std::numbers::pi;

struct Decay {
  double freq = 1.0;  // undamped natural frequency, Hz
  double zeta = 0.02;
  double amplitude = 1.0;  // envelope at t0
  double phase = 0.3;      // rad
};

struct DecayLog {
  std::vector<double> t, y;
};

// y = offset + drift (t - t0) + sum_k A_k e^{-zeta_k wn_k tau} cos(wd_k tau + phase_k) + noise, at
// fs Hz, n samples from t0.
inline DecayLog decay_log(const std::vector<Decay>& modes, double fs, std::size_t n, double noise, std::uint64_t seed,
                          double offset = 0.0, double drift = 0.0, double t0 = 0.0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, noise);
  DecayLog log;
  for (std::size_t k = 0; k < n; ++k) {
    const double tau = static_cast<double>(k) / fs;
    double y = offset + drift * tau;
    for (const Decay& m : modes) {
      const double wn = two_pi * m.freq;
      const double wd = wn * std::sqrt(1.0 - m.zeta * m.zeta);
      y += m.amplitude * std::exp(-m.zeta * wn * tau) * std::cos(wd * tau + m.phase);
    }
    log.t.push_back(t0 + tau);
    log.y.push_back(y + (noise > 0.0 ? gauss(rng) : 0.0));
  }
  return log;
}

struct DriveTruth {
  double d_pos = 0.1, d_neg = 0.1, rate = 2.0;  // widths in units of full speed, rate in full speed / s
};

struct DriveLog {
  std::vector<double> t, cmd, v;
};

// `holds` commands uniform in [-1, 1], each held 1 to 4 s, run through the drive model at fs Hz,
// plus white noise of sd `noise` on the velocity.
inline DriveLog drive_log(const DriveTruth& d, double fs, int holds, double noise, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> command(-1.0, 1.0), hold(1.0, 4.0);
  std::normal_distribution<double> gauss(0.0, noise);
  posicast::Drive drive;
  drive.deadzone = d.d_pos;
  drive.deadzone_negative = d.d_neg;
  drive.rate_limit = d.rate;
  posicast::ChainStream stream(posicast::drive_chain(drive), 1.0 / fs);
  DriveLog log;
  std::size_t k = 0;
  for (int h = 0; h < holds; ++h) {
    const double u = h == 0 ? 0.0 : command(rng);
    const auto samples = static_cast<std::size_t>(hold(rng) * fs);
    for (std::size_t i = 0; i < samples; ++i, ++k) {
      log.t.push_back(static_cast<double>(k) / fs);
      log.cmd.push_back(u);
      log.v.push_back(stream.step(u) + gauss(rng));
    }
  }
  return log;
}

// f() throws posicast::Error with `part` in its message.
inline void expect_error(const std::function<void()>& f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no Error; expected one containing: " << part;
  } catch (const posicast::Error& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what() << "\nexpected: " << part;
  }
}

}  // namespace identify_test
