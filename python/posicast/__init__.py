"""posicast from Python: input shaping and the residual vibration a move leaves through a real drive.

The analyses are functions of numbers and numpy arrays that call the C++ library directly and
return result objects: ``posicast.predict(freq=0.5, step=1.0, deadzone=0.2).r_value`` is
``posicast predict --freq 0.5 --step 1 --deadzone 0.2 --json``'s ``r_value``, the same double. A
keyword is the CLI's option with ``-`` written ``_`` (``rate_limit`` is ``--rate-limit``, ``K``
is ``--K``; ``from_`` is ``--from``); a value given once per mode takes a list. A result has the
JSON's fields as attributes and is a read-only mapping of them (``res["r_value"]``; it equals the
``--json`` dict). Errors raise ``ValueError`` naming the keyword (``TypeError`` for a wrong type
or an unknown keyword).

``shape``, ``simulate``, ``r_value`` and the streaming classes work on arrays in C++;
``sweep`` still runs its subcommand in-process (``sweep(command=(t, u))`` through a private
temporary CSV), as ``move(out=...)`` does to write its profile, and
``command(name, ...)`` runs any subcommand.
docs/python.md has the guide.
"""
from __future__ import annotations

import contextlib
import csv
import os
import re
import tempfile
from typing import Any, Iterator, NamedTuple, Sequence

import numpy as np

from . import _core
from ._core import (ChainStream, ChainStreamMulti, PipelineMulti, Shaper, ShaperStream, ShaperStreamMulti,
                    TrackingShaperStream)
from ._options import options_of, python_names, run
from ._results import (Advice, Design, DriveIdentification, Excitation, Identification, MoveResult, Prediction,
                       Resonance, Result, Sensitivity, SweepResult)

__version__ = _core.__version__
__all__ = [
    "Shaper", "ShaperStream", "TrackingShaperStream", "ChainStream", "ShaperStreamMulti", "ChainStreamMulti", "PipelineMulti", "Report", "shaper", "shape", "simulate", "predict", "r_value",
    "sensitivity", "advise", "design", "move", "sweep", "identify", "identify_drive", "resonance", "excite", "command",
    "export",
    "Result", "Prediction", "MoveResult", "Sensitivity", "Advice", "Design", "Identification", "DriveIdentification",
    "SweepResult", "Resonance", "Excitation",
]


class Report(NamedTuple):
    """A subcommand's report: ``json`` as a dict (what ``--json`` prints) and the ``text`` it prints without."""
    json: dict
    text: str


def command(name: str, **options: Any) -> Report:
    """Any subcommand of the CLI in-process (``command("crane", experiment="deadzone")``): its Report.

    Options that name files are paths here; the typed functions below take arrays instead.
    """
    name = name.replace("_", "-")
    json, text = run(name, f"command('{name}')", options)
    return Report(json, text)


@contextlib.contextmanager
def _csv(labels: Sequence[str] | None = None, **columns: Any) -> Iterator[str]:
    """A private temporary CSV with these columns (header = the keywords), removed afterwards.

    A ValueError raised inside names the array and index instead of the file: 'path:12:1: ...'
    becomes 't at index 10: ...' (the array whose cell starts at that character of line 12; labels:
    the arrays as the caller knows them, default the keywords).
    """
    names = list(labels) if labels is not None else list(columns)
    arrays = {}
    n = None
    for (name, values), label in zip(columns.items(), names):
        a = _core._real_vector(values, label)  # the checks every array argument gets (python/src/arrays.cpp)
        if n is not None and a.size != n:
            raise ValueError(f"{', '.join(names)}: the arrays differ in length ({n} and {a.size})")
        n = a.size
        arrays[name] = a
    with tempfile.TemporaryDirectory(prefix="posicast-") as d:
        path = os.path.join(d, "data.csv")
        np.savetxt(path, np.column_stack(list(arrays.values())), delimiter=",", fmt="%.17g",
                   header=",".join(arrays), comments="")
        try:
            yield path
        except ValueError as e:
            raise ValueError(_at_arrays(str(e), path, names)) from None


def _at_arrays(message: str, path: str, names: list[str]) -> str:
    """A message about the private CSV at path, told of the arrays it holds (line 2 is index 0;
    the CLI's column is the character where the cell starts, so the array is the field there)."""
    m = re.match(re.escape(path) + r":(\d+)(?::(\d+))?: (.*)", message, re.S)
    if m:
        line, rest = int(m.group(1)), m.group(3).replace("the previous row's", "the previous sample's")
        what = ", ".join(names)
        if m.group(2):
            with open(path) as f:
                text = next((t for i, t in enumerate(f, 1) if i == line), "")
            field = text[:int(m.group(2)) - 1].count(",")
            what = names[field] if field < len(names) else what
        return f"{what} at index {line - 2}: {rest}"
    if message.startswith(path + ": "):
        return f"{', '.join(names)}: {message[len(path) + 2:]}"
    return message.replace(path, f"the arrays ({', '.join(names)})")


