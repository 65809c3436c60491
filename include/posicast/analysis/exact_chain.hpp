#pragma once
// The real-time core's shapers and blocks applied exactly to piecewise-linear commands: no
// sampling, every jump and kink where the continuous-time operation puts it. This is what
// predict, the sweeps and the crane use, and what the sampled streams are checked against.
// Contract: the output is a PiecewiseLinear (eqs. 5-6 hold); O(knots x impulses) for shaping,
// O(knots x breakpoints) per block. Throws Error when a result overflows double precision.
#include <vector>

#include "posicast/analysis/piecewise_linear.hpp"
#include "posicast/analysis/static_map.hpp"
#include "posicast/rt/actuator.hpp"
#include "posicast/rt/shaper.hpp"

namespace posicast {

// sum_i a_i * x(t - t_i), eq. (1) applied to a command. O(impulses^2 x knots) time and
// O(impulses x knots) memory: throws LimitError naming shaper past limits::shaped_knots knots or
// limits::shape_evaluations (impulses^2 x knots), before allocating.
PiecewiseLinear shape(const PiecewiseLinear& command, const Shaper& shaper);

// The static blocks as maps (eq. 25 for the inverse dead-zone).
StaticMap static_map(const DeadZone& block);
StaticMap static_map(const InverseDeadZone& block);
StaticMap static_map(const Saturation& block);
StaticMap static_map(const AsymmetricDeadZone& block);

// The exact output of a block or chain for the command x. Rate limiting adds the ramps the
// limiter creates and finds where it catches up with the input.
PiecewiseLinear exact_output(const RateLimiter& block, const PiecewiseLinear& x);
// The play operator of rt/actuator.hpp from y = 0: on each straight piece of x the output holds
// until x reaches the side of the gap it moves towards (a knot where contact starts), then follows
// x -/+ b to the piece's end (a knot where it ends, when x turns back); a jump of x moves y at once.
PiecewiseLinear exact_output(const Backlash& block, const PiecewiseLinear& x);
PiecewiseLinear exact_output(const Block& block, const PiecewiseLinear& x);
PiecewiseLinear exact_output(const Chain& chain, const PiecewiseLinear& x);
// The output of every block in turn (stages[i] is the output of chain.blocks()[i]).
std::vector<PiecewiseLinear> stages(const Chain& chain, const PiecewiseLinear& x);

}  // namespace posicast
