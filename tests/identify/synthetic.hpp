#pragma once
// Synthetic logs with known parameters for the identify tests (fixed seeds): a free decay with
// offset, drift and white noise, computed from its closed form; a drive log of held commands run
// through posicast's drive model (the model the estimator assumes, rt/actuator.hpp), plus noise;
// and expect_error, for the refusals.
#include <gtest/gtest.h>

#include <algorithm>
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

// AR(1) noise e_t = rho e_{t-1} + w_t, stationary from its first sample, of marginal sd `sd`.
inline std::vector<double> ar1_noise(std::size_t n, double sd, double rho, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, sd * std::sqrt(1.0 - rho * rho));
  std::vector<double> e(n);
  double x = std::normal_distribution<double>(0.0, sd)(rng);
  for (double& v : e) v = x, x = rho * x + gauss(rng);
  return e;
}

// An oscillator driven by a base's acceleration f: q'' + 2 zeta wn q' + wn^2 q = f, seen as gain q
// in the log, from q(t0) = q0, q'(t0) = v0.
struct Oscillator {
  double freq = 1.0, zeta = 0.02, gain = 1.0, q0 = 0.0, v0 = 0.0;
};

enum class Input { acceleration, velocity, position };

// y = offset + sum gain_k q_k at the times t, the input u taken linear between samples (what the
// estimator assumes), integrated by classical Runge-Kutta with 32 steps per sample: an independent
// computation of the response (the estimator propagates it exactly, rt/plant.hpp). Position input:
// the velocity is constant over each step, so q' jumps by the change of slope at each sample.
inline std::vector<double> forced_response(const std::vector<Oscillator>& modes, const std::vector<double>& t,
                                           const std::vector<double>& u, Input input, double offset = 0.0) {
  std::vector<double> y(t.size(), offset);
  for (const Oscillator& m : modes) {
    const double wn = two_pi * m.freq, c = 2.0 * m.zeta * wn, k = wn * wn;
    double q = m.q0, v = m.v0, previous_slope = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      y[i] += m.gain * q;
      if (i + 1 == t.size()) break;
      const double dt = t[i + 1] - t[i], slope = (u[i + 1] - u[i]) / dt;
      if (input == Input::position) v += slope - (i == 0 ? 0.0 : previous_slope);
      previous_slope = slope;
      const auto f = [&](double s) {
        return input == Input::acceleration ? u[i] + slope * s : input == Input::velocity ? slope : 0.0;
      };
      const int sub = 32;
      const double h = dt / sub;
      for (int j = 0; j < sub; ++j) {
        const double s0 = j * h;
        const auto acc = [&](double s, double qq, double vv) { return f(s) - c * vv - k * qq; };
        const double k1q = v, k1v = acc(s0, q, v);
        const double k2q = v + 0.5 * h * k1v, k2v = acc(s0 + 0.5 * h, q + 0.5 * h * k1q, v + 0.5 * h * k1v);
        const double k3q = v + 0.5 * h * k2v, k3v = acc(s0 + 0.5 * h, q + 0.5 * h * k2q, v + 0.5 * h * k2v);
        const double k4q = v + h * k3v, k4v = acc(s0 + h, q + h * k3q, v + h * k3v);
        q += h / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
        v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
      }
    }
  }
  return y;
}

// A trolley's velocity, sampled at fs: moves at +-speed (random sign, 0.4 to 1 of it), reached
// and left at `accel`, cruising 1 to 4 s, then resting 0 to 3 s, for n samples. Moving
// throughout when rest = false.
inline std::vector<double> trolley_velocity(std::size_t n, double fs, double speed, double accel, std::uint64_t seed,
                                            bool rest = true) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> v(n, 0.0);
  double target = 0.0, current = 0.0, until = 0.0;
  bool moving = false;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / fs;
    if (t >= until) {
      moving = !rest || !moving;
      target = moving ? (u(rng) < 0.5 ? -1.0 : 1.0) * speed * (0.4 + 0.6 * u(rng)) : 0.0;
      until = t + (moving ? 1.0 + 3.0 * u(rng) : 3.0 * u(rng));
    }
    const double step = accel / fs;
    current += std::clamp(target - current, -step, step);
    v[i] = current;
  }
  return v;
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