def _with_shaper(options: dict, shaper_value: Any) -> dict:
    """shaper= as the CLI takes it: a family name (--shaper) or a Shaper (--impulses)."""
    if shaper_value is not None and options.get("impulses") is not None:
        raise TypeError("give shaper= or impulses=, not both")
    if isinstance(shaper_value, Shaper):
        options["impulses"] = shaper_value
    elif shaper_value is not None:
        options["shaper"] = shaper_value
    return options


def shaper(type: str = "zv", *, freq: Any = None, wn: Any = None, zeta: Any = 0.0, order: int | None = None,
           vtol: float | None = None, band: Any = None, negative: float | None = None) -> Shaper:
    """Design a shaper of any family (``posicast shaper``): for the mode freq (Hz) or wn (rad/s), zeta.

    ``freq`` (or ``wn``) and ``zeta`` may be lists: one shaper per mode, convolved. ``order``:
    zvd's n; ``vtol``: ei, 2hump_ei, 3hump_ei, si, um_ei, um_2hump_ei, um_3hump_ei, um_si;
    ``band``: si's and um_si's (lo, hi) of w/w_design; ``negative``: sna_zvd's N in [0.75, 2]
    (default 0.8). A keyword the family does not take is refused (ValueError), never ignored.
    """
    options = {k: v for k, v in dict(order=order, vtol=vtol, band=band, negative=negative).items() if v is not None}
    with _renamed(type):
        return _core._shaper(type, freq, wn, zeta, options)


def shape(u: Any, dt: float, shaper: Shaper, placement: str = "split", tail: bool = True,
          out: np.ndarray | None = None) -> np.ndarray:
    """The samples u (step dt, s) through the streaming shaper: ``posicast shape``'s numbers.

    With ``tail`` (the CLI's output), the last input is held for the shaper's delay so that the
    last impulse arrives: len(u) + delay samples; without, len(u). ``out``: a float64 array of that
    length to fill instead of a new one. ``placement="ramp"`` is split here (there is no rate limit
    to realize): ``simulate(..., rate_limit=R, placement="ramp")`` runs it with the drive's.
    """
    if not isinstance(shaper, Shaper):
        raise TypeError(f"shaper: expected a posicast.Shaper (posicast.shaper(...)), got {type(shaper).__name__}")
    if not isinstance(tail, (bool, np.bool_)):
        raise TypeError(f"tail: expected True or False, got {type(tail).__name__}")
    stream = ShaperStream(shaper, dt, placement)
    x = np.asarray(u)
    if x.ndim != 1 or x.size == 0:  # checked again (with dtypes and NaN) by process()
        raise ValueError("u: expected a non-empty 1-D array")
    n = x.size
    extra = stream.delay_samples if tail else 0
    y = out if out is not None else np.empty(n + extra)
    if not isinstance(y, np.ndarray) or y.shape != (n + extra,):
        raise ValueError(f"out: expected a float64 array of {n + extra} elements")
    last = x[-1]  # a copy of the value, taken before out (which may hold u) is written
    stream.process(x, y[:n])  # checks u's dtype and values
    if extra:
        stream.process(np.full(extra, float(last)), y[n:])
    return y


