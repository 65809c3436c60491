"""The report functions give the CLI's --json, key for key and value for value."""
import math
from collections.abc import Mapping

import numpy as np
import pytest

import posicast

PREDICTS = [
    dict(freq=0.5, step=1.0, deadzone=0.2),
    dict(freq=0.5, zeta=0.05, step=2.0, deadzone=0.3, inverse=0.25, K=8),
    dict(wn=2.0, step=1.0, shaper="zvd", rate_limit=0.7, saturation=0.9),
    dict(freq=0.3, step=-1.0, shaper="si", band=(0.8, 1.2), deadzone=(0.1, 0.15), plant="oscillator"),
    dict(freq=0.5, step=1.0, shaper="ei", vtol=0.1, design_freq=0.55, backlash=0.05),
    # over ranges: also the worst over the box (over_box)
    dict(freq=0.2, step=0.5, shaper="zvd", rate_limit=0.4, length_range=(4.0, 8.0), deadzone_range=(0.05, 0.1)),
    dict(freq=0.5, step=1.0, shaper="ei", freq_range=(0.45, 0.55), zeta_range=(0.0, 0.05), deadzone=0.1,
         deadzone_negative_range=(0.05, 0.15)),
]


def as_args(options):
    args = []
    for k, v in options.items():
        flag = "--" + k.replace("_", "-")
        if isinstance(v, tuple):
            args += [flag, f"{v[0]!r}:{v[1]!r}"]
        else:
            args += [flag, v]
    return args


@pytest.mark.parametrize("options", PREDICTS)
def test_predict_is_the_clis_json(cli, options):
    assert posicast.predict(**options) == cli("predict", *as_args(options))


def test_predict_of_arrays_is_predict_of_the_file(cli, tmp_path):
    t = np.linspace(0, 3, 61)
    u = np.clip(t, 0, 1.2) ** 2
    np.savetxt(tmp_path / "c.csv", np.column_stack([t, u]), delimiter=",", fmt="%.17g", header="t,u", comments="")
    for interp in ("hold", "linear"):
        got = posicast.predict(freq=0.7, command=(t, u), interp=interp, deadzone=0.1)
        assert got == cli("predict", "--freq", 0.7, "--command", tmp_path / "c.csv", "--interp", interp, "--deadzone", 0.1)
        R = posicast.r_value(t, u, freq=0.7, interp=interp)
        unshaped = posicast.predict(freq=0.7, command=(t, u), interp=interp, shaper="none")
        assert unshaped["r_value"] == pytest.approx(abs(R), rel=1e-12)


def test_a_shaper_object_is_its_impulses(cli):
    s = posicast.shaper("mzv", freq=1.1, zeta=0.02)
    got = posicast.predict(freq=1.0, step=1.0, shaper=s, deadzone=0.1)
    imp = ",".join(f"{t!r}:{a!r}" for t, a in zip(s.times, s.amplitudes))
    assert got == cli("predict", "--freq", 1.0, "--step", 1.0, "--impulses", imp, "--deadzone", 0.1)
    assert got["shaper"]["type"] == "custom"


def test_the_other_reports_are_the_clis(cli):
    assert posicast.sensitivity(freq=0.5, zeta=0.02, shaper="ei", points=51) == cli(
        "sensitivity", "--freq", 0.5, "--zeta", 0.02, "--shaper", "ei", "--points", 51)
    assert posicast.advise(freq=0.5, step=1.0, deadzone_range=(0.1, 0.3)) == cli(
        "advise", "--freq", 0.5, "--step", 1.0, "--deadzone-range", "0.1:0.3")
    assert posicast.design(freq_range=(0.4, 0.6), zeta=0.01) == cli("design", "--freq-range", "0.4:0.6", "--zeta", 0.01)
    assert posicast.move(freq=0.2, distance=2.0, speed=0.3, deadzone=0.06) == cli(
        "move", "--freq", 0.2, "--distance", 2.0, "--speed", 0.3, "--deadzone", 0.06)


