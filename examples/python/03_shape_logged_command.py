"""Example 3: shape a logged joystick command and see what it does to the sway.

A trolley velocity command logged at 100 Hz (a made-up operator: pushes, holds, reverses) is
shaped with a ZVD shaper for the identified 0.3 Hz sway by posicast.shape, and both commands
are run through the drive (dead-zone 0.05 m/s, rate limit 0.5 m/s^2) and the payload by
posicast.simulate, and once more with an inverse dead-zone that compensates the drive's
(d_m = d, eq. 25). Prints the sway left after the move each way.
Usage: /usr/bin/python3 03_shape_logged_command.py [OUT_DIR]
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import posicast

out_dir = sys.argv[1] if len(sys.argv) > 1 else "."
dt = 0.01
t = np.arange(0, 20, dt)
log = np.select([t < 1, t < 6, t < 9, t < 12], [0.0, 0.4, 0.4 * (9 - t) / 3, -0.2], 0.0)  # the "logged" command
zvd = posicast.shaper("zvd", freq=0.3, zeta=0.01)
shaped = posicast.shape(log, dt, zvd)
drive = dict(freq=0.3, zeta=0.01, deadzone=0.05, rate_limit=0.5, tail=30.0)
raw = posicast.simulate(log, dt, shaper="none", **drive)
smooth = posicast.simulate(log, dt, shaper=zvd, **drive)
compensated = posicast.simulate(log, dt, shaper=zvd, inverse=0.05, **drive)
runs = {"raw": raw, "shaped": smooth, "shaped + inverse": compensated}
# the payload's swing about the trolley once everything has stopped: half its peak-to-peak
sway = {name: np.ptp(r["plant"][r["t"] > 25]) / 2 for name, r in runs.items()}
print(f"shaped command: {shaped.size} samples ({zvd.duration:.2f} s longer than the log)")
print("sway after the move: " + ", ".join(f"{name} {v:.4f} ({100 * v / sway['raw']:.1f} %)" for name, v in sway.items()))
fig, ax = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
ax[0].plot(t, log, label="logged command")
ax[0].plot(np.arange(shaped.size) * dt, shaped, label="shaped (zvd)")
for name, r in runs.items():
    ax[1].plot(r["t"], r["plant"], label=f"payload, {name}")
ax[0].legend(), ax[1].legend()
ax[1].set(xlabel="t (s)")
path = os.path.join(out_dir, "shape_logged_command.png")
fig.savefig(path, dpi=100)
print("wrote", path)