def simulate(u: Any, dt: float, *, freq: float | None = None, wn: float | None = None, zeta: float = 0.0,
             shaper: Shaper | str = "zv", deadzone: Any = None, inverse: float | None = None,
             saturation: float | None = None, rate_limit: float | None = None, K: float | None = None,
             backlash: float | None = None, plant: str = "crane", placement: str = "split",
             tail: float | None = None, columns: Sequence[str] | None = None, length: Any = None,
             rigging: Any = None, mass_ratio: Any = None, modes: Any = None, modes_from: Any = None,
             gravity: Any = None, **shaper_options: Any) -> dict:
    """The samples u (step dt) through shaper, drive and plant: ``posicast simulate``.

    Returns a dict of numpy arrays keyed like simulate's columns (t, command, shaped, one per drive
    block, plant; the run goes on for ``tail`` s after the input, default: until the move has
    settled) and ``residual_over_p_unit``. ``columns``: only these of them (``("plant",)``): the
    others are not kept, which is most of the cost. ``shaper``: a Shaper, or a family designed for
    the plant's mode (with ``order``, ``vtol``, ``band``, ``negative``). ``length``, ``rigging``,
    ``mass_ratio``, ``modes``, ``modes_from`` (as predict): a plant of several modes, whose output is
    ``modal_plant`` and each mode's residual ``plant_modes`` (``total_sway``); a family is designed for
    the lowest.
    """
    # Only the design's keywords go on to shaper(): any other is simulate()'s mistake, named so.
    design_keys = ("order", "vtol", "band", "negative")
    unknown = [k for k in shaper_options if isinstance(shaper, Shaper) or k not in design_keys]
    if unknown:
        raise TypeError(f"simulate() got an unexpected keyword argument '{unknown[0]}'")
    if not isinstance(shaper, (Shaper, str)):
        raise TypeError(f"shaper: expected a posicast.Shaper or a family name, got {type(shaper).__name__}")
    _require_gravity_user(gravity, modes, modes_from, length=length)
    modal = _modal(length, rigging, mass_ratio, modes, modes_from, gravity)
    if not isinstance(shaper, Shaper):  # designed for the plant's mode: with modes, the lowest
        at = _core._plant_mode(modal, freq, wn, zeta) if modal else dict(freq=freq, wn=wn, zeta=zeta)
        shaper = globals()["shaper"](shaper, **at, **shaper_options)
    with _renamed(plant, placement):
        return _core._simulate(u, dt, shaper, freq, wn, zeta, K, plant, placement, tail, columns, modal=modal,
                               deadzone=deadzone,
                               inverse=inverse, saturation=saturation, rate_limit=rate_limit, backlash=backlash)


def r_value(t: Any, u: Any, *, freq: float | None = None, wn: float | None = None, zeta: float = 0.0,
            interp: str = "hold") -> complex:
    """The R-value of eq. (7) for the samples u at times t (held or joined linearly): complex."""
    return _core.r_value(t, u, freq=freq, wn=wn, zeta=zeta, interp=interp)


def predict(*, freq: Any = None, wn: Any = None, zeta: Any = 0.0, shaper: Shaper | str | None = None,
            step: Any = None, command: Any = None, interp: str = "hold", deadzone: Any = None, inverse: Any = None,
            rate_limit: Any = None, K: Any = None, saturation: Any = None, backlash: Any = None, plant: str = "crane",
            impulses: Any = None, order: Any = None, vtol: Any = None, band: Any = None, design_freq: Any = None,
            design_wn: Any = None, design_zeta: Any = None, freq_range: Any = None, length_range: Any = None,
            gravity: Any = None, zeta_range: Any = None, deadzone_range: Any = None,
            deadzone_negative_range: Any = None, max_evaluations: int | None = None, length: Any = None,
            rigging: Any = None, mass_ratio: Any = None, modes: Any = None, modes_from: Any = None,
            threads: int | None = None, negative: Any = None) -> Prediction:
    """The residual vibration a move leaves through the drive: ``posicast predict``'s fields.

    The move is ``step=H`` or ``command=(t, u)`` (arrays; ``interp`` says how samples join);
    ``shaper`` a family name (with ``order``, ``vtol``, ``band``, ``negative``, ``design_freq``, ...) or a Shaper;
    the drive ``deadzone`` (a width or (d_pos, d_neg)), ``inverse``, ``rate_limit`` or ``K``,
    ``saturation``, ``backlash``; ``plant`` "crane" or "oscillator". Computed by the C++ library
    directly. ``command="file.csv"`` (a CSV you have) runs ``posicast predict --command``. With
    ``freq_range`` (Hz) or ``length_range`` (m, with ``gravity``), ``zeta_range``, ``deadzone_range``
    or ``deadzone_negative_range`` (pairs (lo, hi)), also ``over_box``: the worst |R|/H over them,
    its dead-zone widths searched on ``threads`` threads (default: every hardware thread; the same
    result for any count).
    A plant of several modes (``posicast predict --rigging``): ``rigging`` (m) with ``mass_ratio``
    (m2/m1) below ``length`` (m), ``modes`` [(freq, weight), ...] at ``zeta``, or ``modes_from`` (a
    file of identify's JSON) adds ``plant_modes`` (each mode's r_value, r_over_H, sway), ``total_sway``
    and ``plant_modes_from``; the shaper is then designed for the lowest mode unless design_* say.
    """
    shaper = _shaper_of(shaper, impulses)
    _require_gravity_user(gravity, modes, modes_from, length=length, length_range=length_range)
    ranges = _ranges(freq_range, length_range, gravity, zeta_range, deadzone_range, deadzone_negative_range,
                     max_evaluations, threads)
    modal = _modal(length, rigging, mass_ratio, modes, modes_from, gravity)
    if isinstance(command, (str, os.PathLike)):
        options = dict(freq=freq, wn=wn, zeta=_zeta_option(zeta, modes_from), step=step, interp=interp, deadzone=deadzone, inverse=inverse,
                       rate_limit=rate_limit, K=K, saturation=saturation, backlash=backlash, plant=plant, order=order,
                       vtol=vtol, band=band, negative=negative, design_freq=design_freq, design_wn=design_wn,
                       design_zeta=design_zeta, **ranges, **_modal_options(modal))
        return Prediction(_with_command("predict", "predict", command, _with_shaper(options, shaper)))
    t, u = _command_arrays(command)
    design = _design_options(order=order, vtol=vtol, band=band, negative=negative, design_freq=design_freq,
                             design_wn=design_wn, design_zeta=design_zeta)
    with _renamed(plant, interp, shaper):
        return Prediction(_core._predict(freq, wn, zeta, shaper, step, t, u, interp, K, plant, design, ranges, modal,
                                         deadzone=deadzone, inverse=inverse, rate_limit=rate_limit,
                                         saturation=saturation, backlash=backlash))