def test_sweep_returns_the_data(cli, tmp_path):
    got = posicast.sweep("frequency", freq=0.5, step=1.0, deadzone=0.2, points=11).to_dict()
    ref = cli("sweep", "frequency", "--freq", 0.5, "--step", 1.0, "--deadzone", 0.2, "--points", 11,
              "--out", tmp_path / "s.csv")
    data = got.pop("data")
    ref.pop("out"), got.pop("out")
    assert got == ref
    assert all(len(column) == 11 for column in data.values())
    # the other parameters' ranges: each row's worst over them
    got = posicast.sweep("deadzone", freq=0.2, step=0.5, to=0.2, points=5, length_range=(4.0, 8.0),
                         zeta_range=(0.0, 0.02)).to_dict()
    ref = cli("sweep", "deadzone", "--freq", 0.2, "--step", 0.5, "--to", 0.2, "--points", 5, "--length-range", "4:8",
              "--zeta-range", "0:0.02", "--out", tmp_path / "b.csv")
    data = got.pop("data")
    ref.pop("out"), got.pop("out")
    assert got == ref
    assert got["over_box"]["worst_residual"] == max(data["worst_over_box"])
    fig = posicast.sweep("fig9a", out=str(tmp_path / "f.csv"))
    assert (tmp_path / "f.csv").exists() and len(fig["data"]) >= 2


def decay(f, zeta, n=3000, dt=0.01, noise=0.01, seed=0):
    t = np.arange(n) * dt
    wn = 2 * math.pi * f
    wd = wn * math.sqrt(1 - zeta**2)
    y = np.exp(-zeta * wn * t) * np.cos(wd * t + 0.3) + np.random.default_rng(seed).normal(0, noise, n)
    return t, y


def test_identify_is_the_clis_and_finds_the_mode(cli, tmp_path):
    t, y = decay(0.8, 0.03)
    got = posicast.identify(t, y).to_dict()
    np.savetxt(tmp_path / "log.csv", np.column_stack([t, y]), delimiter=",", fmt="%.17g", header="t,y", comments="")
    ref = cli("identify", "--in", tmp_path / "log.csv")
    got.pop("in", None), ref.pop("in", None)
    assert got == ref


def test_identifys_sigmas_are_honest_through_python():
    # 100 noisy decays (fixed seeds): the truth within 2 sigma about 95 % of the time, and the
    # z-scores neither inflated nor deflated (mean |z| of a normal is 0.80)
    z_f, z_zeta = [], []
    for seed in range(100):
        t, y = decay(0.8, 0.03, n=1500, noise=0.05, seed=seed)
        r = posicast.identify(t, y)
        z_f.append((r["freq"] - 0.8) / r["freq_sigma"])
        z_zeta.append((r["zeta"] - 0.03) / r["zeta_sigma"])
    for z in (np.abs(z_f), np.abs(z_zeta)):
        assert np.mean(z < 2) >= 0.88  # (inflated sigmas are what mean |z| below catches)
        assert 0.6 <= np.mean(z) <= 1.0


def trolley(n=3000, dt=0.02, seed=3):
    """A trolley's velocity (moves of random level, reached at 0.5 m/s^2) and a pendulum's sway in
    rad, theta'' + 2 zeta wn theta' + wn^2 theta = -v'/L, integrated by scipy (L = 3 m, zeta 0.02)."""
    from scipy.integrate import solve_ivp
    rng = np.random.default_rng(seed)
    t = np.arange(n) * dt
    v = np.zeros(n)
    level, until = 0.0, 0.0
    for i in range(1, n):
        if t[i] >= until:
            level, until = rng.uniform(-0.5, 0.5), t[i] + rng.uniform(2.0, 5.0)
        v[i] = v[i - 1] + np.clip(level - v[i - 1], -0.5 * dt, 0.5 * dt)
    L, zeta = 3.0, 0.02
    wn = math.sqrt(9.80665 / L)
    a = np.diff(v) / dt  # v linear between samples: a constant over each step

    def f(s, x):
        i = min(int(s / dt), n - 2)
        return [x[1], -2 * zeta * wn * x[1] - wn**2 * x[0] - a[i] / L]
    y = solve_ivp(f, (0, t[-1]), [0.0, 0.0], t_eval=t, rtol=1e-10, atol=1e-12, max_step=dt).y[0]
    return t, v, y + rng.normal(0, 0.002, n), wn / (2 * math.pi), zeta, -1 / L


