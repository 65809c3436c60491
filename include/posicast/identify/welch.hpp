#pragma once
// Welch's power spectral density of one or more channels sampled together (an accelerometer's
// x, y, z), accumulated row by row so that a log of any length is read in bounded memory: only
// the last segment of each channel is held (O(channels x segment)), never the log.
// Method: segments of `segment` samples (a power of two), hop segment/2 (50 % overlap), each
// detrended by its mean and multiplied by the periodic Hann window w[n] = (1 - cos(2 pi n/N))/2,
// one-sided density |X_k|^2 / (fs sum w^2), doubled but at 0 and Nyquist, averaged over segments:
// the numbers of scipy.signal.welch(x, fs, window="hann", nperseg=N, noverlap=N/2,
// detrend="constant", scaling="density") for the same fs.
// The segment is chosen from the sampling rate of the first 256 rows: the power of two at least
// segment_seconds fs (a 3.2 kHz log and 1 s: 4096 samples, 0.78 Hz bins), unless given.
// fs = (rows - 1) / (t_last - t_first) at the end (timestamps with jitter average out).
// Contract: t strictly increasing, values finite (the reader checks both); one thread.
#include <cstddef>
#include <span>
#include <vector>

namespace posicast {

struct WelchSpectrum {
  std::vector<double> freq;              // Hz, k fs / segment, k = 0 .. segment/2
  std::vector<std::vector<double>> psd;  // per channel, unit^2/Hz
  double fs = 0.0;                       // Hz
  double resolution = 0.0;               // fs / segment, Hz
  double duration = 0.0;                 // s, t_last - t_first
  std::size_t segment = 0, segments = 0, samples = 0;
  double max_gap = 0.0;  // the longest step between rows, in mean steps (1 for uniform sampling)
};

class WelchAccumulator {
 public:
  // segment 0: chosen from segment_seconds (> 0) as above; else a power of two >= 16.
  // Throws ArgumentError("segment") otherwise.
  explicit WelchAccumulator(std::size_t channels, double segment_seconds = 1.0, std::size_t segment = 0);
  void add(double t, std::span<const double> values);  // one row (values.size() == channels)
  // The spectrum of the rows so far. Throws Error if fewer than 2 segments fit (the message gives
  // the rows, the duration and the segment needed).
  WelchSpectrum spectrum() const;
  std::size_t rows() const noexcept { return rows_; }

 private:
  std::size_t channels_;
  double segment_seconds_;
  std::size_t segment_ = 0;                // 0 until chosen
  std::vector<std::vector<double>> held_;  // per channel: the samples not yet past the last segment
  std::vector<std::vector<double>> sum_;   // per channel: sum over segments of |X_k|^2 (windowed)
  std::vector<double> window_;
  std::size_t segments_ = 0, rows_ = 0;
  double t_first_ = 0.0, t_last_ = 0.0, max_step_ = 0.0;
  void choose_segment();
  void run_segments();
};

// The whole-array form: one channel.
WelchSpectrum welch(std::span<const double> t, std::span<const double> x, double segment_seconds = 1.0,
                    std::size_t segment = 0);

}  // namespace posicast
