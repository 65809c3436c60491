#!/usr/bin/env bash
# Until the virtual-crane main job lands, the demo is a real prediction: a ZV-shaped velocity step
# through the crane drive (dead-zone 25% of H, rate limit K = 8), by R-value, closed form and
# simulation, and the same move with an inverse dead-zone that over-estimates d by 20%.
set -euo pipefail
exe=${1:-build/posicast}
echo "== ZV-shaped step through a dead-zone of 25% of H (eq. 12)"
"$exe" predict --freq 0.25 --zeta 0 --step 1 --deadzone 0.25
echo
echo "== the same through the crane drive's rate limit, K = 8 (eqs. 16, 18, 20)"
"$exe" predict --freq 0.25 --zeta 0 --step 1 --deadzone 0.25 --K 8
echo
echo "== mitigated by an inverse dead-zone with d_m 20% too large (eq. 26)"
"$exe" predict --freq 0.25 --zeta 0.01 --step 1 --deadzone 0.25 --inverse 0.3
