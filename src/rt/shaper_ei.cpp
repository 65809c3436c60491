// The EI family and UM-ZV, solved from their defining constraints (rt/shaper_families.hpp).
// PLACEHOLDER being replaced by the solver: refuses every design until then.
#include "posicast/rt/shaper_families.hpp"

namespace posicast {

Expected<Shaper> design_ei(const Mode&, double) { return Status::no_solution; }
Expected<Shaper> design_two_hump_ei(const Mode&, double) { return Status::no_solution; }
Expected<Shaper> design_three_hump_ei(const Mode&, double) { return Status::no_solution; }
Expected<Shaper> design_um_zv(const Mode&) { return Status::no_solution; }

}  // namespace posicast
