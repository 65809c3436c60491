"""The result objects: the CLI JSON's fields as attributes, and as keys for callers that index them.

``res.r_value`` and ``res["r_value"]`` are the same number; a nested object (``res.mode``) is a
result too (``res.mode.freq_hz``); a list of numbers (a curve) is a numpy array as an attribute
(``res.vibration``) and the JSON's list as a key. A result is a read-only ``Mapping``: it equals the dict of the
same fields (the CLI's ``--json`` object parsed), and ``dict(res)`` / ``res.to_dict()`` give one.
"""
from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Iterator

import numpy as np


class Result(Mapping):
    """Fields by attribute or by key; the subclasses name what they hold."""
    __slots__ = ("_fields",)

    def __init__(self, fields: dict) -> None:
        object.__setattr__(self, "_fields", fields)

    def __getitem__(self, key: str) -> Any:
        return _wrapped(self._fields[key])

    def __getattr__(self, name: str) -> Any:
        fields = object.__getattribute__(self, "_fields")
        key = "from" if name == "from_" else name  # from is a Python keyword
        if key in fields:
            value = fields[key]
            if isinstance(value, list) and value and all(isinstance(v, float) for v in value):
                return np.array(value)  # a curve (sensitivity's ratio, vibration): an array by attribute
            return _wrapped(value)
        raise AttributeError(f"{type(self).__name__} has no field '{name}' (its fields: {', '.join(fields)})")

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"{type(self).__name__} is read-only")

    def __iter__(self) -> Iterator[str]:
        return iter(self._fields)

    def __len__(self) -> int:
        return len(self._fields)

    def __dir__(self) -> list[str]:
        return sorted(set(super().__dir__()) | {k if k != "from" else "from_" for k in self._fields})

    def __repr__(self) -> str:
        inner = ", ".join(f"{k}={_short(v)}" for k, v in self._fields.items())
        return f"{type(self).__name__}({inner})"

    def __reduce__(self):  # pickle and copy: the class and its fields
        return (type(self), (self._fields,))

    def to_dict(self) -> dict:
        """The fields as plain dicts and lists: the CLI's --json object."""
        return _plain(self._fields)


def _wrapped(value: Any) -> Any:
    if isinstance(value, dict):
        return Result(value)
    if isinstance(value, list) and value and isinstance(value[0], dict):
        return [Result(v) for v in value]  # impulses, modes, candidates
    return value


def _plain(value: Any) -> Any:
    if isinstance(value, Result):
        return _plain(value._fields)
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_plain(v) for v in value]
    return value


def _short(value: Any) -> str:
    if isinstance(value, (dict, Result)):
        return "{...}"
    if isinstance(value, list):
        return f"[{len(value)} items]"
    if isinstance(value, np.ndarray):
        return f"array({value.shape})"
    return repr(value)


class _WithShaper(Result):
    """A result that holds a designed shaper's impulses."""
    __slots__ = ()

    def designed(self):
        """The shaper of the result as a posicast.Shaper."""
        from ._core import Shaper
        imp = self._fields["shaper"]["impulses"] if "shaper" in self._fields else self._fields["impulses"]
        kind = self._fields["shaper"]["type"] if "shaper" in self._fields else self._fields.get("type", "custom")
        return Shaper([i["t"] for i in imp], [i["a"] for i in imp], kind)


class Prediction(_WithShaper):
    """predict(): mode, shaper {type, impulses}, the drive's blocks, plant, H, K, r_value, r_phase,
    r_over_H, closed_form, closed_form_equation, ratio, closed_form_ratio, simulated, p_unit, tf,
    notes (sentences: a drive that passes nothing)."""
    __slots__ = ()
    # the fields, for type checkers (read through __getattr__)
    mode: Result
    shaper: Result
    deadzone: float | None
    inverse: float | None
    rate_limit: float | None
    deadzone_negative: float | None
    saturation: float | None
    backlash: float | None
    plant: str
    H: float
    K: float | None
    r_value: float
    r_phase: float
    r_over_H: float | None
    closed_form: float | None
    closed_form_equation: str | None
    ratio: float | None
    closed_form_ratio: float | None
    simulated: float
    p_unit: float
    tf: float
    notes: list


class MoveResult(_WithShaper):
    """move(): the move (mode, shaper, drive, plant) and distance, speed, accel, jerk, peak_speed,
    peak_accel, triangular, duration, r_value, r_phase, r_value_exact, tf_exact, start_residual, stop_residual,
    simulated, sway_amplitude, tf, final_position, position_error, chords, smoother."""
    __slots__ = ()


