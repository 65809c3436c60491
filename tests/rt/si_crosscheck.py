#!/usr/bin/python3
"""Cross-check of design_si against an independent LP (scipy.optimize.linprog, HiGHS).

For each case printed by `test_shaper_si --gtest_filter=SiShaper.CrossCheckCases`, the shortest
duration T on a fine grid of impulse times (amplitudes >= 0, sum 1) such that |z(r)| <= vtol on a
fine grid of frequency ratios, |z| bounded by a 64-sided polygon (conservative:
Re(z e^{-i theta_k}) <= vtol cos(pi/64) for all k implies |z| <= vtol), by bisection on T.
The grid restricts the impulse times, so the LP's T is an upper bound of the exact optimum up to
the frequency sampling; the C++ duration must not exceed it and must lie within 0.5% below it.

Usage: si_crosscheck.py PATH/TO/test_shaper_si   (needs Debian's python3-scipy)
"""
import re
import subprocess
import sys

import numpy as np
from scipy.optimize import linprog


def lp_value(T, zeta, lo, hi, M=600, F=160, K=64):
    t = np.linspace(0.0, T, M + 1)
    r = np.linspace(lo, hi, F)[:, None]
    z = np.exp(zeta * r * (t[None, :] - T) + 1j * r * np.sqrt(1 - zeta * zeta) * t[None, :])
    A = np.vstack([np.real(z * np.exp(-1j * 2 * np.pi * k / K)) for k in range(K)])
    c = np.zeros(M + 2)
    c[-1] = 1.0  # minimize v subject to A a <= v, sum a = 1, a >= 0
    res = linprog(c, A_ub=np.hstack([A, -np.ones((A.shape[0], 1))]), b_ub=np.zeros(A.shape[0]),
                  A_eq=np.hstack([np.ones((1, M + 1)), [[0.0]]]), b_eq=[1.0],
                  bounds=[(0, None)] * (M + 2), method="highs")
    assert res.status == 0, res.message
    return res.x[-1] / np.cos(np.pi / K)  # an upper bound of max |z| on the frequency grid


def shortest(zeta, vtol, lo, hi, T_hint):
    a, b = 0.9 * T_hint, 1.1 * T_hint
    assert lp_value(a, zeta, lo, hi) > vtol and lp_value(b, zeta, lo, hi) <= vtol
    while b - a > 1e-5 * b:
        m = 0.5 * (a + b)
        if lp_value(m, zeta, lo, hi) <= vtol:
            b = m
        else:
            a = m
    return b


def main():
    out = subprocess.run([sys.argv[1], "--gtest_filter=SiShaper.CrossCheckCases"], check=True,
                         capture_output=True, text=True).stdout
    cases = [list(map(float, m.groups())) for m in
             re.finditer(r"SI_CROSSCHECK (\S+) (\S+) (\S+) (\S+) (\S+)", out)]
    assert cases, "no SI_CROSSCHECK lines"
    ok = True
    for zeta, vtol, lo, hi, T in cases:
        T_lp = shortest(zeta, vtol, lo, hi, T)
        rel = (T - T_lp) / T_lp
        good = -5e-3 <= rel <= 1e-6
        ok = ok and good
        print(f"zeta {zeta} vtol {vtol} band {lo}:{hi}: C++ T = {T:.6f}, LP T = {T_lp:.6f}, "
              f"relative {rel:+.2e} {'ok' if good else 'MISMATCH'}")
    print("si crosscheck: ok" if ok else "si crosscheck: FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
