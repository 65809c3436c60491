"""Example 4: from a logged sway to a shaper, with arrays and result objects only.

A payload's free decay (0.42 Hz, zeta 0.03, with sensor noise) is fitted by posicast.identify;
a ZV shaper is designed for the fitted mode, and posicast.predict says what a 1 m/s velocity step
through a drive with a 0.05 m/s dead-zone leaves, for the true mode, with and without an inverse
dead-zone. Nothing goes through a file: the arrays go to the C++ library as they are.
Usage: /usr/bin/python3 04_identify_then_shape.py [OUT_DIR]
"""
import math

import numpy as np

import posicast

f_true, zeta_true = 0.42, 0.03
t = np.arange(4000) * 0.01
wn = 2 * math.pi * f_true
y = np.exp(-zeta_true * wn * t) * np.cos(wn * math.sqrt(1 - zeta_true**2) * t + 0.4)
y += np.random.default_rng(7).normal(0.0, 0.01, t.size)

fit = posicast.identify(t, y)
print(f"identified {fit.freq:.4f} +- {fit.freq_sigma:.1g} Hz, zeta {fit.zeta:.4f} +- {fit.zeta_sigma:.1g}"
      f" ({fit.samples} samples)")
zv = posicast.shaper("zv", freq=fit.freq, zeta=fit.zeta)
for inverse in (None, 0.05):
    p = posicast.predict(freq=f_true, zeta=zeta_true, step=1.0, shaper=zv, deadzone=0.05, inverse=inverse)
    label = "with an inverse" if inverse else "no inverse    "
    print(f"{label}: residual |R|/H {p.r_over_H:.4f} (unshaped: 1), simulated {p.simulated:.4f}")
