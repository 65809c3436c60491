"""posicast.resonance and posicast.excite against the CLI's numbers on the same data."""
import os
import subprocess
import tempfile

import numpy as np
import pytest

import posicast


def test_excite_is_the_cli_signal(cli):
    e = posicast.excite(sweep=(20.0, 30.0), rate=5.0, accel_per_hz=60.0)
    assert isinstance(e, posicast.Excitation) and e.kind == "sweep"
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "v.csv")
        cli("excite", "--sweep", "20:30", "--rate", 5, "--profile", "velocity", "--out", path)
        ref = np.loadtxt(path, delimiter=",", skiprows=1)
    assert np.array_equal(ref[:, 0], e.t) and np.array_equal(ref[:, 1], e.velocity)
    assert abs(e.velocity.max() - 60.0 / 4.0) < 60.0 * 30.0 / 3200.0  # the triangle's peak, A/(4f)
    with pytest.raises(ValueError, match="rate must be finite and > 0"):
        posicast.excite(rate=0.0)


def test_resonance_on_arrays_is_the_cli_fit(cli):
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "raw.csv")
        subprocess.run([cli.path, "excite", "--out", path, "--sweep", "20:100", "--rate", "5", "--response",
                        "42:0.05:1", "--response", "61:0.04:0.5", "--noise", "200", "--seed", "4"], check=True)
        ref = cli("resonance", "--in", path, "--column", "accel_x", "--sweep", "20:100", "--rate", 5)
        data = np.loadtxt(path, delimiter=",", skiprows=1)
    r = posicast.resonance(data[:, 0], data[:, 1], sweep=(20.0, 100.0), rate=5.0)
    assert isinstance(r, posicast.Resonance) and r.method == "resonance"
    assert [m.freq for m in r.modes] == [m["freq"] for m in ref["modes"]]
    assert [m.zeta_sigma for m in r.modes] == [m["zeta_sigma"] for m in ref["modes"]]
    assert r.recommended.type == ref["recommended"]["type"] and r.recommended.max_accel == ref["recommended"]["max_accel"]
    assert isinstance(r.psd, np.ndarray) and r.psd.shape == r.freq.shape == r.fitted.shape
    assert abs(r.modes[0].freq - 42.0) < 0.1 and abs(r.modes[1].freq - 61.0) < 0.1
    with pytest.raises(ValueError, match="Nyquist"):
        posicast.resonance(data[:, 0], data[:, 1], sweep=(20.0, 1700.0), rate=5.0)
