#include "posicast/identify/welch.hpp"

#include <bit>
#include <cmath>
#include <complex>
#include <numbers>

#include <fmt/format.h>
#include <unsupported/Eigen/FFT>

#include "posicast/rt/status.hpp"

namespace posicast {

namespace {
constexpr std::size_t probe_rows = 256;  // rows read before the segment is chosen
}

WelchAccumulator::WelchAccumulator(std::size_t channels, double segment_seconds, std::size_t segment)
    : channels_(channels), segment_seconds_(segment_seconds), held_(channels), sum_(channels) {
  if (channels == 0) throw ArgumentError("channels", " must be at least 1");
  if (segment != 0 && (segment < 16 || !std::has_single_bit(segment)))
    throw ArgumentError("segment", fmt::format(" must be a power of two >= 16, got {}", segment));
  if (segment == 0 && !(std::isfinite(segment_seconds) && segment_seconds > 0.0))
    throw ArgumentError("segment", fmt::format(" of {} s: must be > 0", segment_seconds));
  segment_ = segment;
  if (segment_ != 0) choose_segment();
}

void WelchAccumulator::choose_segment() {
  if (segment_ == 0) {
    const double fs = static_cast<double>(rows_ - 1) / (t_last_ - t_first_);
    segment_ = std::max<std::size_t>(16, std::bit_ceil(static_cast<std::size_t>(std::ceil(segment_seconds_ * fs))));
  }
  window_.resize(segment_);
  for (std::size_t n = 0; n < segment_; ++n)
    window_[n] = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * static_cast<double>(n) / static_cast<double>(segment_));
  for (auto& s : sum_) s.assign(segment_ / 2 + 1, 0.0);
}

void WelchAccumulator::add(double t, std::span<const double> values) {
  if (values.size() != channels_) throw ArgumentError("values", " must have one value per channel");
  if (rows_ == 0) t_first_ = t;
  else max_step_ = std::max(max_step_, t - t_last_);
  t_last_ = t;
  ++rows_;
  for (std::size_t c = 0; c < channels_; ++c) held_[c].push_back(values[c]);
  if (segment_ == 0) {
    if (rows_ < probe_rows) return;
    choose_segment();
  }
  run_segments();
}

void WelchAccumulator::run_segments() {
  if (held_[0].size() < segment_) return;
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  std::vector<double> x(segment_);
  std::vector<std::complex<double>> X;
  const std::size_t hop = segment_ / 2;
  while (held_[0].size() >= segment_) {
    for (std::size_t c = 0; c < channels_; ++c) {
      double mean = 0.0;
      for (std::size_t n = 0; n < segment_; ++n) mean += held_[c][n];
      mean /= static_cast<double>(segment_);
      for (std::size_t n = 0; n < segment_; ++n) x[n] = window_[n] * (held_[c][n] - mean);
      fft.fwd(X, x);
      for (std::size_t k = 0; k < sum_[c].size(); ++k) sum_[c][k] += std::norm(X[k]);
      held_[c].erase(held_[c].begin(), held_[c].begin() + static_cast<std::ptrdiff_t>(hop));
    }
    ++segments_;
  }
}

WelchSpectrum WelchAccumulator::spectrum() const {
  const double duration = t_last_ - t_first_;
  const double fs = rows_ > 1 ? static_cast<double>(rows_ - 1) / duration : 0.0;
  if (segments_ < 2)
    throw Error(
        fmt::format("too short a log: {} rows ({:.4g} s) hold {} Welch segments of {} samples, at least 2 "
                    "are needed ({} rows)",
                    rows_, duration, segments_, segment_ ? fmt::format("{}", segment_) : "(not chosen)",
                    segment_ ? 3 * segment_ / 2 : probe_rows));
  WelchSpectrum s;
  s.fs = fs;
  s.segment = segment_;
  s.segments = segments_;
  s.samples = rows_;
  s.duration = duration;
  s.resolution = fs / static_cast<double>(segment_);
  s.max_gap = max_step_ / (duration / static_cast<double>(rows_ - 1));
  double w2 = 0.0;
  for (double w : window_) w2 += w * w;
  const std::size_t bins = segment_ / 2 + 1;
  s.freq.resize(bins);
  for (std::size_t k = 0; k < bins; ++k) s.freq[k] = static_cast<double>(k) * s.resolution;
  for (std::size_t c = 0; c < channels_; ++c) {
    std::vector<double> p(bins);
    for (std::size_t k = 0; k < bins; ++k)
      p[k] = sum_[c][k] / static_cast<double>(segments_) / (fs * w2) * (k == 0 || k + 1 == bins ? 1.0 : 2.0);
    s.psd.push_back(std::move(p));
  }
  return s;
}

WelchSpectrum welch(std::span<const double> t, std::span<const double> x, double segment_seconds, std::size_t segment) {
  if (t.size() != x.size()) throw ArgumentError("accel", " must be as long as t");
  WelchAccumulator acc(1, segment_seconds, segment);
  for (std::size_t i = 0; i < t.size(); ++i) acc.add(t[i], std::span(&x[i], 1));
  return acc.spectrum();
}

}  // namespace posicast
