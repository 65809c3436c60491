// ShaperStreamMulti, ChainStreamMulti, PlantStreamMulti: every channel gives the single-channel
// stream's bits for its own samples, for every tap layout and chain plan; nothing allocates per
// sample; 0 channels is refused.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <set>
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
  return {Shaper(),
          zv_shaper(m),
          designed_shaper(ShaperType::zvd, m),
          designed_shaper(ShaperType::zvd, m, three),
          designed_shaper(ShaperType::three_hump_ei, m),
          convolve(zv_shaper(m), zv_shaper(Mode::from_hz(7.3, 0.01))),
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

// Channel c's samples through single(c) equal the multi output bit for bit (a per-channel single stream).
template <class Single>
void expect_each_channel_matches(const std::vector<double>& in, const std::vector<double>& out, std::size_t channels,
                                 Single single) {
  const std::size_t samples = in.size() / channels;
  for (std::size_t c = 0; c < channels; ++c) {
    auto one = single(c);
    for (std::size_t k = 0; k < samples; ++k) {
      const double want = one.step(in[k * channels + c]);
      ASSERT_EQ(std::bit_cast<std::uint64_t>(want), std::bit_cast<std::uint64_t>(out[k * channels + c]))
          << "channel " << c << " sample " << k;
    }
  }
}

TEST(ShaperStreamMulti, OneShaperPerChannelIsEachShapersStreamBitForBit) {
  // every family and tap layout side by side (1 to 17 taps, lead or not), then 64 axes of ZVs at
  // 64 different frequencies (the same layout, other delays and gains)
  std::vector<Shaper> mixed = shapers();
  std::vector<Shaper> zvs;
  for (int c = 0; c < 64; ++c) zvs.push_back(zv_shaper(Mode::from_hz(0.5 + 0.1 * c, 0.01 * (c % 7))));
  for (const std::vector<Shaper>* set : {&mixed, &zvs})
    for (const GridPlacement placement : {GridPlacement::split, GridPlacement::nearest}) {
      const std::size_t ch = set->size();
      ShaperStreamMulti multi = ShaperStreamMulti::make(*set, 1e-3, placement).value();
      ASSERT_EQ(multi.channels(), ch);
      const std::vector<double> in = interleaved(900, ch, ch + 3);
      std::vector<double> out(in.size());
      multi.process(in.data(), out.data(), 400);
      for (std::size_t k = 400; k < 900; ++k) multi.step(&in[k * ch], &out[k * ch]);
      expect_each_channel_matches(in, out, ch, [&](std::size_t c) { return ShaperStream((*set)[c], 1e-3, placement); });
      std::size_t longest = 0;
      for (std::size_t c = 0; c < ch; ++c) {
        EXPECT_EQ(multi.taps(c).sum_delay, ShaperStream((*set)[c], 1e-3, placement).taps().sum_delay);
        longest = std::max(longest, ShaperStream((*set)[c], 1e-3, placement).delay_samples());
      }
      EXPECT_EQ(multi.delay_samples(), longest);
      multi.reset();
      std::vector<double> again = in;
      multi.process(again.data(), again.data(), 900);  // in place, after a reset
      EXPECT_EQ(again, out);
    }
  // the same shaper on every channel takes the shared path, with the same bits
  const std::vector<Shaper> same(5, shapers()[3]);
  ShaperStreamMulti a = ShaperStreamMulti::make(same, 1e-3).value(),
                    b = ShaperStreamMulti::make(same[0], 1e-3, 5).value();
  const std::vector<double> in = interleaved(300, 5, 2);
  std::vector<double> ya(in.size()), yb(in.size());
  a.process(in.data(), ya.data(), 300);
  b.process(in.data(), yb.data(), 300);
  EXPECT_EQ(ya, yb);
}

TEST(ChainStreamMulti, OneChainPerChannelIsEachChainBitForBitNaNsIncluded) {
  // the same stages with other parameters (vectorized, per-channel parameters), and chains of
  // different stages (one stream per channel)
  std::vector<Chain> same_stages;
  for (int c = 0; c < 16; ++c)
    same_stages.push_back(drive_chain({.inverse = 0.01 * c, .deadzone = 0.02 * (c % 5) + 0.01, .rate_limit = 1.0 + c}));
  std::vector<Chain> asym;
  for (int c = 0; c < 9; ++c)
    asym.push_back(
        drive_chain({.deadzone = 0.05 + 0.01 * c, .deadzone_negative = 0.1 + 0.02 * c, .backlash = 0.01 * (c + 1)}));
  std::vector<Chain> different = chains();
  for (const auto& [set, vectorized] :
       {std::pair{&same_stages, true}, std::pair{&asym, true}, std::pair{&different, false}}) {
    const std::size_t ch = set->size();
    ChainStreamMulti multi = ChainStreamMulti::make(*set, 1e-2).value();
    EXPECT_EQ(multi.vectorized(), vectorized);
    const std::vector<double> in = interleaved(500, ch, 5 * ch, true);
    std::vector<double> out(in.size());
    multi.process(in.data(), out.data(), 200);
    for (std::size_t k = 200; k < 500; ++k) multi.step(&in[k * ch], &out[k * ch]);
    expect_each_channel_matches(in, out, ch, [&](std::size_t c) { return ChainStream((*set)[c], 1e-2); });
    multi.reset();
    std::vector<double> again = in;
    multi.process(again.data(), again.data(), 500);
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
  EXPECT_EQ(ShaperStreamMulti::make(std::span<const Shaper>(), 1e-3).status(), Status::bad_channels);
  EXPECT_EQ(ChainStreamMulti::make(std::span<const Chain>(), 1e-3).status(), Status::bad_channels);
  const std::vector<Shaper> two{Shaper(), zv_shaper(Mode(2.0))};
  const std::vector<Chain> two_chains{drive_chain({}), drive_chain({.deadzone = 0.1})};
  EXPECT_EQ(ShaperStreamMulti::make(two, 0.0).status(), Status::bad_dt);
  EXPECT_EQ(ChainStreamMulti::make(two_chains, -1.0).status(), Status::bad_dt);
  EXPECT_EQ(ShaperStreamMulti::make(Shaper(), -1.0, 4).status(), Status::bad_dt);
  EXPECT_EQ(ChainStreamMulti::make(drive_chain({}), 0.0, 4).status(), Status::bad_dt);
  EXPECT_EQ(PlantStreamMulti::make(SecondOrderPlant::oscillator(Mode(1.0)), std::nan(""), 4).status(), Status::bad_dt);
  // the history of all the channels counts against the bound: 2^20 rows of 64 channels is 512 MiB
  const Shaper far = Shaper::make({{0.0, 0.5}, {1.0, 0.5}}).value();
  EXPECT_TRUE(ShaperStreamMulti::make(far, 1.0 / (1 << 19), 1).ok());
  EXPECT_EQ(ShaperStreamMulti::make(far, 1.0 / (1 << 19), 64).status(), Status::history_too_long);
  // per channel: every channel's history at the longest delay
  std::vector<Shaper> one_far(64, Shaper());
  EXPECT_TRUE(ShaperStreamMulti::make(one_far, 1.0 / (1 << 19)).ok());
  one_far[17] = far;
  EXPECT_EQ(ShaperStreamMulti::make(one_far, 1.0 / (1 << 19)).status(), Status::history_too_long);
  EXPECT_EQ(ShaperStreamMulti::make(one_far, 1.0 / (1 << 19)).got(), 1.0 / (1 << 19));  // dt, as ShaperStream says it
  EXPECT_EQ(ShaperStreamMulti::make(far, 1.0 / (1 << 19), 64).got(), 1.0 / (1 << 19));
}

TEST(MultiStreams, StepAndProcessDoNotAllocate) {
  const std::size_t channels = 64;
  ShaperStreamMulti s = ShaperStreamMulti::make(shapers()[4], 1e-3, channels).value();
  ChainStreamMulti c = ChainStreamMulti::make(chains()[4], 1e-3, channels).value();
  PlantStreamMulti p = PlantStreamMulti::make(SecondOrderPlant::crane_payload(Mode(2.0, 0.1)), 1e-3, channels).value();
  std::vector<Shaper> own_shapers;
  std::vector<Chain> own_chains, different;
  for (std::size_t i = 0; i < channels; ++i) {
    own_shapers.push_back(designed_shaper(ShaperType::zvd, Mode(2.0 + 0.1 * static_cast<double>(i), 0.02)));
    own_chains.push_back(drive_chain({.inverse = 0.001 * static_cast<double>(i), .deadzone = 0.1, .rate_limit = 2.0}));
    different.push_back(chains()[i % chains().size()]);
  }
  ShaperStreamMulti s2 = ShaperStreamMulti::make(own_shapers, 1e-3).value();
  ChainStreamMulti c2 = ChainStreamMulti::make(own_chains, 1e-3).value(),
                   c3 = ChainStreamMulti::make(different, 1e-3).value();
  std::vector<double> buf = interleaved(500, channels, 5);
  const long before = test::allocations();
  s.process(buf.data(), buf.data(), 250);
  c.process(buf.data(), buf.data(), 250);
  p.process(buf.data(), buf.data(), 250);
  s2.process(buf.data(), buf.data(), 250);
  c2.process(buf.data(), buf.data(), 250);
  c3.process(buf.data(), buf.data(), 250);
  for (std::size_t k = 250; k < 500; ++k) {
    double* x = &buf[k * channels];
    s.step(x, x);
    c.step(x, x);
    p.step(x, x);
    s2.step(x, x), c2.step(x, x), c3.step(x, x);
  }
  s.reset(), c.reset(), p.reset(), s2.reset(), c2.reset(), c3.reset();
  EXPECT_EQ(test::allocations(), before);
}

}  // namespace
}  // namespace posicast