def _zeta_option(zeta: Any, modes_from: Any) -> Any:
    """The CLI's --zeta: none at the default 0 with modes_from (the file's modes have their own, and
    --modes-from refuses a --zeta given, so a default passed on would refuse every such call)."""
    return None if modes_from is not None and isinstance(zeta, (int, float)) and zeta == 0.0 else zeta


def _require_gravity_user(gravity: Any, modes: Any, modes_from: Any, **users: Any) -> None:
    """gravity= acts only through a length (``users``, the keywords that take one): refused, not
    ignored, without one (as the CLI's --gravity)."""
    if gravity is None or any(v is not None for v in users.values()):
        return
    instead = next((f": {k} gives the modes as frequencies" for k, v in (("modes", modes), ("modes_from", modes_from))
                    if v is not None), "")
    raise ValueError(f"gravity {gravity!r} is used only with {' or '.join(users)}{instead}")


def _modal(length: Any, rigging: Any, mass_ratio: Any, modes: Any, modes_from: Any, gravity: Any) -> dict[str, Any]:
    """The keywords of a plant of several modes that are given (and gravity, for length)."""
    given = dict(length=length, rigging=rigging, mass_ratio=mass_ratio, modes=modes,
                 modes_from=None if modes_from is None else os.fspath(modes_from), gravity=gravity)
    return {k: v for k, v in given.items() if v is not None}


def _modal_options(modal: dict[str, Any]) -> dict[str, Any]:
    """The same as the CLI's options (modes as F:W,F:W,...); gravity goes with the ranges already."""
    out = {k: v for k, v in modal.items() if k != "gravity"}
    if "modes" in out:
        out["modes"] = ",".join(f"{float(f)!r}:{float(w)!r}" for f, w in out["modes"])
    return out


def _ranges(freq_range: Any, length_range: Any, gravity: Any, zeta_range: Any, deadzone_range: Any,
            deadzone_negative_range: Any, max_evaluations: Any, threads: Any) -> dict[str, Any]:
    """The box's ranges of predict, move and sweep that are given (the CLI's option names), the
    limit on their cost (knot terms of R, refused before any work past it) and the threads."""
    given = dict(freq_range=freq_range, length_range=length_range, gravity=gravity, zeta_range=zeta_range,
                 deadzone_range=deadzone_range, deadzone_negative_range=deadzone_negative_range,
                 max_evaluations=max_evaluations, threads=threads)
    return {k: v for k, v in given.items() if v is not None}


def _shaper_of(shaper: Any, impulses: Any) -> Any:
    """shaper= (a family name or a Shaper) or impulses= ([(t, a), ...]), not both."""
    if impulses is None:
        return shaper
    if shaper is not None:
        raise TypeError("give shaper= or impulses=, not both")
    if isinstance(impulses, Shaper):
        return impulses
    pairs = list(impulses)
    return Shaper([p[0] for p in pairs], [p[1] for p in pairs])


@contextlib.contextmanager
def _renamed(*given: Any) -> Iterator[None]:
    """The messages of the CLI's pieces the library calls use (the shaper's options, eq. 19's K)
    with the options as the keywords ('--vtol' -> 'vtol'); a text the caller gave stays as it is."""
    try:
        yield
    except ValueError as e:
        raise ValueError(python_names(str(e), [v for v in given if isinstance(v, str)])) from None


