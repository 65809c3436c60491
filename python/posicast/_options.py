"""Keyword arguments as the CLI's options, and the CLI's messages in Python's names.

A keyword is its option with '-' as '_' (rate_limit is --rate-limit, K is --K); what each option
takes comes from the CLI itself (posicast._core._options), so there is one list of options.
"""
from __future__ import annotations

import numbers
import os
import re
from typing import Any, Sequence

import numpy as np

from . import _core

_cache: dict[str, dict[str, tuple[str, bool]]] = {}


def options_of(command: str) -> dict[str, tuple[str, bool]]:
    """{"--freq": ("FLOAT:NUMBER", repeatable), ...} of a subcommand, from the CLI."""
    if command not in _cache:
        _cache[command] = {name: (kind, rep) for name, kind, rep in _core._options(command)}
    return _cache[command]


_OPTION = re.compile(r"(?<![\w-])--([A-Za-z][\w-]*)")


def python_names(message: str, verbatim: Sequence[str] = ()) -> str:
    """The CLI's message with each option written as its keyword: '--rate-limit: ...' -> 'rate_limit: ...'.

    An option inside a text of verbatim (the values the caller gave, which the message may quote:
    a path can hold '--') stays as it is.
    """
    quoted = [(i, i + len(v)) for v in set(verbatim) if "--" in v for i in _occurrences(message, v)]

    def keyword(m: re.Match) -> str:
        if any(a <= m.start() and m.end() <= b for a, b in quoted):
            return m.group(0)
        return "from_" if m.group(1) == "from" else m.group(1).replace("-", "_")
    return _OPTION.sub(keyword, message)


def _occurrences(text: str, part: str) -> list[int]:
    """Where part starts in text, overlapping occurrences included."""
    found, i = [], text.find(part)
    while i >= 0:
        found.append(i)
        i = text.find(part, i + 1)
    return found


def _real(value: Any, name: str) -> float:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name}: expected a number, got {type(value).__name__}")
    return float(value)


def _number_text(value: Any, name: str, kind: str) -> str:
    if kind.startswith(("INT", "UINT")):
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
            raise TypeError(f"{name}: expected an int, got {type(value).__name__}")
        return str(int(value))
    return repr(_real(value, name))  # the shortest text that reads back as the same double


def _pair_text(value: Any, name: str) -> str:
    if isinstance(value, str):
        return value
    if isinstance(value, (tuple, list, np.ndarray)) and len(value) == 2:
        return f"{_real(value[0], name)!r}:{_real(value[1], name)!r}"
    raise TypeError(f"{name}: expected a pair (lo, hi), got {type(value).__name__}")


def _impulses_text(value: Any, name: str) -> str:
    if isinstance(value, _core.Shaper):
        pairs = zip(value.times, value.amplitudes)
    elif isinstance(value, (list, tuple)):
        pairs = value
    else:
        raise TypeError(f"{name}: expected a posicast.Shaper or [(t, a), ...], got {type(value).__name__}")
    return ",".join(f"{_real(t, name)!r}:{_real(a, name)!r}" for t, a in pairs)


def _text(value: Any, name: str, kind: str) -> str:
    if kind in ("TEXT:LO:HI",):
        return _pair_text(value, name)
    if kind == "TEXT:D|DPOS:DNEG":
        if isinstance(value, (tuple, list, np.ndarray)):
            return _pair_text(value, name)
        return repr(_real(value, name))
    if kind == "TEXT:T:A,...":
        return _impulses_text(value, name)
    if kind.startswith(("FLOAT", "INT", "UINT")):
        return _number_text(value, name, kind)
    if isinstance(value, (str, os.PathLike)):
        return os.fspath(value)
    raise TypeError(f"{name}: expected a str, got {type(value).__name__}")


def to_args(command: str, function: str, options: dict[str, Any]) -> tuple[list[str], list[str]]:
    """The argument list of `posicast COMMAND ...` for these keyword arguments (None: not given),
    and the values in it (each option's value, the positional arguments: a message may quote them)."""
    known = options_of(command)
    args, values = [command], []
    for name, value in options.items():
        if value is None:
            continue
        flag = "--" + ("from" if name == "from_" else name.replace("_", "-"))  # from is a Python keyword
        if flag not in known and name in known:  # a positional argument (sweep's figure)
            values.append(_text(value, name, known[name][0]))
            args.append(values[-1])
            continue
        if flag not in known:
            raise TypeError(f"{function}() got an unexpected keyword argument '{name}'")
        kind, repeatable = known[flag]
        if kind == "":  # a flag
            if not isinstance(value, (bool, np.bool_)):
                raise TypeError(f"{name}: expected True or False, got {type(value).__name__}")
            if value:
                args.append(flag)
            continue
        many = repeatable and isinstance(value, (list, tuple, np.ndarray)) and not kind.startswith("TEXT:")
        for v in value if many else [value]:
            values.append(_text(v, name, kind))
            args += [flag, values[-1]]
    return args, values


def run(command: str, function: str, options: dict[str, Any]) -> tuple[dict, str]:
    """The subcommand run in-process: (its --json object, its text)."""
    args, given = to_args(command, function, options)
    try:
        return _core._run(args)
    except TypeError as e:
        if "not expected" in str(e):
            raise TypeError(f"{function}(): {python_names(str(e), given)}") from None
        raise
    except ValueError as e:
        raise ValueError(python_names(str(e), given)) from None
