"""Example 1: how robust is each shaper to an error in the frequency? V against w/w_design.

Designs every family for a 0.5 Hz crane sway (zeta 0.02), plots its residual vibration against
the frequency ratio with posicast.sensitivity, and prints each family's band where V <= 5 %.
Usage: /usr/bin/python3 01_sensitivity_plot.py [OUT_DIR]
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import posicast

out_dir = sys.argv[1] if len(sys.argv) > 1 else "."
families = {"zv": {}, "zvd": {}, "ei": {}, "2hump_ei": {}, "si": {"band": (0.7, 1.3)}}
fig, ax = plt.subplots(figsize=(7, 4))
for family, params in families.items():
    s = posicast.sensitivity(freq=0.5, zeta=0.02, shaper=family, points=301, **params)
    ax.plot(s.ratio, s.vibration, label=f"{family} ({s.duration:.2f} s)")
    lo, hi = s.insensitivity.low, s.insensitivity.high
    print(f"{family:9s} duration {s.duration:.3f} s, V <= 5 % for w/w_design in [{lo:.3f}, {hi:.3f}]")
ax.axhline(0.05, color="k", lw=0.5, ls="--")
ax.set(xlabel="w / w_design", ylabel="residual vibration V", ylim=(0, 0.6))
ax.legend()
path = os.path.join(out_dir, "sensitivity.png")
fig.savefig(path, dpi=100)
print("wrote", path)