def _with_command(name: str, function: str, cmd: Any, options: dict) -> dict:
    """A subcommand that reads a command from a CSV: the path given, or (t, u) arrays through a private one."""
    if cmd is None or isinstance(cmd, (str, os.PathLike)):
        return run(name, function, {**options, "command": cmd})[0]
    if not isinstance(cmd, (tuple, list)) or len(cmd) != 2:
        raise TypeError("command: expected (t, u) arrays or a CSV path")
    with _csv(labels=("command's t", "command's u"), t=cmd[0], u=cmd[1]) as path:
        json = run(name, function, {**options, "command": path})[0]
    return json


def sensitivity(*, freq: Any = None, wn: Any = None, zeta: Any = 0.0, shaper: Shaper | str | None = None,
                vtol: float = 0.05, from_: float = 0.5, to: float = 1.5, points: int = 201, impulses: Any = None,
                order: int | None = None, band: Any = None, negative: float | None = None, design_freq: Any = None,
                design_wn: Any = None, design_zeta: Any = None) -> Sensitivity:
    """The shaper's residual vibration V over the frequency ratios r = w/w_design from ``from_`` to
    ``to`` (``points`` of them) and its band V <= ``vtol`` (also the design's vtol for ei, 2hump_ei,
    3hump_ei, si): ``posicast sensitivity``'s fields, computed by the library directly.
    """
    options = _design_options(order=order, band=band, negative=negative, design_freq=design_freq, design_wn=design_wn,
                              design_zeta=design_zeta)
    with _renamed(shaper):
        return Sensitivity(_core._sensitivity(freq, wn, zeta, _shaper_of(shaper, impulses), vtol, from_, to, points,
                                              options))


def export(format: str, *, freq: Any = None, wn: Any = None, zeta: Any = 0.0, shaper: Shaper | str | None = None,
           impulses: Any = None, order: int | None = None, vtol: float | None = None, band: Any = None,
           negative: float | None = None, dt: float | None = None, placement: str | None = None, name: str | None = None,
           axis: str | None = None) -> str:
    """The shaper as text for where it runs (``posicast export``): ``format`` "c-header" or "st" (they
    need ``dt``, take ``name``), "klipper" or "marlin" (``axis`` "x", "y" or "xy"), "rrf" or "json"
    (with ``dt`` it has the taps). ``freq`` (or ``wn``) and ``zeta`` may be lists: one shaper per
    mode, convolved. The library's text (io/export.hpp) through the CLI's export, in-process.
    """
    options = dict(format=format, freq=freq, wn=wn, zeta=zeta, order=order, vtol=vtol, band=band, negative=negative, dt=dt,
                   placement=placement, name=name, axis=axis)
    json, _ = run("export", "export()", _with_shaper(options, _shaper_of(shaper, impulses)))
    return json["text"]


def advise(*, step: float, deadzone_range: Any, freq: Any = None, wn: Any = None, zeta: Any = 0.0,
           shaper: Shaper | str | None = None, impulses: Any = None, order: int | None = None,
           vtol: float | None = None, band: Any = None, negative: float | None = None, design_freq: Any = None,
           design_wn: Any = None, design_zeta: Any = None, freq_range: Any = None, length_range: Any = None,
           gravity: Any = None, zeta_range: Any = None, deadzone_negative_range: Any = None, rate_limit: Any = None,
           K: Any = None, saturation: Any = None, backlash: Any = None, threads: int | None = None,
           length: Any = None) -> Advice:
    """The inverse dead-zone width d_m for a step H through a dead-zone anywhere in ``deadzone_range``
    (lo, hi) (Sec. 4.1): ``posicast advise``'s fields, computed by the library directly. With
    ``freq_range`` (Hz) or ``length_range`` (m), ``zeta_range``, ``deadzone_negative_range`` or the
    drive's ``rate_limit`` (``K``), ``saturation``, ``backlash``: the d_m minimizing the worst over
    that whole box (``over_box``, ``over_box_mitigated``), on ``threads`` threads (default: every
    hardware thread; the same advice for any count). ``length`` (m): a pendulum's cable length instead
    of ``freq`` (wn = sqrt(g/L), g ``gravity``, default 9.80665), as predict."""
    _require_gravity_user(gravity, None, None, length=length, length_range=length_range)
    options = _design_options(order=order, vtol=vtol, band=band, negative=negative, design_freq=design_freq,
                              design_wn=design_wn, design_zeta=design_zeta)
    ranges = {k: v for k, v in dict(freq_range=freq_range, length_range=length_range,
                                    gravity=None if length_range is None else gravity, zeta_range=zeta_range, deadzone_negative_range=deadzone_negative_range,
                                    rate_limit=rate_limit, K=K, saturation=saturation, backlash=backlash,
                                    threads=threads).items()
              if v is not None}
    with _renamed(shaper):
        return Advice(_core._advise(freq, wn, zeta, _shaper_of(shaper, impulses), step, deadzone_range, options,
                                    ranges, _modal(length, None, None, None, None, gravity)))