def test_identify_forced_is_the_clis_and_measures_the_rope(cli, tmp_path):
    t, v, y, f, zeta, gain = trolley()
    got = posicast.identify(t, y, u=v, input="velocity")
    assert got.method == "forced" and got.warnings == []
    assert abs(got.freq - f) <= 5 * got.freq_sigma and abs(got.zeta - zeta) <= 5 * got.zeta_sigma
    assert abs(got.gain - gain) <= 5 * got.gain_sigma  # -1/L: the rope's length from the log
    np.savetxt(tmp_path / "log.csv", np.column_stack([t, v, y]), delimiter=",", fmt="%.17g", header="t,u,y",
               comments="")
    ref = cli("identify", "--in", tmp_path / "log.csv", "--column", "y", "--input-column", "u")
    got = got.to_dict()
    got.pop("in", None), ref.pop("in", None)
    assert got == ref
    with pytest.raises(ValueError, match="input"):
        posicast.identify(t, y, u=v, input="jerk")
    with pytest.raises(ValueError, match="give one"):
        posicast.identify(t, y, u=v, command=v)


def test_identify_drive_is_the_clis(cli, tmp_path):
    rep = posicast.command("crane", experiment="log", out=str(tmp_path / "log.csv"))
    import csv
    with open(tmp_path / "log.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], np.array(rows[1:], dtype=float)
    col = {h: data[:, i] for i, h in enumerate(header)}
    got = posicast.identify_drive(col[header[0]], col["command"], col["velocity"]).to_dict()
    ref = cli("identify-drive", "--in", tmp_path / "log.csv", "--command-column", "command", "--velocity-column", "velocity")
    got.pop("in", None), ref.pop("in", None)
    assert got == ref
    assert rep.json  # the generic command() returns the report


@pytest.mark.parametrize("options", [
    dict(freq=0.2, distance=-1.5, speed=0.4, accel=0.3, shaper="zvd", deadzone=(0.05, 0.08), inverse=0.05),
    dict(wn=1.1, zeta=0.03, distance=3.0, speed=0.5, K=6, saturation=0.45, plant="oscillator"),
    dict(freq=0.25, distance=0.2, speed=1.0, accel=0.5, shaper="ei", vtol=0.1, rate_limit=0.8),
    dict(freq=0.2, distance=2.0, speed=0.5, accel=0.4, shaper="zvd", length_range=(4.0, 8.0),
         deadzone_range=(0.05, 0.1)),
    dict(freq=0.2, distance=2.0, speed=0.5, accel=0.4, smoother="smooth_zv", freq_range=(0.18, 0.22)),
])
def test_move_is_the_clis_json(cli, options):
    assert posicast.move(**options) == cli("move", *as_args(options))


def test_design_is_the_clis_json(cli):
    assert posicast.design(length_range=(2.0, 5.0), vtol=0.08, deadzone=0.1, step=1.0) == cli(
        "design", "--length-range", "2.0:5.0", "--vtol", 0.08, "--deadzone", 0.1, "--step", 1.0)
    assert posicast.design(length_range=(4.0, 8.0), deadzone_range=(0.05, 0.1), step=0.5, rate_limit=0.4,
                           compensate=True, vtol=0.1, shapers=["zvd", "2hump_ei"]) == cli(
        "design", "--length-range", "4:8", "--deadzone-range", "0.05:0.1", "--step", 0.5, "--rate-limit", 0.4,
        "--compensate", "--vtol", 0.1, "--shapers", "zvd,2hump_ei")
    assert posicast.design(freq_range=(0.38, 0.42), zeta=0.02, vtol=0.1, shapers=["zvd", "ei"]) == cli(
        "design", "--freq-range", "0.38:0.42", "--zeta", 0.02, "--vtol", 0.1, "--shapers", "zvd,ei")


def test_a_box_past_max_evaluations_is_refused_before_the_work():
    for f in (lambda **kw: posicast.predict(freq=0.2, step=1.0, **kw),
              lambda **kw: posicast.move(freq=0.2, distance=1.0, speed=0.5, **kw),
              lambda **kw: posicast.sweep("deadzone", freq=0.2, points=3, **kw)):
        with pytest.raises(ValueError, match=r"(freq_range 0.1:0.3 Hz|points 3) needs .* more than max_evaluations 10"):
            f(freq_range=(0.1, 0.3), max_evaluations=10)
        assert f(freq_range=(0.1, 0.3), max_evaluations=10**9)["over_box"]["worst_residual"] > 0.0
    with pytest.raises(ValueError, match="max_evaluations: expected an int >= 1"):
        posicast.predict(freq=0.2, step=1.0, freq_range=(0.1, 0.3), max_evaluations=0)
    # design's refusal names the lengths given, not the frequencies they make
    with pytest.raises(ValueError, match=r"^length_range 1:50 m needs .* more than max_evaluations 1000"):
        posicast.design(length_range=(1, 50), max_evaluations=1000)
    with pytest.raises(ValueError, match=r"^freq_range 1:2 Hz needs .* more than max_evaluations 1000"):
        posicast.design(freq_range=(1, 2), max_evaluations=1000)


def test_threads_change_no_result_and_are_checked():
    # threads= is --threads: the box's independent cases on that many threads, the same fields for
    # any count; an int from 1 to 1024 (None: every hardware thread).
    calls = (lambda **kw: posicast.predict(freq=0.2, step=1.0, freq_range=(0.15, 0.25), **kw),
             lambda **kw: posicast.move(freq=0.2, distance=1.0, speed=0.5, freq_range=(0.15, 0.25), **kw),
             lambda **kw: posicast.sweep("deadzone", freq=0.2, step=1.0, points=5, zeta_range=(0, 0.02), **kw),
             lambda **kw: posicast.advise(freq=0.2, step=1.0, deadzone_range=(0.1, 0.2), rate_limit=0.5, **kw),
             lambda **kw: posicast.design(freq_range=(0.15, 0.25), deadzone_range=(0.1, 0.2), step=1.0,
                                          shapers=["zv", "ei"], compensate=True, **kw))
    def same(a, b):  # exactly equal, arrays element by element (NaN where NaN)
        if isinstance(a, np.ndarray):
            return a.dtype == b.dtype and np.array_equal(a, b, equal_nan=a.dtype.kind == "f")
        if isinstance(a, Mapping):
            return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
        if isinstance(a, (list, tuple)):
            return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
        return a == b
    for f in calls:
        one = f(threads=1)
        assert same(f(threads=2), one) and same(f(threads=3), one) and same(f(), one)
        for bad in (0, -1, 1025):
            with pytest.raises(ValueError, match=f"threads: expected an int from 1 to 1024, got {bad}"):
                f(threads=bad)
        with pytest.raises((TypeError, ValueError), match="threads"):
            f(threads=1.5)


def test_advise_over_a_box_is_the_clis_json(cli):
    # The paper's crane over its rope's range through its acceleration limit (README).
    assert posicast.advise(wn=(9.80665 / 6) ** 0.5, step=0.5, deadzone_range=(0.05, 0.1), length_range=(4, 8),
                           rate_limit=0.4, shaper="zvd") == cli(
        "advise", "--length", 6, "--step", 0.5, "--deadzone-range", "0.05:0.1", "--length-range", "4:8",
        "--rate-limit", 0.4, "--shaper", "zvd")


def test_advise_and_sweep_take_a_pendulums_length_as_predict(cli, tmp_path):
    # length= (m) instead of a frequency, wn = sqrt(g/L) at g = 9.80665 or gravity=: the CLI's --length.
    wn = (9.80665 / 6.4) ** 0.5
    a = posicast.advise(length=6.4, step=0.5, deadzone_range=(0.05, 0.1), shaper="zvd")
    assert a == cli("advise", "--length", 6.4, "--step", 0.5, "--deadzone-range", "0.05:0.1", "--shaper", "zvd")
    assert a["mode"]["wn"] == pytest.approx(wn, rel=1e-15)
    assert a["mode"]["wn"] == posicast.predict(length=6.4, step=0.5, shaper="zvd")["mode"]["wn"]
    g = posicast.advise(length=6.4, gravity=9.81, step=0.5, deadzone_range=(0.05, 0.1), rate_limit=0.4)
    assert g == cli("advise", "--length", 6.4, "--gravity", 9.81, "--step", 0.5, "--deadzone-range", "0.05:0.1",
                    "--rate-limit", 0.4)
    assert g["mode"]["wn"] == pytest.approx((9.81 / 6.4) ** 0.5, rel=1e-15)
    got = posicast.sweep("frequency", length=6.4, step=1.0, deadzone=0.2, points=11).to_dict()
    ref = cli("sweep", "frequency", "--length", 6.4, "--step", 1.0, "--deadzone", 0.2, "--points", 11,
              "--out", tmp_path / "s.csv")
    got.pop("data"), got.pop("out"), ref.pop("out")
    assert got == ref
    assert got != posicast.sweep("frequency", length=6.4, gravity=9.7, step=1.0, deadzone=0.2, points=11).to_dict()
    # A command from a CSV runs the CLI's sweep --command with --length.
    (tmp_path / "c.csv").write_text("t,u\n0,0\n1,0.5\n")
    got = posicast.sweep("deadzone", length=6.4, command=str(tmp_path / "c.csv"), to=0.2, points=5).to_dict()
    ref = cli("sweep", "deadzone", "--length", 6.4, "--command", tmp_path / "c.csv", "--to", 0.2, "--points", 5,
              "--out", tmp_path / "d.csv")
    got.pop("data"), got.pop("out"), ref.pop("out")
    assert got == ref
    with pytest.raises(ValueError, match="length excludes freq and wn"):
        posicast.advise(length=6.4, freq=0.2, step=0.5, deadzone_range=(0.05, 0.1))
    with pytest.raises(ValueError, match="length: must be"):
        posicast.sweep("frequency", length=-1.0, step=1.0)
    with pytest.raises(ValueError, match="gravity 9.81 is used only with length or length_range"):
        posicast.advise(freq=0.2, gravity=9.81, step=0.5, deadzone_range=(0.05, 0.1))
    with pytest.raises(ValueError, match="length: the figure fig4 has the paper's parameters"):
        posicast.sweep("fig4", length=6.4)


def test_advise_worsts_are_r_over_h_as_designs(cli):
    # ZV at 1 rad/s, undamped, H = 2, d in [0.2, 0.6]: d_m = 0.4 leaves |R| = 0.2 at both ends (eq. 28),
    # none 0.6 at d = 0.6 (eq. 12); the worsts are |R|/H (design's worst_residual), |R| under r_value.
    a = posicast.advise(wn=1.0, step=2.0, deadzone_range=(0.2, 0.6))
    assert a.d_m == pytest.approx(0.4, abs=1e-12)
    assert a.worst_mitigated == pytest.approx(0.1, abs=1e-13)
    assert a.worst_mitigated_r_value == pytest.approx(0.2, abs=1e-13)
    assert a.worst_unmitigated == pytest.approx(0.3, abs=1e-13)
    assert a.worst_unmitigated_r_value == pytest.approx(0.6, abs=1e-13)
    # Over a box the same names: its worst |R|/H over the box, with the inverse.
    b = posicast.advise(wn=1.0, step=2.0, deadzone_range=(0.2, 0.6), rate_limit=4.0)
    assert b.worst_mitigated == b.over_box_mitigated["worst_residual"]
    assert b.worst_mitigated_r_value == pytest.approx(2.0 * b.worst_mitigated, rel=1e-15)


def test_export_is_the_clis_text(cli):
    for fmt, options, args in [
        ("c-header", dict(freq=0.25, zeta=0.01, dt=0.001, name="crane"),
         ["--freq", 0.25, "--zeta", 0.01, "--dt", 0.001, "--name", "crane"]),
        ("klipper", dict(freq=40.0, zeta=0.1, shaper="ei", axis="xy"),
         ["--freq", 40.0, "--zeta", 0.1, "--shaper", "ei", "--axis", "xy"]),
        ("rrf", dict(freq=[30.0, 55.0], shaper="zv"), ["--freq", 30.0, "--freq", 55.0, "--shaper", "zv"]),
        ("json", dict(freq=0.5, shaper="zvd", order=2, dt=0.01), ["--freq", 0.5, "--shaper", "zvd", "--order", 2,
                                                                   "--dt", 0.01]),
    ]:
        assert posicast.export(fmt, **options) == cli("export", "--format", fmt, *args)["text"]
    s = posicast.shaper("mzv", freq=1.1, zeta=0.02)
    assert "M593 P\"custom\"" in posicast.export("rrf", freq=1.1, shaper=s)
    with pytest.raises(ValueError, match="format klipper: Klipper has no um_zv shaper"):
        posicast.export("klipper", freq=40.0, shaper="um_zv")
    with pytest.raises(ValueError, match="dt is required by format st"):
        posicast.export("st", freq=1.0)
