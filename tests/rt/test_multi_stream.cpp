// ShaperStreamMulti, ChainStreamMulti, PlantStreamMulti: every channel gives the single-channel
// stream's bits for its own samples, for every tap layout and chain plan; nothing allocates per
// sample; 0 channels is refused.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "counting_new.hpp"  // this binary's allocations, counted
#include "posicast/rt.hpp"

namespace posicast {
namespace {

std::vector<double> interleaved(std::size_t samples, std::size_t channels, std::uint64_t seed, bool with_nan = false) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> level(-1.5, 1.5);
  std::uniform_int_distribution<int> hold(1, 40);
  std::vector<double> v(samples * channels);
  for (std::size_t c = 0; c < channels; ++c) {
    double x = 0.0;
    int left = 0;
    for (std::size_t k = 0; k < samples; ++k) {
      if (left-- <= 0) {
        x = level(rng);
        left = hold(rng);
      }
      v[k * channels + c] = with_nan && k % 97 == 13 ? std::numeric_limits<double>::quiet_NaN() : x;
    }
  }
  return v;
}

// Channel c's samples through `one` (a fresh single-channel stream per channel) equal the multi output bit for bit.
template <class Single>
void expect_channels_match(const std::vector<double>& in, const std::vector<double>& out, std::size_t channels,
                           Single make_one) {
  const std::size_t samples = in.size() / channels;
  for (std::size_t c = 0; c < channels; ++c) {
    auto one = make_one();
    for (std::size_t k = 0; k < samples; ++k) {
      const double want = one.step(in[k * channels + c]);
      const double got = out[k * channels + c];
      ASSERT_EQ(std::bit_cast<std::uint64_t>(want), std::bit_cast<std::uint64_t>(got))
          << "channel " << c << " sample " << k << ": " << want << " vs " << got;
    }
  }
}

std::vector<Shaper> shapers() {
  const Mode m = Mode::from_hz(3.1, 0.04);
  ShaperDesign three;
  three.order = 3;
  return {Shaper(), zv_shaper(m), make_shaper(ShaperType::zvd, m), make_shaper(ShaperType::zvd, m, three),
          make_shaper(ShaperType::three_hump_ei, m), convolve(zv_shaper(m), zv_shaper(Mode::from_hz(7.3, 0.01))),
          Shaper::make({{0.0, 0.3}, {0.05, 0.7}}).value()};
}

TEST(ShaperStreamMulti, EveryChannelIsTheSingleStreamBitForBit) {
  for (const GridPlacement placement : {GridPlacement::split, GridPlacement::nearest})
    for (const Shaper& s : shapers())
      for (const std::size_t channels : {std::size_t{1}, std::size_t{3}, std::size_t{64}}) {
        const double dt = 1e-3 * (1.0 + 0.37 * static_cast<double>(channels % 5));
        ShaperStreamMulti multi = ShaperStreamMulti::make(s, dt, channels, placement).value();
        const std::vector<double> in = interleaved(700, channels, channels + 7);
        std::vector<double> out(in.size());
        multi.process(in.data(), out.data(), 300);  // process and step continue the same stream
        for (std::size_t k = 300; k < 700; ++k) multi.step(&in[k * channels], &out[k * channels]);
        expect_channels_match(in, out, channels, [&] { return ShaperStream(s, dt, placement); });
        multi.reset();  // and in place, after a reset
        std::vector<double> again = in;
        multi.process(again.data(), again.data(), 700);
        EXPECT_EQ(again, out);
      }
}

std::vector<Chain> chains() {
  return {drive_chain({}),
          drive_chain({.inverse = 0.1, .deadzone = 0.12, .rate_limit = 3.0}),
          drive_chain({.inverse = 0.2, .deadzone = 0.1, .rate_limit = 5.0, .saturation = 0.8}),
          drive_chain({.deadzone = 0.1, .rate_limit = 4.0, .deadzone_negative = 0.3}),
          drive_chain({.inverse = 0.05, .deadzone = 0.1, .backlash = 0.02}),
          drive_chain({.deadzone = 0.2}),
          Chain({RateLimiter::make(2.0).value(), DeadZone::make(0.1).value(), RateLimiter::make(7.0).value(),
                 InverseDeadZone::make(0.05).value()})};
}

TEST(ChainStreamMulti, EveryChannelIsTheSingleChainBitForBitNaNsIncluded) {
  for (const Chain& chain : chains())
    for (const std::size_t channels : {std::size_t{1}, std::size_t{5}, std::size_t{64}}) {
      ChainStreamMulti multi = ChainStreamMulti::make(chain, 1e-2, channels).value();
      const std::vector<double> in = interleaved(600, channels, 3 * channels + 1, true);
      std::vector<double> out(in.size());
      multi.process(in.data(), out.data(), 600);
      expect_channels_match(in, out, channels, [&] { return ChainStream(chain, 1e-2); });
      multi.reset();
      std::vector<double> again = in;
      multi.process(again.data(), again.data(), 600);
      for (std::size_t i = 0; i < out.size(); ++i)
        ASSERT_EQ(std::bit_cast<std::uint64_t>(again[i]), std::bit_cast<std::uint64_t>(out[i]));
    }
}

TEST(PlantStreamMulti, EveryChannelIsThePlantStreamBitForBit) {
  const Mode m = Mode::from_hz(0.7, 0.03);
  for (const SecondOrderPlant& g : {SecondOrderPlant::crane_payload(m), SecondOrderPlant::oscillator(m)})
    for (const std::size_t channels : {std::size_t{1}, std::size_t{64}}) {
      PlantStreamMulti multi = PlantStreamMulti::make(g, 2e-3, channels).value();
      const std::vector<double> in = interleaved(2000, channels, 11);
      std::vector<double> out(in.size());
      multi.process(in.data(), out.data(), 2000);
      expect_channels_match(in, out, channels, [&] { return PlantStream(g, 2e-3); });
    }
}

TEST(MultiStreams, RefuseZeroChannelsAndWhatTheSingleStreamsRefuse) {
  EXPECT_EQ(ShaperStreamMulti::make(Shaper(), 1e-3, 0).status(), Status::bad_channels);
  EXPECT_EQ(ChainStreamMulti::make(drive_chain({}), 1e-3, 0).status(), Status::bad_channels);
  EXPECT_EQ(PlantStreamMulti::make(SecondOrderPlant::oscillator(Mode(1.0)), 1e-3, 0).status(), Status::bad_channels);
  EXPECT_EQ(ShaperStreamMulti::make(Shaper(), -1.0, 4).status(), Status::bad_dt);
  EXPECT_EQ(ChainStreamMulti::make(drive_chain({}), 0.0, 4).status(), Status::bad_dt);
  EXPECT_EQ(PlantStreamMulti::make(SecondOrderPlant::oscillator(Mode(1.0)), std::nan(""), 4).status(), Status::bad_dt);
  // the history of all the channels counts against the bound: 2^20 rows of 64 channels is 512 MiB
  const Shaper far = Shaper::make({{0.0, 0.5}, {1.0, 0.5}}).value();
  EXPECT_TRUE(ShaperStreamMulti::make(far, 1.0 / (1 << 19), 1).ok());
  EXPECT_EQ(ShaperStreamMulti::make(far, 1.0 / (1 << 19), 64).status(), Status::history_too_long);
}

TEST(MultiStreams, StepAndProcessDoNotAllocate) {
  const std::size_t channels = 64;
  ShaperStreamMulti s = ShaperStreamMulti::make(shapers()[4], 1e-3, channels).value();
  ChainStreamMulti c = ChainStreamMulti::make(chains()[4], 1e-3, channels).value();
  PlantStreamMulti p = PlantStreamMulti::make(SecondOrderPlant::crane_payload(Mode(2.0, 0.1)), 1e-3, channels).value();
  std::vector<double> buf = interleaved(500, channels, 5);
  const long before = test::allocations();
  s.process(buf.data(), buf.data(), 250);
  c.process(buf.data(), buf.data(), 250);
  p.process(buf.data(), buf.data(), 250);
  for (std::size_t k = 250; k < 500; ++k) {
    double* x = &buf[k * channels];
    s.step(x, x);
    c.step(x, x);
    p.step(x, x);
  }
  s.reset(), c.reset(), p.reset();
  EXPECT_EQ(test::allocations(), before);
}

}  // namespace
}  // namespace posicast
