"""Example 6: a crane's sway identified while its trolley moves, from the trolley's logged velocity.

No free decay is needed: the sway answers the trolley's acceleration, theta'' + 2 zeta wn theta'
+ wn^2 theta = -v'/L, and posicast.identify(t, sway, u=velocity) fits that response (forced), so the
fitted gain is -1/L: the log also measures the rope. The log here is made by scipy (lsim of the
pendulum's transfer function, 2 mrad of sensor noise coloured as AR(1) 0.9, as a filtered sensor
gives); the fit's noise model says so, and its sigmas stay honest. Then a ZV shaper for the
fitted mode and what a 0.5 m/s move leaves through a drive with a 0.05 m/s dead-zone.
Usage: /usr/bin/python3 06_identify_moving_crane.py [OUT_DIR]
"""
import math

import numpy as np
from scipy import signal

import posicast

L, zeta, dt = 6.0, 0.02, 0.02
wn = math.sqrt(9.80665 / L)
rng = np.random.default_rng(3)
t = np.arange(6000) * dt
v = np.zeros_like(t)  # moves of random level every 2 to 6 s, reached at 0.4 m/s^2
level, until = 0.0, 0.0
for i in range(1, t.size):
    if t[i] >= until:
        level, until = rng.uniform(-0.5, 0.5), t[i] + rng.uniform(2.0, 6.0)
    v[i] = v[i - 1] + np.clip(level - v[i - 1], -0.4 * dt, 0.4 * dt)
pendulum = signal.lti([-1.0 / L, 0.0], [1.0, 2 * zeta * wn, wn * wn])  # theta / v
_, sway, _ = signal.lsim(pendulum, v, t, interp=True)
noise = signal.lfilter([1.0], [1.0, -0.9], rng.normal(0.0, 0.002 * math.sqrt(1 - 0.81), t.size))
sway = sway + noise

fit = posicast.identify(t, sway, u=v, input="velocity")
print(f"{fit.method}: {fit.freq:.5f} +- {fit.freq_sigma:.1g} Hz (true {wn / 2 / math.pi:.5f}), "
      f"zeta {fit.zeta:.4f} +- {fit.zeta_sigma:.1g} (true {zeta}), noise {fit.noise['model']}")
rope = -1.0 / fit.gain
print(f"rope {rope:.3f} m (true {L} m), off by {100 * abs(rope / L - 1):.2f} %, "
      f"from gain {fit.gain:.5f} +- {fit.gain_sigma:.1g}")
print("warnings:", fit.warnings or "none")
zv = posicast.shaper("zv", freq=fit.freq, zeta=fit.zeta)
p = posicast.predict(freq=wn / 2 / math.pi, zeta=zeta, step=0.5, shaper=zv, deadzone=0.05, inverse=0.05)
print(f"ZV for the fitted mode through the drive, with an inverse dead-zone: |R|/H {p.r_over_H:.4f}")
