#!/usr/bin/env bash
# The main job: every theory figure of the paper (closed form and numeric R-value), both crane
# experiments on the virtual crane, the figures, and out/report.html.
# Usage: scripts/demo.sh [path/to/posicast] [outdir]
set -euo pipefail
exe=${1:-build/posicast}
out=${2:-out}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
start=$(date +%s%N)
step() {
  local ms=$(( ($(date +%s%N) - start) / 1000000 ))
  printf '[%3d.%01ds] %s\n' $((ms / 1000)) $((ms % 1000 / 100)) "$*"
}

step "theory sweeps: Figs. 4, 9a, 9b, 14, 15"
for fig in fig4 fig9a fig9b fig14 fig15; do
  "$exe" sweep "$fig" --out "$out/$fig.csv" | sed 's/^/         /'
done
step "beyond the paper: every shaper family's sensitivity, Fig. 4 per family, frequency error x dead-zone"
for fig in families_sensitivity families_deadzone error_map; do
  "$exe" sweep "$fig" --out "$out/$fig.csv" | sed 's/^/         /'
done
mkdir -p "$out/families"
for type in zv zvd zvdd mzv ei 2hump_ei 3hump_ei um_zv; do  # the families of the sweeps (wn = 1)
  "$exe" sensitivity --type "$type" --wn 1 --json > "$out/families/$type.json"
done
"$exe" sensitivity --type si --band 0.8:1.2 --wn 1 --json > "$out/families/si.json"
step "virtual crane, Fig. 10: one ZV-shaped move with d = 25% of H"
"$exe" crane --experiment trace --d-over-H 0.25 --out "$out/fig10.csv" | sed 's/^/         /'
step "virtual crane, Sec. 3.2 procedure (Fig. 11): 11 dead-zone widths"
"$exe" crane --experiment deadzone --seed 1 --out "$out/fig11.csv" --json > "$out/summary.json"
step "virtual crane, Sec. 4.2 procedure (Fig. 16): 10 widths x 8 estimate errors"
"$exe" crane --experiment mitigation --seed 2 --out "$out/fig16.csv" --json > "$out/mitigation.json"
step "figures"
/usr/bin/python3 "$here/figures.py" "$out" | sed 's/^/         /'
step "report"
/usr/bin/python3 "$here/report.py" "$out"