def _command_arrays(command: Any) -> tuple[Any, Any]:
    """command=(t, u): its two arrays, or (None, None) without a command."""
    if command is None:
        return None, None
    if not isinstance(command, (tuple, list)) or len(command) != 2:
        raise TypeError("command: expected (t, u) arrays or a CSV path")
    return command[0], command[1]


def _design_options(**options: Any) -> dict:
    """The shaper's design keywords that were given."""
    return {k: v for k, v in options.items() if v is not None}


def design(*, freq_range: Any = None, length_range: Any = None, gravity: Any = None, zeta: Any = None,
           zeta_range: Any = None, deadzone: Any = None, deadzone_range: Any = None, deadzone_negative: Any = None,
           deadzone_negative_range: Any = None, rate_limit: Any = None, K: Any = None, saturation: Any = None,
           backlash: Any = None, step: Any = None, distance: Any = None, speed: Any = None, accel: Any = None,
           vtol: Any = None, compensate: bool = False, max_duration: Any = None, shapers: Any = None,
           scv: Any = None, printer: bool = False, objective: Any = None, front: Any = None,
           max_evaluations: int | None = None, threads: int | None = None) -> Design:
    """Each family's shortest shaper whose worst residual over the box -- ``freq_range`` (lo, hi) Hz
    or a pendulum's ``length_range`` (l1, l2) m, ``zeta`` or ``zeta_range``, ``deadzone`` or
    ``deadzone_range`` (and an asymmetric negative side), through the drive's ``rate_limit`` (or
    ``K``), ``saturation``, ``backlash`` -- for a ``step`` or a move (``distance``, ``speed``,
    ``accel``) meets ``vtol``, with the inverse dead-zone chosen too when ``compensate``; the best
    by ``objective`` ("duration" or "smoothing", with a ``printer``'s ``accel`` and ``scv``):
    ``front`` (a count) adds each family's worst at that many design frequencies (the Pareto plot):
    ``posicast design``'s fields, computed by the library directly, the families designed on
    ``threads`` threads (default: every hardware thread; the same design for any count); a box
    whose search would evaluate more than ``max_evaluations`` knot terms (default 10^9) is refused
    before the work, naming the range given."""
    options = {k: v for k, v in locals().items() if v is not None}
    _require_gravity_user(gravity, None, None, length_range=length_range)
    with _renamed(shapers if isinstance(shapers, str) else None):
        return Design(_core._design(options))


def move(*, distance: float, speed: float, accel: float | None = None, jerk: float | None = None,
         smoother: str | None = None, smoother_freq: float | None = None, smoother_cells: int | None = None,
         freq: Any = None, wn: Any = None,
         zeta: Any = 0.0, shaper: Shaper | str | None = None, deadzone: Any = None, inverse: Any = None,
         rate_limit: Any = None, K: Any = None, saturation: Any = None, backlash: Any = None, plant: str = "crane",
         impulses: Any = None, order: Any = None, vtol: Any = None, band: Any = None, negative: Any = None,
         design_freq: Any = None,
         design_wn: Any = None, design_zeta: Any = None, out: Any = None, dt: Any = None, freq_range: Any = None,
         length_range: Any = None, gravity: Any = None, zeta_range: Any = None, deadzone_range: Any = None,
         deadzone_negative_range: Any = None, max_evaluations: int | None = None, length: Any = None,
         rigging: Any = None, mass_ratio: Any = None, modes: Any = None, modes_from: Any = None,
         threads: int | None = None) -> MoveResult:
    """A rest-to-rest move of ``distance`` at ``speed`` (ramps at ``accel``, default stepped) through the
    drive: ``posicast move``'s fields (residual sway of the whole move, its start and stop, where the
    trolley stops), computed by the library directly; ``K`` is relative to the speed. ``out`` (a
    CSV path, with ``dt``) also writes the profile: that runs ``posicast move --out``. ``jerk``
    (with ``accel``) makes the ramps S-curves; ``smoother`` ("smooth_zv", "smooth_mzv", "smooth_ei",
    "smooth_2hump_ei", "smooth_zvd_ei", "smooth_si") convolves the command with Klipper's smoother
    designed at ``smoother_freq`` (default: the mode's), replacing the ZV default unless a shaper is given.
    The ranges (``freq_range``, ``length_range``, ...: as predict, with ``threads``) add ``over_box``,
    the same move's worst.
    ``length``, ``rigging``, ``mass_ratio``, ``modes``, ``modes_from``: a plant of several modes, as predict
    (|R|/H relative to the speed).
    """
    if smoother is not None and shaper is None and impulses is None:
        shaper = "none"
    shaper = _shaper_of(shaper, impulses)
    _require_gravity_user(gravity, modes, modes_from, length=length, length_range=length_range)
    ranges = _ranges(freq_range, length_range, gravity, zeta_range, deadzone_range, deadzone_negative_range,
                     max_evaluations, threads)
    modal = _modal(length, rigging, mass_ratio, modes, modes_from, gravity)
    if out is not None or dt is not None:
        options = dict(freq=freq, wn=wn, zeta=_zeta_option(zeta, modes_from), distance=distance, speed=speed, accel=accel, jerk=jerk,
                       smoother=smoother, smoother_freq=smoother_freq, smoother_cells=smoother_cells,
                       deadzone=deadzone,
                       inverse=inverse, rate_limit=rate_limit, K=K, saturation=saturation, backlash=backlash,
                       plant=plant, order=order, vtol=vtol, band=band, negative=negative, design_freq=design_freq, design_wn=design_wn,
                       design_zeta=design_zeta, out=out, dt=dt, **ranges, **_modal_options(modal))
        return MoveResult(run("move", "move", _with_shaper(options, shaper))[0])
    design = _design_options(order=order, vtol=vtol, band=band, negative=negative, design_freq=design_freq, design_wn=design_wn,
                             design_zeta=design_zeta)
    with _renamed(plant, shaper):
        return MoveResult(_core._move(freq, wn, zeta, shaper, distance, speed, accel, jerk, smoother, smoother_freq,
                                      smoother_cells, K, plant, design, ranges, modal,
                                      deadzone=deadzone, inverse=inverse, rate_limit=rate_limit,
                                      saturation=saturation, backlash=backlash))