namespace posicast {
namespace {

// PipelineMulti: every channel the three streams in sequence, bit for bit, fused or not.
TEST(PipelineMulti, IsTheThreeStreamsInSequenceBitForBitFusedOrNot) {
  const Mode m = Mode::from_hz(2.3, 0.04);
  const SecondOrderPlant g = SecondOrderPlant::crane_payload(m);
  const std::vector<Chain> drives = chains();
  int fused = 0, staged = 0;
  std::vector<Shaper> all = shapers();  // and one of 3 delayed taps at dt = 2 ms: 1 and 2 (split), 5
  all.push_back(Shaper::make({{0.0, 0.2}, {0.0031, 0.5}, {0.01, 0.3}}).value());
  std::set<std::size_t> fused_taps;
  for (const Shaper& s : all)
    for (std::size_t i = 0; i < drives.size(); ++i)
      for (const bool with_plant : {true, false})
        for (const std::size_t ch : {std::size_t{3}, std::size_t{64}}) {
          SCOPED_TRACE(::testing::Message() << "shaper of " << s.impulses().size() << " impulses, drive " << i
                                            << (with_plant ? ", plant" : "") << ", " << ch << " channels");
          const double dt = 2e-3;
          std::optional<PlantStreamMulti> plant;
          if (with_plant) plant.emplace(PlantStreamMulti::make(g, dt, ch).value());
          PipelineMulti p = PipelineMulti::make(ShaperStreamMulti::make(s, dt, ch).value(),
                                                ChainStreamMulti::make(drives[i], dt, ch).value(), plant)
                                .value();
          (p.fused() ? fused : staged) += 1;
          if (p.fused()) fused_taps.insert(ShaperStream(s, dt).taps().sum_delay.size());
          ShaperStreamMulti s3 = ShaperStreamMulti::make(s, dt, ch).value();
          ChainStreamMulti c3 = ChainStreamMulti::make(drives[i], dt, ch).value();
          PlantStreamMulti p3 = PlantStreamMulti::make(g, dt, ch).value();
          const std::vector<double> in = interleaved(400, ch, 17 * ch + i, true);
          std::vector<double> want(in.size()), got(in.size());
          s3.process(in.data(), want.data(), 400);
          c3.process(want.data(), want.data(), 400);
          if (with_plant) p3.process(want.data(), want.data(), 400);
          p.process(in.data(), got.data(), 150);
          for (std::size_t k = 150; k < 400; ++k) p.step(&in[k * ch], &got[k * ch]);
          for (std::size_t j = 0; j < got.size(); ++j)
            ASSERT_EQ(std::bit_cast<std::uint64_t>(got[j]), std::bit_cast<std::uint64_t>(want[j])) << "element " << j;
          p.reset();
          std::vector<double> again = in;
          p.process(again.data(), again.data(), 400);  // in place, after a reset
          for (std::size_t j = 0; j < got.size(); ++j)
            ASSERT_EQ(std::bit_cast<std::uint64_t>(again[j]), std::bit_cast<std::uint64_t>(want[j])) << "element " << j;
        }
  EXPECT_GT(fused, 0);   // both paths are exercised: a ZV or a ZVD with the paper's drive is fused,
  EXPECT_GT(staged, 0);  // an EI (more taps) or a backlash is not
  EXPECT_EQ(fused_taps, (std::set<std::size_t>{2, 3, 4}));  // every fused kernel
  // the paper's configuration is fused
  EXPECT_TRUE(PipelineMulti::make(ShaperStreamMulti::make(zv_shaper(m), 1e-3, 8).value(),
                                  ChainStreamMulti::make(chains()[1], 1e-3, 8).value(),
                                  PlantStreamMulti::make(g, 1e-3, 8).value())
                  .value()
                  .fused());
}

TEST(PipelineMulti, RefusesStreamsOfDifferentChannelCountsAndDoesNotAllocate) {
  const Mode m(2.0, 0.1);
  EXPECT_EQ(PipelineMulti::make(ShaperStreamMulti::make(zv_shaper(m), 1e-3, 4).value(),
                                ChainStreamMulti::make(chains()[1], 1e-3, 5).value())
                .status(),
            Status::channel_mismatch);
  EXPECT_EQ(PipelineMulti::make(ShaperStreamMulti::make(zv_shaper(m), 1e-3, 4).value(),
                                ChainStreamMulti::make(chains()[1], 1e-3, 4).value(),
                                PlantStreamMulti::make(SecondOrderPlant::crane_payload(m), 1e-3, 3).value())
                .status(),
            Status::channel_mismatch);
  // and streams made at another step
  EXPECT_EQ(PipelineMulti::make(ShaperStreamMulti::make(zv_shaper(m), 1e-3, 4).value(),
                                ChainStreamMulti::make(chains()[1], 2e-3, 4).value())
                .status(),
            Status::bad_dt);
  const Expected<PipelineMulti> other_plant = PipelineMulti::make(
      ShaperStreamMulti::make(zv_shaper(m), 1e-3, 4).value(), ChainStreamMulti::make(chains()[1], 1e-3, 4).value(),
      PlantStreamMulti::make(SecondOrderPlant::crane_payload(m), 1e-3 * (1 + 1e-15), 4).value());
  EXPECT_EQ(other_plant.status(), Status::bad_dt);
  EXPECT_EQ(other_plant.got(), 1e-3 * (1 + 1e-15));
  for (const Chain& drive : {chains()[1], chains()[4]}) {  // fused, staged
    PipelineMulti p = PipelineMulti::make(ShaperStreamMulti::make(zv_shaper(m), 1e-3, 64).value(),
                                          ChainStreamMulti::make(drive, 1e-3, 64).value(),
                                          PlantStreamMulti::make(SecondOrderPlant::crane_payload(m), 1e-3, 64).value())
                          .value();
    std::vector<double> buf = interleaved(300, 64, 9);
    const long before = test::allocations();
    p.process(buf.data(), buf.data(), 200);
    for (std::size_t k = 200; k < 300; ++k) p.step(&buf[k * 64], &buf[k * 64]);
    p.reset();
    EXPECT_EQ(test::allocations(), before);
  }
}

}  // namespace
}  // namespace posicast
