"""A printer's resonance test end to end: Klipper's sweep (posicast.excite), a simulated axis of
two modes (42 and 61 Hz) with a noisy accelerometer, the modes fitted from the spectrum and the
shaper recommended with Klipper's smoothing and max_accel (posicast.resonance); the spectrum,
the fit and each candidate's attenuation in a figure. Usage: 05_printer_resonance.py [OUTDIR]"""
import os
import sys

import numpy as np

import posicast

out = sys.argv[1] if len(sys.argv) > 1 else "."
dt = 1.0 / 3200.0
test = posicast.excite(sweep=(5.0, 135.0), rate=1.0, accel_per_hz=60.0, dt=dt)

# The axis: y = sum of two oscillators wn^2/(s^2 + 2 zeta wn s + wn^2) driven by the acceleration
# (posicast.simulate with the plain oscillator plant and no shaper), plus 200 mm/s^2 of noise.
identity = posicast.Shaper([0.0], [1.0])
y = np.zeros_like(test.acceleration)
for freq, zeta, gain in [(42.0, 0.05, 1.0), (61.0, 0.04, 0.5)]:
    run = posicast.simulate(test.acceleration, dt, freq=freq, zeta=zeta, shaper=identity, plant="oscillator",
                            tail=0.0, columns=("plant",))
    y += gain * run["plant"][: len(y)]
y += np.random.default_rng(1).normal(0.0, 200.0, len(y))

r = posicast.resonance(test.t, y)
for m in r.modes:
    print(f"mode {m.freq:.3f} +- {m.freq_sigma:.2g} Hz, zeta {m.zeta:.4f} +- {m.zeta_sigma:.2g}")
for c in r.candidates:
    print(f"{c.type:9s} {c.freq:6.1f} Hz  vibration {100 * c.vibration:5.2f} %  smoothing {c.smoothing:.3f}"
          f"  max_accel {c.max_accel:6.0f}")
print(f"recommended: {r.recommended.type} at {r.recommended.freq:.1f} Hz")

try:
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit(0)
fig, (a, b) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
band = r.fitted > 0
a.semilogy(r.freq, r.psd, label="measured (Welch, Hann)")
a.semilogy(r.freq[band], r.fitted[band], "--", label="fitted modes")
a.set_ylabel("PSD")
a.legend()
f = np.linspace(5.0, 135.0, 600)
for c in r.candidates:
    t = np.array([i.t for i in c.impulses])
    amp = np.array([i.a for i in c.impulses])
    att = np.abs(np.exp(2j * np.pi * np.outer(f, t)) @ amp) / amp.sum()
    b.plot(f, att, label=f"{c.type} {c.freq:.1f} Hz")
b.set_xlabel("frequency, Hz")
b.set_ylabel("attenuation")
b.legend(fontsize=7)
fig.savefig(os.path.join(out, "05_printer_resonance.png"), dpi=100)