def _read_csv(path: str) -> dict[str, np.ndarray]:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    out = {}
    for i, name in enumerate(header):
        cells = [r[i] for r in body]
        try:
            out[name] = np.array([float(c) if c != "" else np.nan for c in cells])
        except ValueError:  # a column of labels (the closed form's equation, say)
            out[name] = np.array(cells)
    return out


def sweep(figure: str, *, points: int | None = None, out: str | None = None, from_: Any = None, to: Any = None,
          freq: Any = None, wn: Any = None, zeta: Any = 0.0, shaper: Shaper | str | None = None, step: Any = None,
          command: Any = None, interp: str = "hold", deadzone: Any = None, inverse: Any = None, rate_limit: Any = None,
          K: Any = None, saturation: Any = None, backlash: Any = None, plant: str = "crane", impulses: Any = None,
          order: Any = None, vtol: Any = None, band: Any = None, negative: Any = None, design_freq: Any = None,
          design_wn: Any = None,
          design_zeta: Any = None, freq_range: Any = None, length_range: Any = None, gravity: Any = None,
          zeta_range: Any = None, deadzone_range: Any = None, deadzone_negative_range: Any = None,
          max_evaluations: int | None = None, threads: int | None = None, length: Any = None) -> SweepResult:
    """A theory figure's data (``figure`` "fig4", "fig9a", ..., ``points`` along d/H), or your move
    (predict's keywords) with its dead-zone (``figure="deadzone"``: d from ``from_`` to ``to``) or its
    plant's frequency (``"frequency"``: the ratio) swept: ``posicast sweep``'s fields, computed by the
    library directly, with ``data``: the table's columns as numpy arrays (also written to ``out``, a
    CSV path, if given). ``command="file.csv"`` runs ``posicast sweep --command``. The ranges of the
    other parameters (as predict: ``freq_range`` ... ``deadzone_negative_range``) add each row's worst
    over them (columns worst_over_box, worst_bound) and ``over_box``. A move's rows are computed on
    ``threads`` threads (default: every hardware thread; the same table for any count). ``length``
    (m): a pendulum's cable length instead of ``freq`` (wn = sqrt(g/L), g ``gravity``, default
    9.80665), as predict.
    """
    _require_gravity_user(gravity, None, None, length=length, length_range=length_range)
    ranges = _ranges(freq_range, length_range, gravity, zeta_range, deadzone_range, deadzone_negative_range,
                     max_evaluations, threads)
    if not isinstance(figure, str) or figure.startswith("-"):
        raise ValueError(f"figure: {figure!r} is not a figure or a sweep axis (deadzone, frequency, fig9a, ...)")
    move = dict(from_=from_, to=to, freq=freq, wn=wn, length=length, step=step, command=command, deadzone=deadzone, inverse=inverse,
                rate_limit=rate_limit, K=K, saturation=saturation, backlash=backlash, shaper=shaper, impulses=impulses,
                order=order, vtol=vtol, band=band, negative=negative, design_freq=design_freq, design_wn=design_wn,
                design_zeta=design_zeta, **ranges)
    if figure not in ("deadzone", "frequency"):
        given = [k for k, v in move.items() if v is not None] + [k for k, v, d in (
            ("zeta", zeta, 0.0), ("interp", interp, "hold"), ("plant", plant, "crane")) if v != d]
        if given:
            raise ValueError(f"{given[0]}: the figure {figure} has the paper's parameters; a move's keywords are for "
                             "sweep('deadzone') and sweep('frequency')")
        with _renamed(figure, out):
            return SweepResult(_core._sweep_figure(figure, points, out))
    shaper = _shaper_of(shaper, impulses)
    if isinstance(command, (str, os.PathLike)):
        with contextlib.ExitStack() as stack:
            path = out
            if path is None:
                path = os.path.join(stack.enter_context(tempfile.TemporaryDirectory(prefix="posicast-")), "sweep.csv")
            options = {k: v for k, v in move.items() if k not in ("shaper", "impulses", "command")}
            options.update(figure=figure, zeta=zeta, interp=interp, plant=plant, points=points, out=path)
            json = _with_command("sweep", "sweep", command, _with_shaper(options, shaper))
            json["data"] = _read_csv(path)
        return SweepResult(json)
    t, u = _command_arrays(command)
    design = _design_options(order=order, vtol=vtol, band=band, negative=negative, design_freq=design_freq, design_wn=design_wn,
                             design_zeta=design_zeta)
    with _renamed(plant, interp, shaper, out):
        return SweepResult(_core._sweep_move(figure, from_, to, points, out, freq, wn, zeta, shaper, step, t, u, interp,
                                             K, plant, design, ranges, _modal(length, None, None, None, None, gravity),
                                             deadzone=deadzone, inverse=inverse,
                                             rate_limit=rate_limit, saturation=saturation, backlash=backlash))


