"""Argument types, the parser class and the file checks shared by the command groups.

:class:`Parser` reports every usage error in one line (exit 2), reads ``type=float`` as a finite
number, and takes a value such as ``-0.02,0.01,0`` after an option as that option's value.
Counts that would not fit in memory are refused with the estimate (:func:`bounded_count`,
:func:`check_memory`); an output that is one of the inputs is refused by :func:`check_distinct`.
"""

from __future__ import annotations

import argparse
import math
import os
import re
import sys
from pathlib import Path

from ..errors import ParameterError, field_error

# a value that starts with a minus and a digit is never an option name; argparse takes the plain
# ones ("-2", "-0.5") as values already, but not a list ("-0.02,0.01,0") nor "-1e-3"
_NEGATIVE_VALUE = re.compile(r"^-(\.?\d|inf|nan)", re.IGNORECASE)
_PLAIN_NEGATIVE = re.compile(r"^-\d+$|^-\d*\.\d+$")
MEMORY_FRACTION = 0.5  # counts are refused when their estimate exceeds this share of physical memory


def _join_negative_values(argv: list[str]) -> list[str]:
    """``--opt -1,2`` -> ``--opt=-1,2`` (argparse alone reads the value as an unknown option)."""
    out: list[str] = []
    for arg in argv:
        prev = out[-1] if out else ""
        if (_NEGATIVE_VALUE.match(arg) and not _PLAIN_NEGATIVE.match(arg)
                and prev.startswith("-") and "=" not in prev and prev != "--"):
            out[-1] = f"{prev}={arg}"
        else:
            out.append(arg)
    return out


def finite(text: str) -> float:
    """A finite number (the type ``type=float`` stands for in a :class:`Parser`)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r} is not a finite number")
    return value


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors (exit 2, like data errors), finite floats, negative list values."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.register("type", float, finite)

    def parse_known_args(self, args=None, namespace=None):
        args = sys.argv[1:] if args is None else list(args)
        return super().parse_known_args(_join_negative_values(args), namespace)

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {' '.join(str(message).split())}\n")


def floats(n_min: int, n_max: int | None = None):
    """Type of an option holding ``n_min`` to ``n_max`` comma-separated finite numbers, as a tuple."""
    n_max = n_max or n_min

    def parse(text: str) -> tuple[float, ...]:
        try:
            vals = tuple(float(v) for v in text.split(","))
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a comma-separated list of numbers") from None
        if not n_min <= len(vals) <= n_max:
            want = str(n_min) if n_min == n_max else f"{n_min} to {n_max}"
            raise argparse.ArgumentTypeError(f"{text!r} has {len(vals)} values, expected {want}")
        if not all(math.isfinite(v) for v in vals):
            raise argparse.ArgumentTypeError(f"{text!r}: every value must be finite (no nan, inf)")
        return vals

    return parse


def counts(text: str) -> int | tuple[int, ...]:
    """``N`` or ``A,B,C`` (``fit --rotation-basis``: one count per Euler axis for ``--orientation axes``)."""
    try:
        vals = tuple(int(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer N or three integers A,B,C") from None
    if len(vals) not in (1, 3):
        raise argparse.ArgumentTypeError(f"{text!r} has {len(vals)} values, expected 1 or 3")
    return vals[0] if len(vals) == 1 else vals


def vector(text: str) -> tuple[float, ...]:
    """One to three comma-separated numbers: a point of a model's position columns."""
    return floats(1, 3)(text)


# --- memory ----------------------------------------------------------------------------------
def memory_limit() -> int:
    """Bytes a count may ask for: :data:`MEMORY_FRACTION` of physical memory (4 GiB if unknown)."""
    try:
        total = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (AttributeError, ValueError, OSError):
        total = 8 << 30
    return int(MEMORY_FRACTION * total)


def human_bytes(n: float) -> str:
    """``1.5 GB``-style size (powers of 1000)."""
    for unit in ("B", "kB", "MB", "GB", "TB"):
        if abs(n) < 1000:
            return f"{n:.0f} {unit}" if unit == "B" else f"{n:.3g} {unit}"
        n /= 1000.0
    return f"{n:.3g} PB"


def memory_problem(count: int, bytes_each: float, what: str) -> str | None:
    """Why ``count`` items of ``bytes_each`` are refused, or None when they fit under :func:`memory_limit`."""
    need, limit = count * bytes_each, memory_limit()
    if need <= limit:
        return None
    return (f"needs about {human_bytes(need)} ({human_bytes(bytes_each)} per {what}), more than "
            f"{human_bytes(limit)} ({MEMORY_FRACTION:.0%} of this machine's memory)")


def check_memory(option: str, count: int, bytes_each: float, what: str) -> None:
    """:class:`ParameterError` naming ``option`` when ``count`` x ``bytes_each`` does not fit in memory."""
    why = memory_problem(count, bytes_each, what)
    if why:
        raise field_error(ParameterError, option, count, f"{why}; nothing written")


def bounded_count(bytes_each: float, what: str, minimum: int = 1):
    """Type of an integer option of at least ``minimum`` whose memory (``bytes_each`` per unit) must fit."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"{value} must be at least {minimum}")
        why = memory_problem(value, bytes_each, what)
        if why:
            raise argparse.ArgumentTypeError(f"{value} {why}")
        return value

    return parse


# --- files -----------------------------------------------------------------------------------
def same_file(a, b) -> bool:
    """Whether paths ``a`` and ``b`` name one file: ``os.path.samefile`` (symlinks, hard links)
    when both exist, else the resolved paths."""
    try:
        return os.path.samefile(a, b)
    except OSError:
        return Path(a).resolve() == Path(b).resolve()


def check_distinct(inputs: dict[str, list], outputs: dict[str, list]) -> None:
    """:class:`ParameterError` when an output path is an input or another output (by option name)."""
    ins = [(name, p) for name, paths in inputs.items() for p in paths if p is not None]
    outs = [(name, p) for name, paths in outputs.items() for p in paths if p is not None]
    for i, (out_name, out) in enumerate(outs):
        for in_name, path in ins:
            if Path(path).exists() and same_file(out, path):
                raise field_error(ParameterError, out_name, str(out),
                                  f"is the input {in_name} {str(path)!r}; writing it would destroy it; nothing written")
        for other_name, other in outs[:i]:
            if same_file(out, other):
                raise field_error(ParameterError, out_name, str(out), f"is also the output {other_name}; nothing written")
