"""Example 2: what will a ZV-shaped move leave through my drive, as its dead-zone grows?

Sweeps the dead-zone width d of a 0.4 Hz crane's drive (a 1 m/s velocity step) with
posicast.predict, with and without an inverse dead-zone of d_m = 0.2, and
compares the exact prediction with the paper's closed form where it has one (eq. 12).
Usage: /usr/bin/python3 02_predict_sweep.py [OUT_DIR]
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import posicast

out_dir = sys.argv[1] if len(sys.argv) > 1 else "."
d = np.linspace(0.0, 0.6, 31)
plain = [posicast.predict(freq=0.4, step=1.0, deadzone=x) for x in d]
inverse = [posicast.predict(freq=0.4, step=1.0, deadzone=x, inverse=0.2) for x in d]
worst = max(abs(p.r_value - p.closed_form) for p in plain if p.closed_form is not None)
print(f"exact R-value vs eq. ({plain[5]['closed_form_equation']}): largest difference {worst:.1e}")
i = int(np.argmin([p.r_value for p in inverse]))
print(f"with d_m = 0.2 the residual is least at d = {d[i]:.2f}: {inverse[i]['r_value']:.2e} "
      f"(without the inverse: {plain[i]['r_value']:.3f})")
fig, ax = plt.subplots(figsize=(7, 4))
ax.plot(d, [p.r_value for p in plain], label="ZV through the dead-zone")
ax.plot(d, [p.r_value for p in inverse], label="with an inverse dead-zone d_m = 0.2")
ax.set(xlabel="dead-zone width d (m/s)", ylabel="|R| / H")
ax.legend()
path = os.path.join(out_dir, "predict_sweep.png")
fig.savefig(path, dpi=100)
print("wrote", path)
