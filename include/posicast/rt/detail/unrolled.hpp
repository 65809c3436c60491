#pragma once
// The one compile-time dispatch of the streams on a count known only at run time (the taps of a
// shaper, the form of its sums): with_unrolled<Max>(n, f) calls f(std::integral_constant<
// std::size_t, n>{}) when n <= Max, so that f's loops over n unroll (f sees n as a constant),
// else f(n), f's general loop. One jump on n (GCC and Clang make the chain of comparisons a jump
// table), f inlined in each case. Contract: f callable with every Count<I> (I <= Max) and with
// std::size_t, the same return type each time (default-constructible if not void); noexcept as
// far as f is, allocation-free. Private to posicast (namespace detail): not an interface.
#include <cstddef>
#include <type_traits>
#include <utility>

#include "posicast/rt/status.hpp"  // POSICAST_SAMPLE_INLINE

namespace posicast::detail {

// After a lambda's parameter list: inlined into every case whatever the size heuristics say (a
// lambda called from a function's target clones is otherwise compiled once, for no clone's target).
#if defined(__GNUC__)
#define POSICAST_INLINE_LAMBDA __attribute__((always_inline))
#else
#define POSICAST_INLINE_LAMBDA
#endif

template <std::size_t N>
using Count = std::integral_constant<std::size_t, N>;

// Whether f was handed a constant count (Count<N>) rather than the general std::size_t.
template <class N>
inline constexpr bool is_unrolled = !std::is_integral_v<N>;

template <class F, std::size_t... I>
POSICAST_SAMPLE_INLINE decltype(auto) with_unrolled(std::size_t n, F& f, std::index_sequence<I...>) {
  if constexpr (std::is_void_v<decltype(f(n))>) {
    if (!((n == I && (f(Count<I>{}), true)) || ...)) f(n);
  } else {
    decltype(f(n)) r{};
    if (!((n == I && (r = f(Count<I>{}), true)) || ...)) r = f(n);
    return r;
  }
}

template <std::size_t Max, class F>
POSICAST_SAMPLE_INLINE decltype(auto) with_unrolled(std::size_t n, F&& f) {
  return with_unrolled(n, f, std::make_index_sequence<Max + 1>{});
}

}  // namespace posicast::detail