def identify(t: Any, y: Any, *, command: Any = None, u: Any = None, input: str = "velocity",
             from_: float | None = None, to: float | None = None, settle: float = 1.0,
             modes: int = 1) -> Identification:
    """The modes (frequency, damping, with sigmas) of a logged response y(t): ``posicast identify``'s fields.

    A free decay by default. With ``command`` (the logged command, same times), the decay ``settle``
    s after its last change is fitted; ``from_`` and ``to`` (s) set the window's ends instead. With
    ``u`` (the logged input, same times) the response to it is fitted (forced, each mode with its
    gain): ``input`` says what u is, ``"acceleration"``, ``"velocity"`` (a crane's trolley: gain
    -1/L for the sway in rad) or ``"position"``. ``modes`` 1 to 3. ``noise`` is the residuals'
    model the sigmas assume (white or AR(p)); ``warnings`` lists what the data contradict.
    """
    with _renamed():
        return Identification(_core._identify(t, y, command, u, input, from_, to, settle, modes))


def identify_drive(t: Any, command: Any, velocity: Any) -> DriveIdentification:
    """The drive's dead-zone (each side) and rate limit, with sigmas, from a log: ``posicast identify-drive``'s fields."""
    with _renamed():
        return DriveIdentification(_core._identify_drive(t, command, velocity))


def resonance(t: Any, accel: Any, *, sweep: tuple[float, float] = (5.0, 135.0), rate: float = 1.0,
              accel_per_hz: float = 60.0, modes: int = 0, scv: float = 5.0, segment: float = 1.0) -> Resonance:
    """The modes (with sigmas) and the shaper to use from a resonance test's acceleration log accel(t):
    ``posicast resonance``'s fields, with the spectrum (freq, psd, fitted) as numpy arrays.

    ``sweep``, ``rate``, ``accel_per_hz``: the test that was run (Klipper's defaults); ``modes`` 1-3
    (0: the peaks found); ``scv`` for smoothing and max_accel; ``segment``: the Welch segment, s.
    """
    lo, hi = sweep
    with _renamed():
        return Resonance(_core._resonance(t, accel, lo, hi, rate, accel_per_hz, modes, scv, segment))


def excite(*, sweep: tuple[float, float] = (5.0, 135.0), rate: float = 1.0, accel_per_hz: float = 60.0,
           pulse: float | None = None, accel: float = 1000.0, duration: float = 2.0,
           dt: float = 1.0 / 3200.0) -> Excitation:
    """The resonance test's signal sampled at dt: Klipper's sweep, or with ``pulse`` (its width, s) a
    tap of ``accel`` then rest to ``duration`` s: ``posicast excite``'s numbers, as arrays."""
    lo, hi = sweep
    with _renamed():
        return Excitation(_core._excite(lo, hi, rate, accel_per_hz, pulse, accel, duration, dt))
