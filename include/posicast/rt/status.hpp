#pragma once
// How the real-time core reports a bad parameter: a Status code (with a message function) from
// the non-throwing factories, or a posicast::Error from the throwing constructors built on them.
//
// Contract: everything here is allocation-free and noexcept except the Error path, which exists
// only where exceptions are enabled (__cpp_exceptions). A translation unit built with
// -fno-exceptions sees the factories and Expected<T> only, so firmware cannot call a throwing
// constructor by accident. Thread safety: stateless.
#include <cmath>
#include <optional>
#include <type_traits>
#include <utility>

#if defined(__cpp_exceptions)
#include <stdexcept>
#include <string>
#include "posicast/rt/detail/compat.hpp"
#endif

// The per-sample step() of a stream is inlined into the caller's loop whatever the compiler's
// size heuristics say: a call there would spill the caller's state (a plant's, a limiter's) out
// of registers every sample, and a loop through shaper, chain and plant would run about twice as
// long (docs/performance.md, "What makes the per-sample chain fast").
#if defined(__GNUC__)
#define POSICAST_SAMPLE_INLINE [[gnu::always_inline]] inline
#else
#define POSICAST_SAMPLE_INLINE inline
#endif

namespace posicast {

// Why a factory refused its arguments. Each code names the parameter; message() says what was
// expected.
enum class Status : unsigned char {
  ok = 0,
  bad_wn,                 // natural frequency outside [1e-9, 1e9] rad/s or not finite
  bad_frequency,          // frequency in Hz not finite or <= 0
  bad_zeta,               // damping ratio outside [0, 1)
  zeta_too_close_to_one,  // a ZV shaper's second impulse vanishes in double precision
  no_impulse,             // a shaper needs at least one impulse
  bad_impulse,            // an impulse with non-finite a, or t not finite and >= 0, or sum |a| past DBL_MAX
  bad_dt,                 // sample step not finite or <= 0
  history_too_long,       // dt so small that a shaper's history would exceed 256 MiB
  bad_deadzone_width,     // dead-zone width d not in [0, 1e150]
  bad_inverse_width,      // inverse dead-zone width d_m not in [0, 1e150]
  bad_saturation_limit,   // saturation limit not finite or <= 0
  bad_rate_limit,         // rate limit not finite or <= 0
  bad_deadzone_positive,  // asymmetric dead-zone: the positive side's width d_pos not in [0, 1e150]
  bad_deadzone_negative,  // asymmetric dead-zone: the negative side's width d_neg not in [0, 1e150]
  bad_backlash_width,     // backlash half-width b not in [0, 1e150]
  bad_K,                  // K = T/t_r (eq. 19) not finite or <= 0
  bad_height,             // a step height H that is 0 or not finite where K needs one
  bad_plant_numerator,    // plant numerator b1 or b0 not finite, or both zero
  bad_period,             // a period T (eq. 19) not finite or <= 0
  bad_order,              // ZV-D^n order n outside [0, 32]
  bad_vtol,               // tolerable vibration Vtol outside (0, 1)
  bad_band,  // an si band LO:HI of frequency ratios without 0 < LO < HI, HI/LO > 20, or an edge's frequency not valid
  zeta_out_of_range,      // zeta outside the range a solved family (ei, 2hump_ei, 3hump_ei, um_zv, si) covers
  no_solution,            // the family has no shaper for these parameters (a band too wide for si, ...)
  no_mode,                // a multi-mode design without any mode
  not_designable,         // custom shapers are given, not designed
  no_value,               // an Expected made from Status::ok, which holds nothing
  bad_channels,           // a multi-channel stream of 0 channels
  tap_count_mismatch,     // FixedShaperStream<N>: the shaper's realization on this grid has other than N delayed taps
  not_a_limiter_chain,    // LimiterChainStream: the chain is not odd static blocks around exactly one rate limiter
  channel_mismatch,       // PipelineMulti: streams of different channel counts combined
  K_with_rate_limit,      // a DriveRequest with both K and a rate limit (K gives the rate limit: eq. 19)
  too_many_impulses,      // a shaper of more than Shaper::max_impulses (65536) impulses, e.g. a product of 17 ZVs
  ramp_needs_rate_limit,  // GridPlacement::ramp with a drive that is not a rate limiter alone
};

// A sentence for the code, e.g. "dt must be a finite number > 0". Static storage; never null.
const char* message(Status status) noexcept;

// The predicates behind every check of posicast (the analysis and the CLI phrase their own
// messages from these, so a range is written once).
namespace valid {
constexpr bool finite(double x) noexcept { return x - x == 0.0; }  // false for inf and NaN
constexpr bool positive(double x) noexcept { return finite(x) && x > 0.0; }
constexpr bool non_negative(double x) noexcept { return finite(x) && x >= 0.0; }
constexpr bool damping_ratio(double zeta) noexcept { return finite(zeta) && zeta >= 0.0 && zeta < 1.0; }
// [1e-9, 1e9] rad/s keeps wn^4 a normal double (the plant's particular solution divides by it).
// A dead-zone, inverse dead-zone or backlash width: <= 1e150, far below half an ulp of DBL_MAX (~1e292),
// so no finite command plus or minus it overflows, and the fused and the block-by-block chain
// agree on every finite input (fuzz finding K2: 1e300 on 1.7e308 gave inf on one path only).
constexpr double max_width = 1e150;
constexpr bool width(double d) noexcept { return non_negative(d) && d <= max_width; }
// The two ranges as people read them (analysis/check.hpp and the drive's table phrase with them).
inline constexpr const char* positive_expected = "a finite number > 0";
inline constexpr const char* width_expected = "a number in [0, 1e150]";
constexpr bool natural_frequency(double wn) noexcept { return finite(wn) && wn >= 1e-9 && wn <= 1e9; }
}  // namespace valid

#if defined(__cpp_exceptions)
// The one exception type of posicast (constructors and analysis calls; never a per-sample call).
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An Error about one argument of a library call, named as the library spells it ("speed",
// "deadzone_range"): what() is that name followed by rest() (" 0.05 is inside the dead-zone ...",
// ": must be ..."), so a front end puts its own spelling in front of rest() (the CLI its option
// "--speed"; Python's keywords are the library's names, so its message is what()).
class ArgumentError : public Error {
 public:
  ArgumentError(std::string argument, const std::string& rest)
      : Error(argument + rest), argument_(std::move(argument)) {}
  const std::string& argument() const noexcept { return argument_; }
  const char* rest() const noexcept { return what() + argument_.size(); }

 private:
  std::string argument_;
};

// Throws Error("<message(status)>, got <value>") (without the value when it is NaN).
[[noreturn]] inline void throw_status(Status status, double got) {
  std::string what = message(status);
  if (!std::isnan(got)) {
    char buf[32];
    what.append(", got ").append(buf, detail::shortest_double(buf, buf + sizeof buf, got));
  }
  throw Error(what);
}
#endif

// A T or the Status that prevented it, with the offending value for the message (NaN if none).
// The non-throwing factories return it; .value() turns it into T or throws Error.
template <class T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) noexcept(std::is_nothrow_move_constructible_v<T>) : value_(std::move(value)) {}
  // Precondition: status != Status::ok (an Expected made so holds Status::no_value).
  Expected(Status status, double got = std::nan("")) noexcept
      : status_(status == Status::ok ? Status::no_value : status), got_(got) {}

  bool ok() const noexcept { return value_.has_value(); }
  explicit operator bool() const noexcept { return ok(); }
  Status status() const noexcept { return status_; }
  double got() const noexcept { return got_; }  // the rejected value, NaN if none applies
  // Preconditions: ok().
  T& operator*() & noexcept { return *value_; }
  const T& operator*() const& noexcept { return *value_; }
  T&& operator*() && noexcept { return std::move(*value_); }
  T* operator->() noexcept { return &*value_; }
  const T* operator->() const noexcept { return &*value_; }
#if defined(__cpp_exceptions)
  T value() && {
    if (!ok()) throw_status(status_, got_);
    return std::move(*value_);
  }
  const T& value() const& {
    if (!ok()) throw_status(status_, got_);
    return *value_;
  }
#endif

 private:
  std::optional<T> value_;
  Status status_ = Status::ok;
  double got_ = 0.0;
};

}  // namespace posicast
