// SI shapers (rt/shaper_families.hpp).
// PLACEHOLDER being replaced by the solver: refuses every design until then.
#include "posicast/rt/shaper_families.hpp"

namespace posicast {

Expected<Shaper> design_si(const Mode&, double, double, double) { return Status::no_solution; }

}  // namespace posicast
