"""Argument types and the parser class shared by the command groups."""

from __future__ import annotations

import argparse


class Parser(argparse.ArgumentParser):
    """argparse that reports usage errors in one line (exit 2), like data errors."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message}\n")


def floats(n_min: int, n_max: int | None = None):
    """Type of an option holding ``n_min`` to ``n_max`` comma-separated numbers, as a tuple."""
    n_max = n_max or n_min

    def parse(text: str) -> tuple[float, ...]:
        try:
            vals = tuple(float(v) for v in text.split(","))
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a comma-separated list of numbers")
        if not n_min <= len(vals) <= n_max:
            want = str(n_min) if n_min == n_max else f"{n_min} to {n_max}"
            raise argparse.ArgumentTypeError(f"{text!r} has {len(vals)} values, expected {want}")
        return vals

    return parse


def counts(text: str) -> int | tuple[int, ...]:
    """``N`` or ``A,B,C`` (``fit --rotation-basis``: one count per Euler axis for ``--orientation axes``)."""
    try:
        vals = tuple(int(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer N or three integers A,B,C")
    if len(vals) not in (1, 3):
        raise argparse.ArgumentTypeError(f"{text!r} has {len(vals)} values, expected 1 or 3")
    return vals[0] if len(vals) == 1 else vals


def vector(text: str) -> tuple[float, ...]:
    """One to three comma-separated numbers: a point of a model's position columns."""
    return floats(1, 3)(text)