class Sensitivity(_WithShaper):
    """sensitivity(): type, mode, impulses, duration, ratio and vibration (numpy arrays as
    attributes: V at each w/w_design), insensitivity {vtol, low, high, width}."""
    __slots__ = ()
    type: str
    mode: Result
    impulses: list
    duration: float
    ratio: np.ndarray
    vibration: np.ndarray
    insensitivity: Result


class Advice(Result):
    """advise(): type, mode, H, deadzone_range, d_m, mitigate, worst_mitigated and worst_unmitigated
    (|R|/H, as design()'s worst_residual), the same as |R| (worst_mitigated_r_value,
    worst_unmitigated_r_value) and the width each is at (worst_mitigated_d, worst_unmitigated_d)."""
    __slots__ = ()
    type: str
    mode: Result
    H: float
    deadzone_range: list
    d_m: float
    worst_mitigated: float
    worst_mitigated_r_value: float
    worst_mitigated_d: float
    worst_unmitigated: float
    worst_unmitigated_r_value: float
    worst_unmitigated_d: float
    mitigate: bool


class Design(_WithShaper):
    """design(): the chosen type, impulses, duration, design_freq, design_zeta, mode, d_m,
    worst_vibration (V over the box), worst_vibration_bound, worst_residual (|R|/H through the
    drive), worst_residual_bound, worst_at, feasible (the worsts found meet vtol), certified (their
    verified bounds do too: no point of the box exceeds vtol), the box (freq_range, zeta_range,
    deadzone_range, ...), vtol, candidates (one per family, the same fields; si's and um_si's with
    their design band; theirs and the EI families' with design_vtol, the vtol they were designed
    for), skipped."""
    __slots__ = ()


class Identification(Result):
    """identify(): signal, modes (one per fitted mode), offset, drift, residual_rms, from (``from_``),
    to, samples, method ("free decay" or "forced"), noise (model, ar, sigma, whiteness_p, lags),
    warnings (sentences; empty when the data fit the model); with one mode also its freq,
    freq_sigma, zeta, zeta_sigma, amplitude, amplitude_sigma, wn, wd (and gain, gain_sigma when
    forced, with input and input_kind)."""
    __slots__ = ()
    signal: str
    modes: list
    offset: float
    drift: float
    residual_rms: float
    from_: float
    to: float
    samples: int
    method: str
    noise: dict
    warnings: list
    freq: float
    freq_sigma: float
    zeta: float
    zeta_sigma: float
    amplitude: float
    amplitude_sigma: float
    wn: float
    wd: float


class DriveIdentification(Result):
    """identify_drive(): deadzone, deadzone_positive, deadzone_negative, rate_limit (each with its
    _sigma), asymmetric, asymmetry_z, noise, samples, steady_samples, ramp_samples, ramps,
    command, velocity."""
    __slots__ = ()
    deadzone: float
    deadzone_sigma: float
    deadzone_positive: float
    deadzone_positive_sigma: float
    deadzone_negative: float
    deadzone_negative_sigma: float
    asymmetric: bool
    asymmetry_z: float
    rate_limit: float
    rate_limit_sigma: float
    noise: float
    samples: int
    steady_samples: int
    ramp_samples: int
    ramps: int
    command: str
    velocity: str


class Resonance(Result):
    """resonance(): method ("resonance"), modes [{freq, zeta, freq_sigma, zeta_sigma, amplitude, gain}],
    recommended and candidates [{type, freq, zeta, impulses, vibration, smoothing, max_accel, score}],
    noise {model, psd}, residual_rms, inflation, warnings, fs, welch {window, overlap, segment,
    segments, resolution}; the spectrum as numpy arrays: freq, psd, fitted."""
    __slots__ = ()
    method: str
    modes: list
    recommended: Result
    candidates: list
    noise: Result
    residual_rms: float
    inflation: float
    warnings: list
    fs: float
    welch: Result
    freq: np.ndarray
    psd: np.ndarray
    fitted: np.ndarray


class Excitation(Result):
    """excite(): kind ("sweep" | "pulse"), duration, and numpy arrays t, acceleration, velocity, position."""
    __slots__ = ()
    kind: str
    duration: float
    t: np.ndarray
    acceleration: np.ndarray
    velocity: np.ndarray
    position: np.ndarray


class SweepResult(Result):
    """sweep(): the report, with data: the table's columns as numpy arrays."""
    __slots__ = ()
