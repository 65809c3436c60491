"""No leak: the resident memory does not grow over 10^5 calls of every kind (errors included)."""
import gc
import os

import numpy as np

import posicast


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def calls(k, u, out, zv):
    s = posicast.ShaperStream(zv, 0.01)
    s.process(u, out)
    s.step(1.0)
    c = posicast.ChainStream(0.01, deadzone=0.1, rate_limit=2.0)
    c.process(u, out)
    posicast.Shaper(zv.times, zv.amplitudes).residual_vibration(freq=1.0)
    posicast.r_value(np.arange(8.0), u[:8], freq=1.0)
    try:
        posicast.ChainStream(0.01, rate_limit=-1.0)
    except ValueError:
        pass
    if k % 10 == 0:  # the in-process CLI: ~0.2 ms a call
        posicast.predict(freq=0.5, step=1.0, deadzone=0.2)
        try:
            posicast.predict(freq=-0.5, step=1.0)
        except ValueError:
            pass
    posicast.simulate(u, 0.05, freq=1.0, shaper=zv, tail=0.0)  # ~7 us a call


def test_no_leak_over_1e5_calls():
    u = np.linspace(-1, 1, 64)
    out = np.empty_like(u)
    zv = posicast.shaper("zv", freq=1.0)
    for k in range(5000):  # warm: allocator pools, caches, interned strings
        calls(k, u, out, zv)
    gc.collect()
    before = rss_bytes()
    for k in range(100_000):
        calls(k, u, out, zv)
    gc.collect()
    grown = rss_bytes() - before
    # 1 MB over 10^5 iterations: a leak of 10 bytes per call of what runs every iteration (the
    # streams, r_value, simulate, the refused ChainStream) fails it, and of 100 bytes per call of
    # the in-process CLI (10^4 calls of predict, 10^4 of a refused one); allocator noise is well under
    assert grown < 1_000_000, f"resident memory grew by {grown} bytes over 10^5 calls"
